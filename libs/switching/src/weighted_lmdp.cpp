#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include <abcirl/numerics/fast_exp.h>
#include <abcirl/numerics/lane_sum.h>
#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {

WeightedLmdpSteps::WeightedLmdpSteps(const Trajectory& trajectory, double sigma,
                                     FieldEvaluation field_evaluation)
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
  const BoundaryFieldEvaluator evaluator({sigma}, field_evaluation);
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

namespace {

// One step's -log pi_w(b_t) and, when asked, the moments of c = (dr, dg) under pi_w: the hot
// loop of the LMDP stage, 360 boundary states a step. Plain loops with `omp simd` and the
// vectorisable fast_exp (numerics/fast_exp.h), so the compiler vectorises them; sums go
// through kBlockSize lane partials added in a fixed order. As in the likelihood library,
// blocks of boundary states whose exponents all lie more than 60 ln 2 below the largest are
// skipped: together they move the sum (at least 1) by less than 360 * 2^-60.
constexpr int kBlockSize = 8;
constexpr int kBlockCount = kHeadingCount / kBlockSize;
static_assert(kHeadingCount % kBlockSize == 0);
constexpr double kNegligibleExponent = 41.58883083359672;  // 60 ln 2

struct StepMoments {
  double nll = 0.0;
  double mean_r = 0.0, mean_g = 0.0;
  double rr = 0.0, rg = 0.0, gg = 0.0;
};

void step_moments(const double* __restrict repulsive, const double* __restrict attractive,
                  const LmdpWeights& weights, bool derivatives, StepMoments& out) {
  alignas(64) std::array<double, kHeadingCount> value;
  const double w_r = weights(0);
  const double w_g = weights(1);
#pragma omp simd
  for (int b = 0; b < kHeadingCount; ++b) value[b] = -(w_r * repulsive[b] + w_g * attractive[b]);
  std::array<double, kBlockCount> block_top;
  double top = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < kBlockCount; ++k) {
    double m = value[static_cast<std::size_t>(k * kBlockSize)];
    for (int lane = 1; lane < kBlockSize; ++lane) {
      m = std::max(m, value[static_cast<std::size_t>(k * kBlockSize + lane)]);
    }
    block_top[static_cast<std::size_t>(k)] = m;
    top = std::max(top, m);
  }
  std::array<int, kBlockCount> kept;
  int kept_count = 0;
  const double threshold = top - kNegligibleExponent;
  for (int k = 0; k < kBlockCount; ++k) {
    kept[static_cast<std::size_t>(kept_count)] = k;
    kept_count += block_top[static_cast<std::size_t>(k)] > threshold ? 1 : 0;
  }
  alignas(64) std::array<double, kBlockSize> sum{}, sum_r{}, sum_g{};
  for (int n = 0; n < kept_count; ++n) {
    const int first = kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const int b = first + lane;
      const double weight = fast_math::fast_exp(std::max(value[b] - top, fast_math::kFastExpFloor));
      value[b] = weight;
      sum[lane] += weight;
      sum_r[lane] += weight * repulsive[b];
      sum_g[lane] += weight * attractive[b];
    }
  }
  const double total = lane_sum(sum);
  out.nll = top + std::log(total);
  if (!derivatives) return;
  const double mean_r = lane_sum(sum_r) / total;
  const double mean_g = lane_sum(sum_g) / total;
  alignas(64) std::array<double, kBlockSize> rr{}, rg{}, gg{};
  for (int n = 0; n < kept_count; ++n) {
    const int first = kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const int b = first + lane;
      const double dr = repulsive[b] - mean_r;
      const double dg = attractive[b] - mean_g;
      rr[lane] += value[b] * dr * dr;
      rg[lane] += value[b] * dr * dg;
      gg[lane] += value[b] * dg * dg;
    }
  }
  out.mean_r = mean_r;
  out.mean_g = mean_g;
  out.rr = lane_sum(rr) / total;
  out.rg = lane_sum(rg) / total;
  out.gg = lane_sum(gg) / total;
}

}  // namespace

