#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

/// Section 8 of REPORT.md, "Calibration and off-grid truths": the calibration experiment's
/// coverage, bias, RMSE, rank statistics and distances from the reference posterior (the
/// calibration.csv of every results folder of kind "calibration"), and the grid sensitivity
/// (folders of kind "sensitivity" against the study's experiment of the same number). Reads
/// those folders under results.root itself, as load_results() skips them; empty text when there
/// are none. Throws InputError for a malformed table.
std::string calibration_section(const ResultSet& results, const std::vector<Figure>& figures,
                                std::string& appendix);

/// Result folders under `root` whose sidecar (experiment.json) has kind `kind`, in natural
/// order; load_results() skips the kinds other than the study's experiments.
std::vector<std::filesystem::path> folders_of_kind(const std::filesystem::path& root,
                                                   const std::string& kind);

/// Fig. 10: rank histograms of every method, one panel per demonstrator and parameter;
/// std::nullopt without calibration results.
std::optional<Figure> calibration_figure(const ResultSet& results);

/// Fig. 16: coverage against level (calibration_curves.h); std::nullopt without calibration
/// results.
std::optional<Figure> calibration_coverage_figure(const ResultSet& results);

}  // namespace abcirl::report
