#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/apf_reference_posterior.h>

namespace abcirl {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec2 unit_at(double degrees) {
  const double radians = degrees * std::numbers::pi / 180.0;
  return {std::cos(radians), std::sin(radians)};
}

// Narrows [low, high] to the alphas with c0 + alpha c1 >= 0.
void keep_non_negative(double c0, double c1, double& low, double& high) {
  if (c1 > 0.0) {
    low = std::max(low, -c0 / c1);
  } else if (c1 < 0.0) {
    high = std::min(high, -c0 / c1);
  } else if (c0 < 0.0) {
    high = -1.0;  // never: the interval is empty
    low = 1.0;
  }
}

// grad r_sigma at `point` (docs/model.md 3) over the obstacles within the fast field
// evaluation's reach (a term below 2^-60 of its peak is skipped, docs/model.md 2): the APF
// controller's gradient up to terms that cannot turn a heading.
Vec2 near_repulsive_gradient(const Vec2& point, const Points& obstacles, double sigma) {
  const double variance = sigma * sigma;
  const double reach = 2.0 * variance * kDefaultCutoffExponent;
  Vec2 gradient = Vec2::Zero();
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    const Vec2 offset = point - obstacles.col(j);
    const double squared = offset.squaredNorm();
    if (squared > reach) continue;
    gradient -= offset / variance * gaussian_density(squared, sigma);
  }
  return gradient;
}

}  // namespace

int ApfConsistentSet::consistent_sigmas() const {
  int count = 0;
  for (std::size_t k = 0; k < sigmas.size(); ++k) count += consistent(k) ? 1 : 0;
  return count;
}

ApfConsistentSet apf_consistent_set(const Trajectory& trajectory, std::span<const int> steps,
                                    const std::vector<double>& sigmas, double alpha_low,
                                    double alpha_high) {
  ApfConsistentSet set;
  set.sigmas = sigmas;
  set.alpha_low.assign(sigmas.size(), alpha_low);
  set.alpha_high.assign(sigmas.size(), alpha_high);
  // The steps nearest an obstacle first: they constrain most, so most sigmas are ruled out
  // after a few of them (the intersection does not depend on the order).
  std::vector<std::pair<double, int>> order;
  for (const int t : steps) {
    const auto u = static_cast<std::size_t>(t);
    const Points& obstacles = trajectory.obstacles[u];
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
      nearest =
          std::min(nearest, (trajectory.transitions[u].position - obstacles.col(j)).squaredNorm());
    }
    order.emplace_back(nearest, t);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < sigmas.size(); ++k) {
    throw_if_interrupted();
    double& low = set.alpha_low[k];
    double& high = set.alpha_high[k];
    for (const auto& [nearest, t] : order) {
      const auto u = static_cast<std::size_t>(t);
      const Transition& step = trajectory.transitions[u];
      const Vec2 grad_r =
          near_repulsive_gradient(step.position, trajectory.obstacles[u], sigmas[k]);
      const Vec2 grad_g = attractive_gradient(step.position, step.goal);
      ++set.gradient_evaluations;
      // d(alpha) = a + alpha b; the heading h is kept when d lies in the cone of directions
      // [h - 0.5, h + 0.5) degrees (apf_heading rounds by floor(angle + 0.5)).
      const Vec2 a = -grad_g;
      const Vec2 b = grad_g - grad_r;
      const Vec2 lower_edge = unit_at(step.heading - 0.5);
      const Vec2 upper_edge = unit_at(step.heading + 0.5);
      const Vec2 centre = unit_at(step.heading);
      keep_non_negative(cross(lower_edge, a), cross(lower_edge, b), low, high);
      keep_non_negative(cross(a, upper_edge), cross(b, upper_edge), low, high);
      keep_non_negative(centre.dot(a), centre.dot(b), low, high);
      if (low > high) break;
    }
  }
  return set;
}

}  // namespace abcirl
