#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {

WeightedLmdpSteps::WeightedLmdpSteps(const Trajectory& trajectory, double sigma,
                                     FieldEvaluation mode)
    : sigma_(sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("WeightedLmdpSteps: sigma must be positive and finite");
  }
  if (trajectory.obstacles.size() != trajectory.transitions.size()) {
    throw std::invalid_argument("WeightedLmdpSteps: the trajectory needs per-step obstacles");
  }
  const Eigen::Index steps = trajectory.size();
  repulsive_.resize(kHeadingCount, steps);
  attractive_.resize(kHeadingCount, steps);
  const BoundaryFieldEvaluator evaluator({sigma}, mode);
  BoundaryFields fields;
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Transition& step = trajectory.transitions[static_cast<std::size_t>(t)];
    if (step.heading < 1 || step.heading > kHeadingCount) {
      throw std::invalid_argument("WeightedLmdpSteps: heading " + std::to_string(step.heading) +
                                  " of step " + std::to_string(t) + " outside 1..360");
    }
    field_terms_ += evaluator.evaluate(
        step.position, trajectory.obstacles[static_cast<std::size_t>(t)], step.goal, fields);
    const Eigen::Index observed = step.heading - 1;
    repulsive_.col(t) = fields.repulsive.col(0).array() - fields.repulsive(observed, 0);
    attractive_.col(t) = fields.attractive.array() - fields.attractive(observed);
  }
}

Eigen::VectorXd WeightedLmdpSteps::log_probabilities(const LmdpWeights& weights) const {
  Eigen::VectorXd result(size());
  Eigen::ArrayXd exponent(kHeadingCount);
  for (Eigen::Index t = 0; t < size(); ++t) {
    exponent = -(weights(0) * repulsive_.col(t).array() + weights(1) * attractive_.col(t).array());
    const double top = exponent.maxCoeff();  // >= 0: the observed state's exponent is 0
    result(t) = -(top + std::log((exponent - top).exp().sum()));
  }
  return result;
}

NllEvaluation WeightedLmdpSteps::evaluate(const LmdpWeights& weights,
                                          const Eigen::VectorXd& step_weights, bool derivatives,
                                          double skip_below) const {
  if (step_weights.size() != size()) {
    throw std::invalid_argument("WeightedLmdpSteps::evaluate: one weight per step");
  }
  NllEvaluation result;
  Eigen::ArrayXd exponent(kHeadingCount);
  Eigen::ArrayXd probability(kHeadingCount);
  for (Eigen::Index t = 0; t < size(); ++t) {
    const double weight = step_weights(t);
    if (weight <= skip_below) continue;
    const auto repulsive = repulsive_.col(t).array();
    const auto attractive = attractive_.col(t).array();
    exponent = -(weights(0) * repulsive + weights(1) * attractive);
    const double top = exponent.maxCoeff();
    probability = (exponent - top).exp();
    const double total = probability.sum();
    result.nll += weight * (top + std::log(total));
    if (!derivatives) continue;
    probability /= total;
    // The observed state's offsets are 0, so the gradient is -E_pi[c]; the Hessian Cov_pi[c]
    // is formed from centred values (two passes) to keep its precision.
    const double mean_r = (probability * repulsive).sum();
    const double mean_g = (probability * attractive).sum();
    const Eigen::ArrayXd centred_r = repulsive - mean_r;
    const Eigen::ArrayXd centred_g = attractive - mean_g;
    result.gradient -= weight * Eigen::Vector2d(mean_r, mean_g);
    const double rr = (probability * centred_r.square()).sum();
    const double gg = (probability * centred_g.square()).sum();
    const double rg = (probability * centred_r * centred_g).sum();
    result.hessian(0, 0) += weight * rr;
    result.hessian(1, 1) += weight * gg;
    result.hessian(0, 1) += weight * rg;
  }
  result.hessian(1, 0) = result.hessian(0, 1);
  return result;
}

namespace {

LmdpWeights project(LmdpWeights w, double beta_min, double beta_max) {
  w = w.cwiseMax(0.0);
  const double beta = w.sum();
  if (beta <= 0.0) return LmdpWeights(0.5 * beta_min, 0.5 * beta_min);
  if (beta < beta_min) w *= beta_min / beta;
  if (beta > beta_max) w *= beta_max / beta;
  return w;
}

}  // namespace

WeightedLmdpFit fit_weighted_lmdp(const WeightedLmdpSteps& steps,
                                  const Eigen::VectorXd& step_weights, const LmdpWeights& start,
                                  double beta_min, double beta_max, double tolerance,
                                  int max_iterations, double skip_below) {
  WeightedLmdpFit fit;
  LmdpWeights w = project(start, beta_min, beta_max);
  const auto finish = [&](const LmdpWeights& weights, double nll) {
    fit.weights = weights;
    fit.beta = weights.sum();
    fit.alpha = fit.beta > 0.0 ? weights(0) / fit.beta : 0.5;
    fit.nll = nll;
    return fit;
  };
  if (step_weights.sum() <= skip_below) {
    fit.converged = true;
    return finish(w, 0.0);
  }
  NllEvaluation current = steps.evaluate(w, step_weights, true, skip_below);
  for (fit.iterations = 0; fit.iterations < max_iterations; ++fit.iterations) {
    // Coordinates held at the bound w_i = 0 whose gradient pushes further out are fixed.
    Eigen::Vector2d direction = Eigen::Vector2d::Zero();
    const bool free_r = w(0) > 0.0 || current.gradient(0) < 0.0;
    const bool free_g = w(1) > 0.0 || current.gradient(1) < 0.0;
    const double ridge = 1e-12 * (current.hessian.trace() + 1e-300);
    if (free_r && free_g) {
      const Eigen::Matrix2d h = current.hessian + ridge * Eigen::Matrix2d::Identity();
      direction = -h.ldlt().solve(current.gradient);
      if (!direction.allFinite() || direction.dot(current.gradient) >= 0.0) {
        direction = -current.gradient.cwiseQuotient(h.diagonal().cwiseMax(1e-300));
      }
    } else if (free_r) {
      direction(0) = -current.gradient(0) / (current.hessian(0, 0) + ridge + 1e-300);
    } else if (free_g) {
      direction(1) = -current.gradient(1) / (current.hessian(1, 1) + ridge + 1e-300);
    }
    const double decrement = -direction.dot(current.gradient);
    if (!(decrement > tolerance)) {
      fit.converged = true;
      break;
    }
    double step = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 50; ++halving, step *= 0.5) {
      const LmdpWeights candidate = project(w + step * direction, beta_min, beta_max);
      const double nll = steps.evaluate(candidate, step_weights, false, skip_below).nll;
      const double predicted = current.gradient.dot(candidate - w);
      if (std::isfinite(nll) && nll <= current.nll + 1e-4 * std::min(predicted, 0.0)) {
        if (nll >= current.nll - 1e-12 * std::abs(current.nll) && halving > 0) break;
        w = candidate;
        current = steps.evaluate(w, step_weights, true, skip_below);
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      fit.converged = true;  // no further decrease at double precision
      break;
    }
  }
  return finish(w, current.nll);
}

}  // namespace abcirl
