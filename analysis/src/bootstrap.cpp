#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

// Type-7 quantile of a sample already sorted (quantile() would sort it again).
double sorted_quantile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lower = static_cast<std::size_t>(std::floor(h));
  const std::size_t upper = std::min(lower + 1, sorted.size() - 1);
  return sorted[lower] + (h - static_cast<double>(lower)) * (sorted[upper] - sorted[lower]);
}

}  // namespace

PairedDifference paired_median_difference(std::span<const double> a, std::span<const double> b,
                                          std::uint64_t seed, int resamples) {
  if (a.size() != b.size()) throw std::invalid_argument("paired difference: sizes differ");
  if (a.empty()) throw std::invalid_argument("paired difference: no pairs");
  if (resamples < 1) throw std::invalid_argument("paired difference: resamples < 1");
  const std::size_t n = a.size();
  std::vector<double> difference(n);
  for (std::size_t k = 0; k < n; ++k) difference[k] = a[k] - b[k];
  PairedDifference result;
  result.pairs = static_cast<int>(n);
  result.median_a = median(a);
  result.median_b = median(b);
  result.median_difference = median(difference);
  std::mt19937_64 generator(seed);
  std::vector<double> medians(static_cast<std::size_t>(resamples));
  std::vector<double> sample(n);
  for (double& resample_median : medians) {
    for (double& value : sample) {
      const double u = static_cast<double>(generator() >> 11) * 0x1.0p-53;
      value = difference[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
    }
    std::sort(sample.begin(), sample.end());
    resample_median = sorted_quantile(sample, 0.5);
  }
  std::sort(medians.begin(), medians.end());
  result.low = sorted_quantile(medians, 0.025);
  result.high = sorted_quantile(medians, 0.975);
  return result;
}

PairedDifference clustered_median_difference(std::span<const double> a, std::span<const double> b,
                                             std::span<const long long> clusters,
                                             std::uint64_t seed, int resamples) {
  if (a.size() != b.size() || a.size() != clusters.size()) {
    throw std::invalid_argument("clustered difference: sizes differ");
  }
  if (a.empty()) throw std::invalid_argument("clustered difference: no pairs");
  if (resamples < 1) throw std::invalid_argument("clustered difference: resamples < 1");
  // The pairs' differences grouped by cluster, clusters in order of first appearance.
  std::vector<long long> ids;
  std::vector<std::vector<double>> members;
  std::vector<double> difference(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    difference[k] = a[k] - b[k];
    const auto found = std::find(ids.begin(), ids.end(), clusters[k]);
    if (found == ids.end()) {
      ids.push_back(clusters[k]);
      members.push_back({difference[k]});
    } else {
      members[static_cast<std::size_t>(found - ids.begin())].push_back(difference[k]);
    }
  }
  PairedDifference result;
  result.pairs = static_cast<int>(a.size());
  result.median_a = median(a);
  result.median_b = median(b);
  result.median_difference = median(difference);
  const std::size_t n = members.size();
  std::mt19937_64 generator(seed);
  std::vector<double> medians(static_cast<std::size_t>(resamples));
  std::vector<double> sample;
  for (double& resample_median : medians) {
    sample.clear();
    for (std::size_t draw = 0; draw < n; ++draw) {
      const double u = static_cast<double>(generator() >> 11) * 0x1.0p-53;
      const auto& cluster =
          members[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
      sample.insert(sample.end(), cluster.begin(), cluster.end());
    }
    std::sort(sample.begin(), sample.end());
    resample_median = sorted_quantile(sample, 0.5);
  }
  std::sort(medians.begin(), medians.end());
  result.low = sorted_quantile(medians, 0.025);
  result.high = sorted_quantile(medians, 0.975);
  return result;
}

}  // namespace abcirl
