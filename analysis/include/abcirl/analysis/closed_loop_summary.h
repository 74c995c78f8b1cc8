#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// A mean over runs with a cluster-bootstrap 95% interval.
struct ClusterMean {
  int values = 0;
  int clusters = 0;
  double mean = 0.0;
  double low = 0.0;   ///< 2.5% bootstrap percentile of the mean
  double high = 0.0;  ///< 97.5% bootstrap percentile
};

/// The mean of `values` with a percentile bootstrap 95% interval that resamples the clusters
/// (`clusters[k]` is the cluster of `values[k]`; here the obstacle sets, since the runs of one
/// set share its obstacles and are not independent): `resamples` times, as many clusters as
/// there are are drawn with replacement (std::mt19937_64 seeded with `seed`, the portable index
/// floor(u n), u = (draw >> 11) 2^-53) and the mean is taken over all the values of the drawn
/// clusters. std::nullopt for no values; std::invalid_argument when the sizes differ.
std::optional<ClusterMean> cluster_bootstrap_mean(std::span<const double> values,
                                                  std::span<const long long> clusters,
                                                  std::uint64_t seed = 20100601,
                                                  int resamples = 2000);

/// One fitted controller's closed-loop behaviour over the test runs of an experiment, against
/// the demonstrator's on the same runs (docs/formats.md, held_out_closed_loop.csv).
struct ClosedLoopRow {
  std::string method;
  std::string policy;  ///< rl or lmdp (observed for the demonstrator's own row)
  int runs = 0;
  int seeds = 0;  ///< per run
  /// Simulated minus observed, per run (each run's mean over seeds), mean over runs.
  std::optional<ClusterMean> goals;
  std::optional<ClusterMean> collisions;
  /// Over the runs where both collected a goal; `first_goal_missed` counts the runs where no
  /// seed of the model did.
  std::optional<ClusterMean> first_goal;
  int first_goal_missed = 0;
  /// Mean distance to the observed path over the first 100 and 500 steps.
  std::optional<ClusterMean> distance_100;
  std::optional<ClusterMean> distance_500;
};

/// The demonstrator's own behaviour on the test runs (absolute values) and every model's
/// against it, in the order of the table (the truth first, then the methods).
struct ClosedLoopSummary {
  ClosedLoopRow observed;  ///< goals, collisions, first_goal: the demonstrator's means
  std::vector<ClosedLoopRow> models;
};

/// Pairs every model row with the demonstrator row of its run. Rows of a run without a
/// demonstrator row are left out.
ClosedLoopSummary summarize_closed_loop(const std::vector<ClosedLoopRecord>& records);

}  // namespace abcirl
