#pragma once

#include <span>
#include <vector>

#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The exact posterior of deterministic APF data under a uniform prior: the APF controller
/// (docs/model.md 3) rounds its heading to whole degrees, so the likelihood of a trajectory is 1
/// for the (sigma, alpha) whose controller reproduces every observed heading and 0 elsewhere,
/// and the posterior is uniform on that consistent set. At a fixed sigma the APF direction
/// d(alpha) = -(alpha grad r + (1 - alpha) grad g) moves along a line as alpha varies, so the
/// alphas that give heading h (d within [h - 0.5, h + 0.5) degrees) form one interval, the
/// intersection of three half-lines; the consistent set at that sigma is the intersection of
/// the steps' intervals, exact up to the rounding of their ends.
struct ApfConsistentSet {
  std::vector<double> sigmas;          ///< the sigmas examined, as given
  std::vector<double> alpha_low;       ///< per sigma, the consistent alphas [low, high];
  std::vector<double> alpha_high;      ///< low > high when there is none
  long long gradient_evaluations = 0;  ///< (sigma, step) pairs examined, for cost accounting

  bool consistent(std::size_t k) const { return alpha_low[k] <= alpha_high[k]; }
  /// Sigmas with a non-empty interval.
  int consistent_sigmas() const;
};

/// The consistent set of `steps` of `trajectory` at each of `sigmas` (positive), alphas within
/// [alpha_low, alpha_high]. The steps are taken nearest obstacle first, and a sigma stops being
/// examined at the first step that empties its interval.
ApfConsistentSet apf_consistent_set(const Trajectory& trajectory, std::span<const int> steps,
                                    const std::vector<double>& sigmas, double alpha_low,
                                    double alpha_high);

}  // namespace abcirl
