#include <cassert>
#include <cmath>
#include <numbers>
#include <vector>

#include <abcirl/evaluation/metrics.h>

namespace abcirl {

Measured r_squared(std::span<const Vec2> observed, std::span<const Vec2> predicted) {
  assert(observed.size() == predicted.size());
  if (observed.size() < 2) return Measured::missing("fewer than 2 steps");
  Vec2 mean = Vec2::Zero();
  for (const Vec2& y : observed) mean += y;
  mean /= static_cast<double>(observed.size());
  double residual = 0.0;
  double total = 0.0;
  double scale = 0.0;
  for (std::size_t t = 0; t < observed.size(); ++t) {
    residual += (predicted[t] - observed[t]).squaredNorm();
    total += (observed[t] - mean).squaredNorm();
    scale += observed[t].squaredNorm();
  }
  // Steps of one heading differ only by rounding (x' - x of different positions), so "no
  // spread" is a spread below 1e-9 of the observations' size, not exactly zero; dividing by
  // it would report R-squared of -1e24 for a perfectly sensible subset.
  if (total <= 1e-18 * scale) return Measured::missing("observations have zero spread");
  return Measured::of(1.0 - residual / total);
}

double entropy_bits(const Eigen::VectorXd& log_probability) {
  double entropy = 0.0;
  for (Eigen::Index i = 0; i < log_probability.size(); ++i) {
    const double log_p = log_probability(i);
    if (std::isfinite(log_p)) entropy -= std::exp(log_p) * log_p;  // 0 log 0 = 0
  }
  entropy /= std::numbers::ln2;
  return entropy > 0.0 ? entropy : 0.0;  // rounding can leave -1e-17 for a point mass
}

int epsilon_degrees(int predicted_heading, int observed_heading) {
  const int difference = std::abs(predicted_heading - observed_heading) % kHeadingCount;
  return difference > 180 ? kHeadingCount - difference : difference;
}

EpsilonDistribution epsilon_distribution(const Eigen::VectorXd& probability,
                                         std::span<const int> predicted_headings,
                                         int observed_heading) {
  EpsilonDistribution distribution{};
  for (std::size_t i = 0; i < predicted_headings.size(); ++i) {
    distribution[static_cast<std::size_t>(epsilon_degrees(
        predicted_headings[i], observed_heading))] += probability(static_cast<Eigen::Index>(i));
  }
  return distribution;
}

int predictive_mode(const Eigen::VectorXd& probability, std::span<const int> predicted_headings) {
  std::array<double, kHeadingCount + 1> mass{};
  for (std::size_t i = 0; i < predicted_headings.size(); ++i) {
    mass[static_cast<std::size_t>(predicted_headings[i])] +=
        probability(static_cast<Eigen::Index>(i));
  }
  int best = 1;
  for (int h = 2; h <= kHeadingCount; ++h) {
    if (mass[static_cast<std::size_t>(h)] > mass[static_cast<std::size_t>(best)]) best = h;
  }
  return best;
}

}  // namespace abcirl
