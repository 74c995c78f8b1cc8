#pragma once

#include <cstdint>
#include <span>

namespace abcirl {

/// A bootstrap interval of the median of paired differences a_k - b_k.
struct PairedDifference {
  int pairs = 0;
  double median_a = 0.0;
  double median_b = 0.0;
  double median_difference = 0.0;  ///< median of a_k - b_k
  double low = 0.0;                ///< 2.5% bootstrap percentile of that median
  double high = 0.0;               ///< 97.5% bootstrap percentile
};

/// The median of the paired differences a_k - b_k (pairs are runs: the same AI and obstacle
/// set) with a percentile bootstrap 95% interval: `resamples` resamples of the pairs with
/// replacement, drawn with std::mt19937_64 seeded with `seed` and the portable index
/// floor(u n), u = (draw >> 11) 2^-53; quantiles by linear interpolation (type 7). The same
/// inputs give the same interval on every platform. Throws std::invalid_argument when the
/// sizes differ or there are no pairs.
PairedDifference paired_median_difference(std::span<const double> a, std::span<const double> b,
                                          std::uint64_t seed = 20100601, int resamples = 2000);

/// The same with a cluster bootstrap (docs/model.md 5, "Intervals"): pair k belongs to cluster
/// clusters[k] (the obstacle set of its run), and each resample draws clusters with
/// replacement, every pair of a drawn cluster entering together, so that runs that share
/// obstacles (the AIs and experiments of one set) are not taken for independent evidence.
/// Cluster draws as above (portable, seeded). With one pair per cluster it is
/// paired_median_difference(). Throws std::invalid_argument when the sizes differ or there
/// are no pairs.
PairedDifference clustered_median_difference(std::span<const double> a, std::span<const double> b,
                                             std::span<const long long> clusters,
                                             std::uint64_t seed = 20100601, int resamples = 2000);

}  // namespace abcirl
