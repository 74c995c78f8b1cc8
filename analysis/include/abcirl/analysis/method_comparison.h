#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/results/records.h>

namespace abcirl {

// Per-run values of the out-of-sample scores (scores.csv, held_out.csv) and of R-squared, and
// the paired comparisons of methods on them.

/// Names of the baselines of scores.csv and held_out.csv (docs/model.md 5, "Baselines").
inline constexpr const char* kUniformBaseline = "uniform-heading";
inline constexpr const char* kPriorPredictiveBaseline = "prior-predictive";
inline constexpr const char* kOracleBaseline = "oracle-plug-in";
inline constexpr const char* kTrueControllerBaseline = "true-controller";

/// True for the name of a baseline.
bool is_baseline(const std::string& method);

/// A per-run quantity that methods are compared on.
enum class Metric {
  kLogScore,          ///< scores.csv log_score: sequential forecasts, nats, higher is better
  kCrps,              ///< scores.csv crps: degrees, lower is better
  kModeError,         ///< scores.csv mode_error: the point forecast's angle, degrees
  kHeldOutLogScore,   ///< held_out.csv log_score (fitted on other obstacle sets)
  kHeldOutCrps,       ///< held_out.csv crps
  kHeldOutModeError,  ///< held_out.csv mode_error
  kR2,                ///< r2.csv r2 of the predictive-mode predictor (the study's measure)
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
/// differences a - b over the keys both have, in key order, with its cluster bootstrap 95%
/// interval over obstacle sets (abcirl::clustered_median_difference, fixed seed; docs/model.md
/// 5, "Intervals"): `set_of(key)` is the obstacle set of a key's run. std::nullopt without a
/// common key.
template <typename Key, typename SetOf>
std::optional<PairedDifference> paired_by_key(const std::map<Key, double>& a,
                                              const std::map<Key, double>& b, SetOf set_of) {
  std::vector<double> first, second;
  std::vector<long long> sets;
  for (const auto& [key, value] : a) {
    const auto other = b.find(key);
    if (other == b.end()) continue;
    first.push_back(value);
    second.push_back(other->second);
    sets.push_back(set_of(key));
  }
  if (first.empty()) return std::nullopt;
  return clustered_median_difference(first, second, sets);
}

/// Runs of `experiments` that repeat a trajectory of an earlier run of the list (the same AI and
/// trajectory checksum, RunRecord::trajectory_checksum), as (experiment index, AI, set): such a
/// run is one observation, counted once (AI 2's runs when its secondary never engages).
std::set<std::tuple<std::size_t, int, long long>> repeated_runs(
    const std::vector<const ExperimentResults*>& experiments);

/// The paired comparison of methods `a` and `b` over the runs both have (same experiment, AI
/// and obstacle set), repeated trajectories counted once (repeated_runs()) and, on held-out
/// scores, runs where one forecasts identically to the other by construction left out
/// (HeldOutRecord::identical_to); a cluster bootstrap over obstacle sets. std::nullopt without
/// a common run.
std::optional<PairedDifference> compare_methods(
    const std::vector<const ExperimentResults*>& experiments, int ai, const std::string& a,
    const std::string& b, const std::string& subset, Metric metric);

/// True when `a` and `b` have held-out rows and forecast identically by construction on every
/// run both have (compare_methods() then has no pair).
bool identical_by_construction(const std::vector<const ExperimentResults*>& experiments,
                               const std::string& a, const std::string& b);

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
