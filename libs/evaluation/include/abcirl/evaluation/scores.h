#pragma once

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/world/geometry.h>

namespace abcirl {

/// Weight lambda of the uniform heading distribution mixed into every predictive before it is
/// scored (docs/formats.md, scores.csv): q~(h) = (1 - lambda) q(h) + lambda / 360. A grid
/// posterior's predictive puts all its mass on the few headings its cells choose, and a
/// point-mass predictive (a plug-in estimate, the true-theta ceiling) on one, so an unsmoothed
/// log score would be -infinity at the first miss. With lambda = 0.01 a miss costs
/// log(0.01 / 360) = -10.5 nats, a certain hit log(0.99 + 0.01 / 360) = -0.01.
inline constexpr double kPredictiveFloor = 0.01;

/// A predictive distribution over the 360 integer headings (docs/model.md 5): the posterior
/// mass of the cells whose RL heading is h, sum_i p_i [h*_i = h].
class HeadingPredictive {
 public:
  /// The predictive of particles with probabilities `probability` and RL headings `headings`.
  HeadingPredictive(const Eigen::VectorXd& probability, std::span<const int> headings);
  /// All mass on one heading (a plug-in estimate).
  static HeadingPredictive point(int heading);

  /// The most probable heading; ties go to the smallest (as predictive_mode() in metrics.h).
  int mode() const;
  /// Natural log of the smoothed predictive (kPredictiveFloor) at `observed` (1..360).
  double log_score(int observed) const;

 private:
  HeadingPredictive() = default;
  std::array<double, kHeadingCount + 1> mass_{};  // index = heading; 0 unused
};

/// Sums of per-step scores over a set of steps.
struct ScoreSums {
  int n = 0;
  double log_score = 0.0;      ///< sum of log_score(observed), nats
  double angular_error = 0.0;  ///< sum of epsilon(mode, observed), degrees
  void add(double log_score_value, int angular_error_degrees) {
    ++n;
    log_score += log_score_value;
    angular_error += angular_error_degrees;
  }
};

}  // namespace abcirl
