#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>

#include <Eigen/Core>

#include <abcirl/world/geometry.h>

namespace abcirl {

/// A number that may not exist; when it does not, `value` is NaN and `note` says why
/// (written as "n/a" with that note).
struct Measured {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string note;

  bool exists() const { return note.empty(); }
  static Measured of(double v) { return {v, ""}; }
  static Measured missing(std::string why) {
    return {std::numeric_limits<double>::quiet_NaN(), std::move(why)};
  }
};

/// Multivariate R-squared of Jones (2019), docs/model.md 5:
/// 1 - sum |yhat_t - y_t|^2 / sum |y_t - ybar|^2. Missing for fewer than 2 points or zero
/// spread of the observations.
Measured r_squared(std::span<const Vec2> observed, std::span<const Vec2> predicted);

/// Shannon entropy in bits of a normalised log-probability vector (0 log 0 = 0; docs/model.md 4).
double entropy_bits(const Eigen::VectorXd& log_probability);

/// Angle in whole degrees, 0..180, between the steps of two integer headings (docs/model.md 5,
/// epsilon). Exact: with integer headings the angle is an integer.
int epsilon_degrees(int predicted_heading, int observed_heading);

/// Number of epsilon bins (0..180 degrees).
inline constexpr int kEpsilonBins = 181;

using EpsilonDistribution = std::array<double, kEpsilonBins>;

/// P_t(eps) = sum over particles whose predicted heading is eps degrees from the observed one
/// of their posterior probability (docs/model.md 5).
EpsilonDistribution epsilon_distribution(const Eigen::VectorXd& probability,
                                         std::span<const int> predicted_headings,
                                         int observed_heading);

/// The heading with the largest posterior predictive mass sum_{i: h_i = h} p_i; ties go to the
/// smallest heading (docs/model.md 5, predictive-mode).
int predictive_mode(const Eigen::VectorXd& probability, std::span<const int> predicted_headings);

}  // namespace abcirl
