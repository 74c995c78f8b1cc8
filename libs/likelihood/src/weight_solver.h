#pragma once

// The projected Newton solve of the weights at one sigma (fit_weights, lmdp_likelihood.h), for
// any data set with LikelihoodData's evaluate() / nll() over columns and sigma(): the
// double-precision LikelihoodData and the single-precision ScanData of the profile scan share
// it. Private to libs/likelihood.

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl {
namespace weight_solver {

inline void check_bounds(const WeightBounds& bounds) {
  if (!(0.0 <= bounds.alpha_min && bounds.alpha_min <= bounds.alpha_max &&
        bounds.alpha_max <= 1.0)) {
    throw std::invalid_argument("weight bounds: need 0 <= alpha_min <= alpha_max <= 1");
  }
  if (!(0.0 < bounds.beta_min && bounds.beta_min <= bounds.beta_max &&
        std::isfinite(bounds.beta_max))) {
    throw std::invalid_argument("weight bounds: need 0 < beta_min <= beta_max < infinity");
  }
}

// The quadratic model q(d) = g.d + d'Hd / 2 of the NLL around the current weights.
struct QuadraticModel {
  Eigen::Vector2d gradient;
  Eigen::Matrix2d hessian;
  double operator()(const Eigen::Vector2d& step) const {
    return gradient.dot(step) + 0.5 * step.dot(hessian * step);
  }
};

inline bool feasible(const LmdpWeights& weights, const WeightBounds& bounds) {
  const double beta = weights.sum();
  if (!(beta >= bounds.beta_min && beta <= bounds.beta_max)) return false;
  const double alpha = weights(0) / beta;
  return alpha >= bounds.alpha_min && alpha <= bounds.alpha_max;
}

// Minimises the model exactly over the feasible quadrilateral shifted to `weights` (a convex
// QP in two variables): the unconstrained Newton point when it is feasible and the model is
// strictly convex, otherwise the best point on the four edges (the minimum of a convex
// quadratic over a polygon lies on its boundary unless it is the interior Newton point).
// Returns the step.
inline Eigen::Vector2d minimise_model(const QuadraticModel& model, const LmdpWeights& weights,
                                      const std::array<LmdpWeights, 4>& vertices,
                                      const WeightBounds& bounds) {
  const Eigen::Matrix2d& h = model.hessian;
  const double determinant = h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0);
  if (h(0, 0) > 0.0 && determinant > 1e-14 * h(0, 0) * h(1, 1)) {
    const Eigen::Vector2d newton = -h.inverse() * model.gradient;
    if (feasible(weights + newton, bounds)) return newton;
  }
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_value = 0.0;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const Eigen::Vector2d start = vertices[k] - weights;
    const Eigen::Vector2d edge = vertices[(k + 1) % vertices.size()] - vertices[k];
    const double curvature = edge.dot(h * edge);
    const double slope = model.gradient.dot(edge) + start.dot(h * edge);
    double s = 0.0;
    if (curvature > 0.0) {
      s = std::clamp(-slope / curvature, 0.0, 1.0);
    } else {
      s = model(start + edge) < model(start) ? 1.0 : 0.0;
    }
    const Eigen::Vector2d candidate = start + s * edge;
    const double candidate_value = model(candidate);
    if (candidate_value < best_value) {
      best_value = candidate_value;
      best = candidate;
    }
  }
  return best;
}

inline std::string describe(const LmdpWeights& weights) {
  return "(w_r, w_g) = (" + std::to_string(weights(0)) + ", " + std::to_string(weights(1)) + ")";
}

}  // namespace weight_solver

