#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

// The sections on behaviour (closed_loop_section.cpp, identifiability_section.cpp,
// run_length_section.cpp): each is self-contained, led by its figure and a finding computed from
// its own numbers.

inline constexpr const char* kClosedLoopFigure = "fig13-closed-loop";
inline constexpr const char* kIdentifiabilityFigure = "fig14-identifiability";
inline constexpr const char* kRunLengthFigure = "fig15-run-length";

/// Fitted controllers run forward on held-out obstacle sets (held_out_closed_loop.csv); empty
/// without such a table.
std::string closed_loop_section(const ResultSet& results, const std::vector<Figure>& figures,
                                std::string& appendix);
/// The paths of the typical and the worst test run (closed_loop_paths.csv).
std::optional<Figure> closed_loop_figure(const ResultSet& results);

/// What the data pin down: the profile NLL and the run-level posteriors (profile.csv).
std::string identifiability_section(const ResultSet& results, const std::vector<Figure>& figures);
std::optional<Figure> identifiability_figure(const ResultSet& results);

/// Sensitivity to the run length N (configs with prefix_of against their experiment).
std::string run_length_section(const ResultSet& results, const std::vector<Figure>& figures,
                               std::string& appendix);
std::optional<Figure> run_length_figure(const ResultSet& results);

}  // namespace abcirl::report
