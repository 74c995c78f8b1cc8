#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <abcirl/numerics/statistics.h>

namespace abcirl {

double quantile(std::span<const double> values, double p) {
  if (values.empty()) throw std::invalid_argument("quantile of an empty sample");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("quantile: p outside [0, 1]");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const double position = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

// The middle order statistic, or the mean of the two middle ones: written out rather than as
// quantile(0.5), whose interpolation a + 0.5 (b - a) can differ from (a + b) / 2 in the last bit.
double median(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("median of an empty sample");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

std::optional<double> median_or_none(std::span<const double> values) {
  if (values.empty()) return std::nullopt;
  return median(values);
}

double mean(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("mean of an empty sample");
  double sum = 0.0;
  for (const double value : values) sum += value;
  return sum / static_cast<double>(values.size());
}

std::optional<Summary> summarize(std::span<const double> values) {
  if (values.empty()) return std::nullopt;
  Summary summary;
  summary.count = static_cast<int>(values.size());
  summary.median = median(values);
  summary.lower_quartile = quantile(values, 0.25);
  summary.upper_quartile = quantile(values, 0.75);
  summary.mean = mean(values);
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  summary.minimum = *low;
  summary.maximum = *high;
  return summary;
}

std::optional<double> pearson_correlation(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("pearson_correlation: sizes differ");
  if (x.size() < 3) return std::nullopt;
  const double mean_x = mean(x);
  const double mean_y = mean(y);
  double sxx = 0.0;
  double syy = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mean_x;
    const double dy = y[i] - mean_y;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  // Spread below rounding noise counts as none: a share of 1.0 in every run must give n/a.
  const double scale_x = std::max(std::abs(mean_x), 1.0);
  const double scale_y = std::max(std::abs(mean_y), 1.0);
  const double tiny = 1e-24 * static_cast<double>(x.size());
  if (sxx <= tiny * scale_x * scale_x || syy <= tiny * scale_y * scale_y) return std::nullopt;
  const double r = sxy / std::sqrt(sxx * syy);
  return std::clamp(r, -1.0, 1.0);
}

int count_above(std::span<const double> values, double threshold) {
  return static_cast<int>(
      std::count_if(values.begin(), values.end(), [&](double v) { return v > threshold; }));
}

}  // namespace abcirl
