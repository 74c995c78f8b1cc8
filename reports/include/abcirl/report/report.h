#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/report/claims.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

/// Command-line options of abcirl-report.
struct ReportOptions {
  std::filesystem::path results = "results";  ///< folder of experiment folders
  std::filesystem::path out = "reports";      ///< REPORT.md, COSTS.md and figures/ go here
  std::string gnuplot = "gnuplot";            ///< the gnuplot program
};

/// Name of the report, of the wall-clock costs beside it, and of the figure folder.
inline constexpr const char* kReportFile = "REPORT.md";
inline constexpr const char* kCostsFile = "COSTS.md";
inline constexpr const char* kAppendixFile = "APPENDIX.md";
inline constexpr const char* kFiguresFolder = "figures";
/// The list of files abcirl-report wrote into its output folder (one relative path a line):
/// the only files a later run may replace or remove.
inline constexpr const char* kManifestFile = ".abcirl-report-manifest";

/// REPORT.md: header with provenance, the claims, sections 1-7 and the figures (linked as
/// figures/<name>.svg). Depends only on the tables, never on wall-clock time.
std::string render_report(const ResultSet& results, const std::vector<Claim>& claims,
                          const std::vector<Figure>& figures);

/// APPENDIX.md: the per-AI tables of sections 2-5 and the configurations, linked from
/// REPORT.md.
std::string render_appendix(const ResultSet& results, const std::vector<Claim>& claims,
                            const std::vector<Figure>& figures);

/// Both at once (the sections fill the report and the appendix in one pass).
std::pair<std::string, std::string> render_report_and_appendix(const ResultSet& results,
                                                               const std::vector<Claim>& claims,
                                                               const std::vector<Figure>& figures);

/// COSTS.md: the wall-clock seconds of timings.csv, which differ between reruns and so are
/// kept out of REPORT.md.
std::string render_costs(const ResultSet& results);

/// What generate_report() wrote.
struct GeneratedReport {
  std::filesystem::path report;
  std::filesystem::path costs;
  std::filesystem::path appendix;
  std::vector<std::filesystem::path> figures;
  std::vector<std::string> warnings;  ///< also printed by the command
};

/// Writes `files` (path relative to `out`, content) and the manifest into `out`, all staged
/// before any replaces its old version, then removes the files of the previous manifest that
/// are not written now (a warning each). UsageError, before anything is written, when one of
/// `files` exists and was not written by abcirl-report (not in the manifest; without one, not
/// recognisably generated).
void write_report_files(const std::filesystem::path& out,
                        const std::vector<std::pair<std::string, std::string>>& files,
                        std::vector<std::string>& warnings);

/// Reads the tables, renders every figure with gnuplot in a temporary folder, and only then
/// writes the figures, COSTS.md and REPORT.md (write_report_files()). Throws InputError (bad
/// or missing input: nothing written), UsageError (gnuplot cannot be run, or out holds files
/// abcirl-report did not write) or std::runtime_error (gnuplot or I/O failure: the previous
/// files untouched).
GeneratedReport generate_report(const ReportOptions& options);

}  // namespace abcirl::report
