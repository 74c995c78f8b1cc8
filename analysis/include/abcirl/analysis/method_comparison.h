#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/results/records.h>

namespace abcirl {

// Per-run values of the out-of-sample scores (scores.csv, held_out.csv) and of R-squared, and
// the paired comparisons of methods on them.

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

/// Values keyed by whatever pairs two samples (run, method, ...): the median of the paired
/// differences a - b over the keys both have, in key order, with its bootstrap 95% interval
/// (abcirl::paired_median_difference, fixed seed). std::nullopt without a common key.
template <typename Key>
std::optional<PairedDifference> paired_by_key(const std::map<Key, double>& a,
                                              const std::map<Key, double>& b) {
  std::vector<double> first, second;
  for (const auto& [key, value] : a) {
    const auto other = b.find(key);
    if (other == b.end()) continue;
    first.push_back(value);
    second.push_back(other->second);
  }
  if (first.empty()) return std::nullopt;
  return paired_median_difference(first, second);
}

/// The paired comparison of methods `a` and `b` over the runs both have (same experiment, AI
/// and obstacle set): paired_by_key() of their values of `metric`. std::nullopt without a
/// common run.
std::optional<PairedDifference> compare_methods(
    const std::vector<const ExperimentResults*>& experiments, int ai, const std::string& a,
    const std::string& b, const std::string& subset, Metric metric);

/// Which way a paired difference a - b points: kHigher when its 95% interval lies above 0,
/// kLower when it lies below, kNoDifference when it contains 0.
enum class Direction { kHigher, kLower, kNoDifference };
Direction direction_of(const PairedDifference& difference);

/// How many of `methods` score higher than `reference` on `metric`, the same, or lower
/// (direction_of() of compare_methods()); methods without a common run are not counted.
struct DirectionCounts {
  int higher = 0;
  int no_difference = 0;
  int lower = 0;
};
DirectionCounts count_directions(const std::vector<const ExperimentResults*>& experiments,
                                 const std::vector<std::string>& methods,
                                 const std::string& reference, const std::string& subset,
                                 Metric metric);

/// The method of `methods` with the best median of `metric` over every run of `experiments`
/// (the highest, or the lowest where lower is better), the first of equals; "" when none has
/// a value.
std::string best_method(const std::vector<const ExperimentResults*>& experiments,
                        const std::vector<std::string>& methods, const std::string& subset,
                        Metric metric);

}  // namespace abcirl
