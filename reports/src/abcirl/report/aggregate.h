#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/analysis/scores.h>
#include <abcirl/report/results.h>
#include <abcirl/report/statistics.h>

namespace abcirl::report {

// Selections and pooled quantities over the runs of one experiment, shared by the tables,
// the figures and the claims so that all three print the same numbers.

/// The study's measure: R-squared of the "maximum posterior predictive" (docs/model.md 5).
inline constexpr const char* kMainPredictor = "predictive-mode";

/// log2 140, the entropy of a uniform posterior on the grid (docs/model.md 4).
inline constexpr double kMaxEntropyBits = 7.129283016944966;

/// Methods with per-step posteriors (those in r2.csv), in the set's order; the pooled MLE
/// (estimates.csv only) is not among them.
std::vector<std::string> posterior_methods(const ResultSet& results);
std::vector<std::string> posterior_methods(const ExperimentResults& experiment);

/// Methods with rows in estimates.csv, in the set's order.
std::vector<std::string> estimate_methods(const ResultSet& results);

/// Controller subsets with at least one row of `experiment` in r2.csv with a defined value,
/// among {primary, secondary}: the split the study makes (Figs. 3-5).
std::vector<std::string> controller_subsets(const ExperimentResults& experiment);

/// Defined R-squared values (step vectors) of one group, in run order.
std::vector<double> r2_values(const ExperimentResults& experiment, int ai,
                              const std::string& method, const std::string& subset,
                              const std::string& predictor);

/// Same, pooled over every AI (ai = 0) or restricted to one.
std::vector<double> r2_values_any_ai(const ExperimentResults& experiment, int ai,
                                     const std::string& method, const std::string& subset,
                                     const std::string& predictor);

/// Defined r2_positions values of one group (absolute positions, for comparison only).
std::vector<double> r2_position_values(const ExperimentResults& experiment,
                                       const std::string& method, const std::string& subset,
                                       const std::string& predictor);

/// Pairs (primary share, R-squared) of one AI and method, runs where both exist.
struct SharePoints {
  std::vector<double> share;
  std::vector<double> r2;
};
SharePoints r2_against_share(const ExperimentResults& experiment, int ai, const std::string& method,
                             const std::string& subset, const std::string& predictor);

/// Per-run summaries of an epsilon distribution (docs/model.md 5; report Figs. 6-7).
struct EpsilonSummary {
  double p0 = 0.0;      ///< P(eps = 0)
  double p_le2 = 0.0;   ///< P(eps <= 2)
  double mean = 0.0;    ///< mean eps in degrees
  double p_gt90 = 0.0;  ///< P(eps > 90): nearly opposite moves
};
EpsilonSummary summarize_epsilon(const std::vector<double>& probability);

/// Epsilon rows of one group, in run order.
std::vector<const EpsilonRecord*> epsilon_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset);

/// The aggregate distribution of a group of steps: the mean of P_t over all its steps
/// (docs/model.md 5), i.e. the runs' distributions weighted by their step counts. Empty when the
/// group has no steps.
std::vector<double> pooled_epsilon(const std::vector<const EpsilonRecord*>& rows);

/// Entropy rows of one group, in run order.
std::vector<const EntropyRecord*> entropy_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset);

/// Summed 0.1-bit histogram of a group of entropy rows, as a share of the steps (72 bins).
std::vector<double> pooled_entropy_histogram(const std::vector<const EntropyRecord*>& rows);

/// Share of a group's steps whose entropy is below `bits` (a multiple of 0.1), from the
/// histograms.
double share_of_steps_below(const std::vector<const EntropyRecord*>& rows, double bits);

/// Share of a group's steps within 0.01 bit of the maximum, weighted by step counts.
double pooled_near_max_share(const std::vector<const EntropyRecord*>& rows);

/// Estimate rows of one group, in run order.
std::vector<const EstimateRecord*> estimate_rows(const ExperimentResults& experiment, int ai,
                                                 const std::string& method,
                                                 const std::string& subset);

/// Runs of one AI, in run order.
std::vector<const RunRecord*> run_rows(const ExperimentResults& experiment, int ai);

// ---- Out-of-sample scores and paired comparisons (scores.csv, held_out.csv) -----------------

/// Names of the two baselines of scores.csv and held_out.csv (docs/formats.md).
inline constexpr const char* kUniformBaseline = "uniform-prior";
inline constexpr const char* kTruthBaseline = "true-theta";

/// A per-run quantity that methods are compared on.
enum class Metric {
  kLogScore,             ///< scores.csv log_score: out of sample, higher is better
  kAngularError,         ///< scores.csv angular_error: degrees, lower is better
  kInSampleLogScore,     ///< scores.csv in_sample_log_score, for contrast
  kHeldOutLogScore,      ///< held_out.csv log_score (fit on other obstacle sets)
  kHeldOutAngularError,  ///< held_out.csv angular_error
  kR2,                   ///< r2.csv r2 of the predictive-mode predictor (the study's measure)
};

/// Short name, e.g. "log score (out of sample)".
std::string to_string(Metric metric);

/// True when larger values are better.
bool higher_is_better(Metric metric);

/// The value of `metric` for each run (keyed by AI and set) of one method and subset; AI 0
/// means every AI. Runs without a value are left out.
std::map<std::pair<int, long long>, double> metric_by_run(const ExperimentResults& experiment,
                                                          int ai, const std::string& method,
                                                          const std::string& subset, Metric metric);

/// Values of `metric` of one method pooled over experiments (AI 0: every AI), in run order.
std::vector<double> metric_values(const std::vector<const ExperimentResults*>& experiments, int ai,
                                  const std::string& method, const std::string& subset,
                                  Metric metric);

/// Methods (and baselines) with rows for `metric`, in table order: the posterior methods, the
/// pooled MLE (held-out only), then the two baselines.
std::vector<std::string> scored_methods(const ExperimentResults& experiment, Metric metric);

/// The paired comparison of methods `a` and `b` over the runs both have (same experiment, AI
/// and obstacle set): the median of a - b and its bootstrap 95% interval
/// (abcirl::paired_median_difference, fixed seed). std::nullopt without a common run.
std::optional<PairedDifference> compare_methods(
    const std::vector<const ExperimentResults*>& experiments, int ai, const std::string& a,
    const std::string& b, const std::string& subset, Metric metric);

/// "+0.012 [-0.003, 0.020]": a median difference with its 95% interval.
std::string format_difference(const PairedDifference& difference, int decimals);

/// How a paired difference reads against zero: "higher", "lower" (the interval excludes 0)
/// or "no difference" (it contains 0).
std::string direction_of(const PairedDifference& difference);

/// Every experiment of `results`, as pointers (for the pooled helpers).
std::vector<const ExperimentResults*> experiment_list(const ResultSet& results);

/// A short alias of a method label for wide tables ("G-E10" for grid/exponential:gamma=10,
/// "W5-GV" for windowed:w=5/gaussian-variance, "LIK", "FE" for fitted-exponential, "MLE", "U",
/// "T"); method_legend() lists
/// them.
std::string method_alias(const std::string& method);

/// "`G-E10` = `grid/exponential:gamma=10`, ...": the legend of the aliases of `methods`.
std::string method_legend(const std::vector<std::string>& methods);

/// Experiment-wide name as the report prints it: the folder's name, plus "(no secondary)" or
/// "(secondary alpha = a)".
std::string experiment_title(const ExperimentResults& experiment);

/// Fixed-precision text of a parameter such as alpha = 0.01 or 0.98, without trailing zeros.
std::string format_parameter(double value);

}  // namespace abcirl::report