// Minimises the NLL of `data` over `columns` at its current sigma (see fit_weights).
template <typename Data>
WeightFit solve_weights(const Data& data, std::span<const int> columns, const WeightBounds& bounds,
                        const LmdpWeights& start, const WeightSolverOptions& options) {
  using namespace weight_solver;
  check_bounds(bounds);
  // The feasible quadrilateral {beta (alpha, 1 - alpha)}, counter-clockwise.
  const std::array<LmdpWeights, 4> vertices = {lmdp_weights(bounds.alpha_min, bounds.beta_min),
                                               lmdp_weights(bounds.alpha_max, bounds.beta_min),
                                               lmdp_weights(bounds.alpha_max, bounds.beta_max),
                                               lmdp_weights(bounds.alpha_min, bounds.beta_max)};
  const std::string where = "weight fit at sigma " + std::to_string(data.sigma()) + ": ";
  const auto check = [&](const NllEvaluation& evaluation, const LmdpWeights& weights) {
    if (!std::isfinite(evaluation.nll) || !evaluation.gradient.allFinite() ||
        !evaluation.hessian.allFinite()) {
      throw NumericalError(where + "NLL or its derivatives not finite at " + describe(weights));
    }
  };
  WeightFit fit;
  LmdpWeights weights = project_weights(start, bounds);
  NllEvaluation current = data.evaluate(weights, columns);
  ++fit.evaluations;
  check(current, weights);
  bool converged = false;
  for (; fit.iterations < options.max_iterations; ++fit.iterations) {
    throw_if_interrupted();  // each iteration evaluates the NLL on every step
    const QuadraticModel model{current.gradient, current.hessian};
    Eigen::Vector2d step = minimise_model(model, weights, vertices, bounds);
    const double decrement = -model(step);
    // Above the optimum in beta the policy is nearly deterministic, the curvature
    // exponentially small and the Newton step lands far below the optimum (then climbs back
    // in several steps): a step that would more than halve beta is shortened to halve it.
    // The shortened step is still feasible (the feasible set is convex) and a descent step.
    const double beta = weights.sum();
    const double new_beta = beta + step.sum();
    if (new_beta < 0.5 * beta) step *= 0.5 * beta / (beta - new_beta);
    const double slope = current.gradient.dot(step);
    // Below the tolerance, or at the rounding level of the sum itself: nothing left to gain.
    const double rounding =
        Data::kRelativeRounding * (std::abs(current.nll) + static_cast<double>(columns.size()));
    if (decrement <= std::max(options.tolerance, rounding) || !(slope < 0.0)) {
      converged = true;
      break;
    }
    // Backtracking along the step (Armijo, c = 1e-4). The NLL is convex along the line, so a
    // safeguarded quadratic interpolation finds an acceptable step in a few evaluations even
    // when the model's minimiser lies on a far vertex.
    double fraction = 1.0;
    bool accepted = false;
    LmdpWeights trial;
    NllEvaluation trial_evaluation;
    for (int backtrack = 0; backtrack < 80; ++backtrack) {
      trial = project_weights(weights + fraction * step, bounds);
      // The full step is usually accepted, so it is evaluated with its derivatives at once.
      if (backtrack == 0) {
        trial_evaluation = data.evaluate(trial, columns);
      } else {
        trial_evaluation.nll = data.nll(trial, columns);
      }
      ++fit.evaluations;
      const double trial_nll = trial_evaluation.nll;
      if (std::isfinite(trial_nll) && trial_nll <= current.nll + 1e-4 * fraction * slope) {
        accepted = true;
        if (backtrack > 0) {
          trial_evaluation = data.evaluate(trial, columns);
          ++fit.evaluations;
        }
        break;
      }
      double next = 0.5 * fraction;
      if (std::isfinite(trial_nll)) {
        const double excess = trial_nll - current.nll - slope * fraction;
        if (excess > 0.0) next = -slope * fraction * fraction / (2.0 * excess);
      }
      fraction = std::clamp(next, 0.1 * fraction, 0.5 * fraction);
    }
    if (!accepted) {
      if (decrement <= 1e3 * rounding) {
        converged = true;  // rounding-limited at the optimum
        break;
      }
      throw NumericalError(where + "line search failed at " + describe(weights) +
                           " (Newton decrement " + std::to_string(decrement) + ")");
    }
    weights = trial;
    current = trial_evaluation;
    check(current, weights);
  }
  if (!converged) {
    throw NumericalError(where + "no convergence in " + std::to_string(options.max_iterations) +
                         " Newton iterations at " + describe(weights));
  }
  fit.weights = weights;
  fit.beta = weights.sum();
  fit.alpha = weights(0) / fit.beta;
  fit.nll = current.nll;
  return fit;
}

}  // namespace abcirl
