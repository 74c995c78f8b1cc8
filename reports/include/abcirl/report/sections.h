#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/report/claims.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

// Report sections that live in files of their own (report.cpp calls each once).

/// The title and its one-paragraph introduction (report_header.cpp).
std::string title_block();
/// Provenance: how to regenerate, fingerprints, the experiments, how to read the tables.
std::string header_section(const ResultSet& results);
/// The limitations of the design (simulated data, one model family, the given takeover rule,
/// few independent units, short calibration runs, the grid prior).
std::string limitations_section();
/// The configurations of every experiment and bandwidth study, for the appendix.
std::string configurations_appendix(const ResultSet& results);
/// The one source fingerprint of the tables' sidecars, or "mixed".
std::string source_fingerprint_of(const ResultSet& results);
/// Every claim with the study's words, this run's finding and the verdict (report_claims.cpp).
std::string claims_section(const std::vector<Claim>& claims, std::string& appendix);
/// Section 1 (ground_truth_section.cpp).
std::string ground_truth_section(const ResultSet& results, const std::vector<Figure>& figures);
/// Sections 2-5 (r2_section.cpp, epsilon_section.cpp, entropy_section.cpp): the text and
/// figures go to the report, the per-AI tables to `appendix`.
std::string r2_section(const ResultSet& results, const std::vector<Figure>& figures,
                       std::string& appendix);
std::string share_section(const ResultSet& results, const std::vector<Figure>& figures,
                          std::string& appendix);
std::string epsilon_section(const ResultSet& results, const std::vector<Figure>& figures,
                            std::string& appendix);
std::string entropy_section(const ResultSet& results, const std::vector<Figure>& figures,
                            std::string& appendix);

/// Section 6, parameter recovery: the summary, the coverage of the pooled fits' intervals
/// against the truth and the pseudo-true value; the per-AI tables go to `appendix`
/// (recovery_section.cpp).
std::string recovery_section(const ResultSet& results, std::string& appendix);

/// "**Aliases** (...): `G-E10` = `grid/exponential:gamma=10`, ...": every method and baseline
/// the tables of REPORT.md and APPENDIX.md name by an alias, defined before the first table.
std::string alias_legend(const ResultSet& results);

/// The methods and baselines of the summary's table, in its order: each experiment's
/// posterior methods, then those scored held out only and the baselines (summary.cpp).
std::vector<std::string> glance_methods(const ResultSet& results);

/// The first page: a short summary of the findings and its figure, the claims table with
/// verdicts, the deviations from the study, and the methods compared at a glance on the
/// out-of-sample scores (summary.cpp).
std::string summary_section(const ResultSet& results, const std::vector<Claim>& claims,
                            const std::vector<Figure>& figures, std::string& appendix);

/// Out-of-sample scores: the definitions in the report, the tables per experiment with paired
/// differences in `appendix` (comparison.cpp).
std::string comparison_section(const ResultSet& results, std::string& appendix);

/// The kernel-bandwidth study: score against bandwidth per experiment (bandwidth.cpp).
std::string bandwidth_section(const ResultSet& results, const std::vector<Figure>& figures,
                              std::string& appendix);

/// Fig. 10: out-of-sample log score against kernel bandwidth, one panel per experiment;
/// std::nullopt without a bandwidth study in the results (bandwidth.cpp).
std::optional<Figure> bandwidth_figure(const ResultSet& results);
/// The summary's figure: each method's log-score gain over the uniform heading distribution,
/// along each run and held out, with cluster-bootstrap intervals (headline_figure.cpp).
std::optional<Figure> headline_figure(const ResultSet& results);
/// Fig. 17: the PIT histograms of the forecasts along each run, per experiment (pit_figure.cpp).
std::optional<Figure> pit_figure(const ResultSet& results);

}  // namespace abcirl::report