Eigen::VectorXd WeightedLmdpSteps::log_probabilities(const LmdpWeights& weights) const {
  Eigen::VectorXd result(size());
  StepMoments moments;
  for (Eigen::Index t = 0; t < size(); ++t) {
    step_moments(repulsive_.col(t).data(), attractive_.col(t).data(), weights, false, moments);
    result(t) = -moments.nll;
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
  StepMoments moments;
  for (Eigen::Index t = 0; t < size(); ++t) {
    const double weight = step_weights(t);
    if (weight <= skip_below) continue;
    step_moments(repulsive_.col(t).data(), attractive_.col(t).data(), weights, derivatives,
                 moments);
    result.nll += weight * moments.nll;
    if (!derivatives) continue;
    // The observed state's offsets are 0, so the gradient is -E_pi[c] and the Hessian
    // Cov_pi[c] (formed from centred values, two passes, to keep its precision).
    result.gradient -= weight * Eigen::Vector2d(moments.mean_r, moments.mean_g);
    result.hessian(0, 0) += weight * moments.rr;
    result.hessian(1, 1) += weight * moments.gg;
    result.hessian(0, 1) += weight * moments.rg;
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
  fit.evaluations = 1;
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
    // Backtracking (Armijo). Candidates are evaluated with their derivatives: the full Newton
    // step is nearly always accepted, and then the next iteration needs them anyway.
    double step = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 50; ++halving, step *= 0.5) {
      const LmdpWeights candidate = project(w + step * direction, beta_min, beta_max);
      const NllEvaluation trial = steps.evaluate(candidate, step_weights, true, skip_below);
      ++fit.evaluations;
      const double predicted = current.gradient.dot(candidate - w);
      if (std::isfinite(trial.nll) && trial.nll <= current.nll + 1e-4 * std::min(predicted, 0.0)) {
        if (trial.nll >= current.nll - 1e-12 * std::abs(current.nll) && halving > 0) break;
        w = candidate;
        current = trial;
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

namespace {

// The tied problem in z = (alpha_1 beta, alpha_2 beta, beta): w_c = (z_c, z_3 - z_c).
struct TiedPoint {
  Eigen::Vector3d z;
  LmdpWeights first() const { return LmdpWeights(z(0), z(2) - z(0)); }
  LmdpWeights second() const { return LmdpWeights(z(1), z(2) - z(1)); }
};

Eigen::Vector3d project_tied(Eigen::Vector3d z, double beta_min, double beta_max) {
  const double beta = std::clamp(z(2), beta_min, beta_max);
  // Keep each controller's alpha = z_c / beta where it was, clamped to [0, 1].
  const double scale = z(2) > 0.0 ? beta / z(2) : 1.0;
  for (int c = 0; c < 2; ++c) z(c) = std::clamp(z(c) * scale, 0.0, beta);
  z(2) = beta;
  return z;
}

struct TiedEvaluation {
  double nll = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

// Chain rule from the two 2x2 problems: dw_c/dz = [[e_c], [e_3 - e_c]].
TiedEvaluation evaluate_tied(const WeightedLmdpSteps& first, const Eigen::VectorXd& first_weights,
                             const WeightedLmdpSteps& second, const Eigen::VectorXd& second_weights,
                             const TiedPoint& point, double skip_below) {
  const NllEvaluation a = first.evaluate(point.first(), first_weights, true, skip_below);
  const NllEvaluation b = second.evaluate(point.second(), second_weights, true, skip_below);
  TiedEvaluation result;
  result.nll = a.nll + b.nll;
  const NllEvaluation* parts[2] = {&a, &b};
  for (int c = 0; c < 2; ++c) {
    Eigen::Matrix<double, 2, 3> jacobian = Eigen::Matrix<double, 2, 3>::Zero();
    jacobian(0, c) = 1.0;
    jacobian(1, c) = -1.0;
    jacobian(1, 2) = 1.0;
    result.gradient += jacobian.transpose() * parts[c]->gradient;
    result.hessian += jacobian.transpose() * parts[c]->hessian * jacobian;
  }
  return result;
}

// The directions in z the Newton step may move along (the columns of the result; none when
// every coordinate is held): a controller's z_c unless it sits at alpha = 0 (z_c = 0) or
// alpha = 1 (z_c = beta) with the gradient pushing further out; beta unless at a bound likewise.
// A controller held at alpha = 1 moves with beta (z_c = z_3): its column joins beta's.
Eigen::MatrixXd free_directions(const TiedPoint& point, const TiedEvaluation& current,
                                double beta_min, double beta_max) {
  Eigen::Matrix3d basis = Eigen::Matrix3d::Zero();
  int free_count = 0;
  Eigen::Vector3d beta_direction(0.0, 0.0, 1.0);
  for (int c = 0; c < 2; ++c) {
    const double z = point.z(c);
    const double beta = point.z(2);
    const bool at_zero = z <= 0.0 && current.gradient(c) > 0.0;
    const bool at_one = z >= beta && current.gradient(c) < 0.0;
    if (at_one) beta_direction(c) = 1.0;
    if (!at_zero && !at_one) {
      basis.col(free_count) = Eigen::Vector3d::Unit(c);
      ++free_count;
    }
  }
  const double beta_slope = current.gradient.dot(beta_direction);
  const bool beta_fixed =
      (point.z(2) <= beta_min && beta_slope > 0.0) || (point.z(2) >= beta_max && beta_slope < 0.0);
  if (!beta_fixed) {
    basis.col(free_count) = beta_direction;
    ++free_count;
  }
  return basis.leftCols(free_count);
}

// The Newton direction within the free directions `b` (a scaled gradient step when the reduced
// Hessian gives no descent).
Eigen::Vector3d newton_direction(const Eigen::MatrixXd& b, const TiedEvaluation& current) {
  const Eigen::VectorXd g = b.transpose() * current.gradient;
  Eigen::MatrixXd h = b.transpose() * current.hessian * b;
  h.diagonal().array() += 1e-12 * (h.trace() + 1e-300);
  Eigen::VectorXd reduced = -h.ldlt().solve(g);
  if (!reduced.allFinite() || reduced.dot(g) >= 0.0) {
    reduced = -g.cwiseQuotient(h.diagonal().cwiseMax(1e-300));
  }
  return b * reduced;
}

}  // namespace

std::pair<WeightedLmdpFit, WeightedLmdpFit> fit_tied_lmdp(
    const WeightedLmdpSteps& first, const Eigen::VectorXd& first_weights,
    const WeightedLmdpSteps& second, const Eigen::VectorXd& second_weights, double start_alpha_1,
    double start_alpha_2, double start_beta, double beta_min, double beta_max, double tolerance,
    int max_iterations, double skip_below) {
  TiedPoint point;
  point.z = project_tied(
      Eigen::Vector3d(start_alpha_1 * start_beta, start_alpha_2 * start_beta, start_beta), beta_min,
      beta_max);
  TiedEvaluation current =
      evaluate_tied(first, first_weights, second, second_weights, point, skip_below);
  int iterations = 0;
  int evaluations = 1;
  bool converged = false;
  for (; iterations < max_iterations; ++iterations) {
    const Eigen::MatrixXd b = free_directions(point, current, beta_min, beta_max);
    if (b.cols() == 0) {
      converged = true;
      break;
    }
    const Eigen::Vector3d direction = newton_direction(b, current);
    const double decrement = -direction.dot(current.gradient);
    if (!(decrement > tolerance)) {
      converged = true;
      break;
    }
    // Backtracking on the projected path, with Armijo's sufficient decrease.
    double step = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 50; ++halving, step *= 0.5) {
      TiedPoint candidate;
      candidate.z = project_tied(point.z + step * direction, beta_min, beta_max);
      const TiedEvaluation trial =
          evaluate_tied(first, first_weights, second, second_weights, candidate, skip_below);
      ++evaluations;
      const double predicted = current.gradient.dot(candidate.z - point.z);
      if (std::isfinite(trial.nll) && trial.nll <= current.nll + 1e-4 * std::min(predicted, 0.0)) {
        if (trial.nll >= current.nll - 1e-12 * std::abs(current.nll) && halving > 0) break;
        point = candidate;
        current = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      converged = true;
      break;
    }
  }
  const auto make = [&](const LmdpWeights& w) {
    WeightedLmdpFit fit;
    fit.weights = w;
    fit.beta = point.z(2);
    fit.alpha = fit.beta > 0.0 ? w(0) / fit.beta : 0.5;
    fit.iterations = iterations;
    fit.evaluations = evaluations;
    fit.converged = converged;
    return fit;
  };
  std::pair<WeightedLmdpFit, WeightedLmdpFit> fits{make(point.first()), make(point.second())};
  fits.first.nll = first.evaluate(point.first(), first_weights, false, skip_below).nll;
  fits.second.nll = current.nll - fits.first.nll;
  return fits;
}

}  // namespace abcirl
