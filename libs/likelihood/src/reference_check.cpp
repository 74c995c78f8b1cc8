#include <algorithm>
#include <cmath>
#include <limits>

#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/reference_check.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

constexpr int kAlphaPoints = 8;  // midpoints a bin, as reference_posterior's
constexpr int kBetaPoints = 15;  // trapezoid points along log beta
constexpr double kSkipNats = 25.0;
constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

struct Moments {
  FieldParameters mean{0.0, 0.0};
  FieldParameters sd{0.0, 0.0};
};

Moments moments_of(const Eigen::MatrixXd& p, const std::vector<double>& sigmas,
                   const std::vector<double>& alphas) {
  Moments m;
  FieldParameters square{0.0, 0.0};
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      const double s = sigmas[static_cast<std::size_t>(i)];
      const double a = alphas[static_cast<std::size_t>(j)];
      m.mean.sigma += p(i, j) * s;
      m.mean.alpha += p(i, j) * a;
      square.sigma += p(i, j) * s * s;
      square.alpha += p(i, j) * a * a;
    }
  }
  m.sd.sigma = std::sqrt(std::max(0.0, square.sigma - m.mean.sigma * m.mean.sigma));
  m.sd.alpha = std::sqrt(std::max(0.0, square.alpha - m.mean.alpha * m.mean.alpha));
  return m;
}

// log of the integral over log beta of exp(-NLL(beta a)) along the ray a = (alpha, 1 - alpha):
// the mode by Newton steps in log beta from `start`, then the trapezoid rule.
double ray_log_integral(const LikelihoodData& data, double alpha, double start,
                        long long& evaluations) {
  const Eigen::Vector2d a(alpha, 1.0 - alpha);
  double log_beta = std::log(start);
  double curvature = 1.0;
  for (int k = 0; k < 30; ++k) {
    const double beta = std::exp(log_beta);
    const NllEvaluation at = data.evaluate(beta * a);
    ++evaluations;
    // d/dl NLL(e^l a) = beta a'g, d2/dl2 = beta a'g + beta^2 a'Ha.
    const double first = beta * a.dot(at.gradient);
    curvature = first + beta * beta * a.dot(at.hessian * a);
    if (!(curvature > 0.0)) curvature = std::abs(first) + 1.0;
    const double step = std::clamp(-first / curvature, -2.0, 2.0);
    log_beta += step;
    if (std::abs(step) < 1e-6) break;
  }
  const double spacing = 1.0 / std::sqrt(curvature);
  Eigen::VectorXd terms(kBetaPoints);
  for (int b = 0; b < kBetaPoints; ++b) {
    const double l = log_beta + (b - kBetaPoints / 2) * spacing;
    const double end = (b == 0 || b == kBetaPoints - 1) ? std::log(0.5) : 0.0;
    terms(b) = end - data.nll(std::exp(l) * a) + std::log(spacing);
    ++evaluations;
  }
  return log_sum_exp(terms);
}

// The bin distribution of integrals (logs, -infinity where not integrated) under
// reference_posterior's rule over sigma: each row's alpha masses in their proportions, the
// rows' masses by sigma_row_masses.
Eigen::MatrixXd bin_distribution(const Eigen::MatrixXd& log_mass,
                                 const std::vector<double>& sigmas) {
  Eigen::VectorXd log_row(log_mass.rows());
  Eigen::MatrixXd conditional = Eigen::MatrixXd::Zero(log_mass.rows(), log_mass.cols());
  for (Eigen::Index i = 0; i < log_mass.rows(); ++i) {
    const double top = log_mass.row(i).maxCoeff();
    if (!std::isfinite(top)) {
      log_row(i) = kMinusInfinity;
      continue;
    }
    conditional.row(i) = (log_mass.row(i).array() - top).exp();
    const double total = conditional.row(i).sum();
    conditional.row(i) /= total;
    log_row(i) = top + std::log(total);
  }
  const Eigen::MatrixXd p = sigma_row_masses(log_row, sigmas).asDiagonal() * conditional;
  return p / p.sum();
}

}  // namespace

ReferenceCheck check_reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                         const std::vector<double>& sigmas,
                                         const std::vector<double>& alphas,
                                         const ReferencePosterior& laplace,
                                         const ReferenceOptions& options) {
  ReferenceCheck check;
  const Eigen::MatrixXd& p = laplace.probability;
  const double floor = std::log(p.maxCoeff()) - kSkipNats;
  LikelihoodData data(trajectory, steps, options.field_evaluation);
  WeightBounds bounds;
  bounds.beta_min = options.beta_min;
  bounds.beta_max = options.beta_max;
  const double h = alphas[1] - alphas[0];
  Eigen::MatrixXd log_mass = Eigen::MatrixXd::Constant(p.rows(), p.cols(), kMinusInfinity);
  // The rows next to Laplace's best are always integrated (the sigma rule reads them), each on
  // the bins within kSkipNats of its own best.
  Eigen::Index best_row = 0;
  p.rowwise().sum().maxCoeff(&best_row);
  LmdpWeights start = lmdp_weights(0.5, 1000.0);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double row_top = p.row(i).maxCoeff();
    if (!(row_top > 0.0)) continue;
    const bool near_best = std::abs(i - best_row) <= 1;
    const double row_floor = near_best ? std::log(row_top) - kSkipNats : floor;
    if (std::log(row_top) < row_floor) continue;
    throw_if_interrupted();
    data.set_sigma(sigmas[static_cast<std::size_t>(i)]);
    const WeightFit fit = fit_weights(data, bounds, start);
    start = fit.weights;
    check.evaluations += fit.evaluations;
    const double beta_star = std::max(fit.weights.sum(), options.beta_min);
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      if (!(p(i, j) > 0.0) || std::log(p(i, j)) < row_floor) continue;
      Eigen::VectorXd rays(kAlphaPoints);
      for (int k = 0; k < kAlphaPoints; ++k) {
        const double alpha =
            alphas[static_cast<std::size_t>(j)] - 0.5 * h + (k + 0.5) * h / kAlphaPoints;
        rays(k) = ray_log_integral(data, alpha, beta_star, check.evaluations) +
                  std::log(h / kAlphaPoints);
      }
      log_mass(i, j) = log_sum_exp(rays);
      ++check.bins;
    }
  }
  const Eigen::MatrixXd brute = bin_distribution(log_mass, sigmas);
  check.total_variation = 0.5 * (p - brute).cwiseAbs().sum();
  const Moments a = moments_of(p, sigmas, alphas);
  const Moments b = moments_of(brute, sigmas, alphas);
  check.mean_difference = {a.mean.sigma - b.mean.sigma, a.mean.alpha - b.mean.alpha};
  check.sd_difference = {a.sd.sigma - b.sd.sigma, a.sd.alpha - b.sd.alpha};
  return check;
}

}  // namespace abcirl
