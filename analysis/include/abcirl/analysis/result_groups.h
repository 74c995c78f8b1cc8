#pragma once

#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

// Selections of the rows of the result tables by AI, method and subset, shared by the tables,
// the figures and the claims of the report so that all three print the same numbers.

/// The study's measure: R-squared of the "maximum posterior predictive" (docs/model.md 5).
inline constexpr const char* kMainPredictor = "predictive-mode";

/// True when `row` belongs to the group of AI `ai` (0: every AI), `method` and `subset`.
bool in_group(const MethodRow& row, int ai, const std::string& method, const std::string& subset);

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

/// Epsilon rows of one group (AI 0: every AI) with at least one step, in run order.
std::vector<const EpsilonRecord*> epsilon_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset);

/// Entropy rows of one group (AI 0: every AI) with at least one step, in run order.
std::vector<const EntropyRecord*> entropy_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset);

/// Estimate rows of one group (AI 0: every AI), in run order.
std::vector<const EstimateRecord*> estimate_rows(const ExperimentResults& experiment, int ai,
                                                 const std::string& method,
                                                 const std::string& subset);

/// Runs of one AI (0: every AI), in run order.
std::vector<const RunRecord*> run_rows(const ExperimentResults& experiment, int ai);

/// Every experiment of `results`, as pointers (for the pooled helpers).
std::vector<const ExperimentResults*> experiment_list(const ResultSet& results);

}  // namespace abcirl
