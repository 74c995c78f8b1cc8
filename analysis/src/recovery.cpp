#include <algorithm>
#include <cmath>
#include <limits>

#include <abcirl/analysis/recovery.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The median, NaN when empty.
double median_of(const std::vector<double>& values) {
  return values.empty() ? kNaN : median(values);
}

}  // namespace

RecoverySummary summarize_recovery(std::span<const PooledEstimate> estimates, double truth,
                                   double z) {
  RecoverySummary summary;
  std::vector<double> values, se, robust_se;
  for (const PooledEstimate& estimate : estimates) {
    if (!std::isfinite(estimate.value)) continue;
    if (!estimate.identified) {
      ++summary.not_identified;
      continue;
    }
    values.push_back(estimate.value);
    const double error = std::abs(estimate.value - truth);
    if (std::isfinite(estimate.se) && estimate.se > 0.0) {
      se.push_back(estimate.se);
      ++summary.wald_intervals;
      summary.wald_covered += error <= z * estimate.se ? 1 : 0;
    }
    if (std::isfinite(estimate.robust_se) && estimate.robust_se > 0.0) {
      robust_se.push_back(estimate.robust_se);
      ++summary.robust_intervals;
      summary.robust_covered += error <= z * estimate.robust_se ? 1 : 0;
    }
  }
  summary.runs = static_cast<int>(values.size());
  summary.median = median_of(values);
  summary.median_se = median_of(se);
  summary.median_robust_se = median_of(robust_se);
  summary.spread = kNaN;
  if (values.size() >= 2) {
    double mean = 0.0;
    for (const double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double squares = 0.0;
    for (const double v : values) squares += (v - mean) * (v - mean);
    summary.spread = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  return summary;
}

Coverage interval_coverage(std::span<const PooledEstimate> estimates,
                           std::span<const double> targets, IntervalKind kind, double z) {
  Coverage coverage;
  for (std::size_t k = 0; k < estimates.size() && k < targets.size(); ++k) {
    const PooledEstimate& e = estimates[k];
    const double target = targets[k];
    if (!e.identified || !std::isfinite(e.value) || !std::isfinite(target)) continue;
    double lower = kNaN;
    double upper = kNaN;
    if (kind == IntervalKind::kProfile) {
      lower = e.profile_lower;
      upper = e.profile_upper;
    } else {
      const double se = kind == IntervalKind::kObservedInformation ? e.se
                        : kind == IntervalKind::kSandwich          ? e.robust_se
                        : kind == IntervalKind::kHac               ? e.hac_se
                                                                   : e.bootstrap_se;
      if (std::isfinite(se) && se > 0.0) {
        lower = e.value - z * se;
        upper = e.value + z * se;
      }
    }
    if (!std::isfinite(lower) || !std::isfinite(upper)) continue;
    ++coverage.intervals;
    coverage.covered += lower <= target && target <= upper ? 1 : 0;
  }
  return coverage;
}

std::vector<double> leave_one_out_pseudo_true(std::span<const PooledEstimate> estimates) {
  std::vector<double> targets;
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    std::vector<double> others;
    for (std::size_t j = 0; j < estimates.size(); ++j) {
      if (j != k && estimates[j].identified && std::isfinite(estimates[j].value)) {
        others.push_back(estimates[j].value);
      }
    }
    targets.push_back(median_of(std::move(others)));
  }
  return targets;
}

double distance_to_grid(double value, std::span<const double> grid) {
  double best = kNaN;
  for (const double point : grid) {
    const double distance = std::abs(value - point);
    if (!(distance >= best)) best = distance;
  }
  return best;
}

}  // namespace abcirl
