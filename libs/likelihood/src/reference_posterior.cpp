#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/LU>

#include <abcirl/likelihood/reference_posterior.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// Midpoints per alpha bin of the Gaussian integral along alpha.
constexpr int kAlphaPoints = 8;

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

// Masses of equal bins centred on `centres` (spacing h) under N(mean, sd^2), normalised over
// the bins (so truncated to their range).
Eigen::VectorXd normal_bin_masses(const std::vector<double>& centres, double mean, double sd) {
  const double h = centres[1] - centres[0];
  Eigen::VectorXd mass(static_cast<Eigen::Index>(centres.size()));
  for (std::size_t k = 0; k < centres.size(); ++k) {
    mass(static_cast<Eigen::Index>(k)) = normal_cdf((centres[k] + 0.5 * h - mean) / sd) -
                                         normal_cdf((centres[k] - 0.5 * h - mean) / sd);
  }
  const double total = mass.sum();
  if (!(total > 0.0)) {  // the mean far outside the range: all mass in the nearest bin
    mass.setZero();
    const auto nearest = mean < centres.front() ? 0 : static_cast<Eigen::Index>(centres.size() - 1);
    mass(nearest) = 1.0;
    return mass;
  }
  return mass / total;
}

}  // namespace

double laplace_ray_log_integral(const Eigen::Matrix2d& hessian, const Eigen::Vector2d& optimum,
                                double nll, double alpha, double beta_min) {
  const Eigen::Vector2d a(alpha, 1.0 - alpha);
  // Rounding can leave the Hessian a hair indefinite along a flat direction.
  const double curvature = std::max(a.dot(hessian * a), 1e-300);
  const double cross = a.dot(hessian * optimum);
  const double beta = std::max(cross / curvature, beta_min);
  const double residual = std::max(0.0, optimum.dot(hessian * optimum) - cross * cross / curvature);
  return -nll - 0.5 * residual + 0.5 * std::log(2.0 * std::numbers::pi / curvature) -
         std::log(beta);
}

Eigen::VectorXd sigma_row_masses(const Eigen::VectorXd& log_row_mass,
                                 const std::vector<double>& sigmas, bool* by_parabola) {
  // The midpoint rule, or the Gaussian through the best three when it is narrower than a bin
  // (then the midpoint values would put nearly all mass on the nearest centre).
  const auto rows = log_row_mass.size();
  Eigen::Index best = 0;
  log_row_mass.maxCoeff(&best);
  Eigen::VectorXd row_mass = (log_row_mass.array() - log_row_mass(best)).exp();
  if (by_parabola) *by_parabola = false;
  const double h = sigmas[1] - sigmas[0];
  if (best > 0 && best + 1 < rows) {
    const double left = log_row_mass(best - 1);
    const double middle = log_row_mass(best);
    const double right = log_row_mass(best + 1);
    const double curvature = (left - 2.0 * middle + right) / (h * h);
    if (curvature < 0.0 && std::sqrt(-1.0 / curvature) < h) {
      const double mean =
          sigmas[static_cast<std::size_t>(best)] - (right - left) / (2.0 * h * curvature);
      row_mass = normal_bin_masses(sigmas, mean, std::sqrt(-1.0 / curvature));
      if (by_parabola) *by_parabola = true;
    }
  }
  return row_mass;
}

ReferencePosterior reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                       const std::vector<double>& sigmas,
                                       const std::vector<double>& alphas,
                                       const ReferenceOptions& options) {
  if (sigmas.size() < 2 || alphas.size() < 2) {
    throw std::invalid_argument("reference_posterior: each axis needs two values or more");
  }
  const auto rows = static_cast<Eigen::Index>(sigmas.size());
  const auto columns = static_cast<Eigen::Index>(alphas.size());
  LikelihoodData data(trajectory, steps, options.field_evaluation);
  WeightBounds bounds;
  bounds.beta_min = options.beta_min;
  bounds.beta_max = options.beta_max;

  ReferencePosterior result;
  result.profile.resize(rows);
  Eigen::VectorXd log_row_mass(rows);
  Eigen::MatrixXd alpha_mass(rows, columns);
  LmdpWeights start = lmdp_weights(0.5, 1000.0);
  for (Eigen::Index i = 0; i < rows; ++i) {
    data.set_sigma(sigmas[static_cast<std::size_t>(i)]);
    const WeightFit fit = fit_weights(data, bounds, start);
    start = fit.weights;
    const NllEvaluation at = data.evaluate(fit.weights);
    result.evaluations += fit.evaluations + 1;
    result.profile(i) = fit.nll;
    // A flat direction (an empty or uninformative set) gets a tiny ridge so that the quadratic
    // form stays definite; it only spreads the row's alpha over the grid.
    Eigen::Matrix2d hessian = at.hessian;
    hessian.diagonal().array() += 1e-12 * (1.0 + hessian.diagonal().array().abs());
    // With NLL(w) ~ NLL* + (w - w*)' H (w - w*) / 2 and the prior p(alpha, log beta) = const,
    // the integral over log beta along the ray w = beta a(alpha) is a Gaussian one in beta:
    // exp(-NLL* - r(alpha) / 2) sqrt(2 pi / a'Ha) / beta_a, r = w*'Hw* - (a'Hw*)^2 / a'Ha at
    // its mode beta_a = a'Hw* / a'Ha. Summed over kAlphaPoints midpoints of each alpha bin.
    const double h_alpha = alphas[1] - alphas[0];
    Eigen::VectorXd log_bins(columns);
    for (Eigen::Index j = 0; j < columns; ++j) {
      Eigen::VectorXd terms(kAlphaPoints);
      for (int k = 0; k < kAlphaPoints; ++k) {
        const double alpha = alphas[static_cast<std::size_t>(j)] - 0.5 * h_alpha +
                             (k + 0.5) * h_alpha / kAlphaPoints;
        terms(k) = laplace_ray_log_integral(hessian, fit.weights, 0.0, alpha, options.beta_min) +
                   std::log(h_alpha / kAlphaPoints);
      }
      log_bins(j) = log_sum_exp(terms);
    }
    log_row_mass(i) = -fit.nll + log_sum_exp(log_bins);
    alpha_mass.row(i) = (log_bins.array() - log_bins.maxCoeff()).exp().transpose();
    alpha_mass.row(i) /= alpha_mass.row(i).sum();
  }

  const Eigen::VectorXd row_mass =
      sigma_row_masses(log_row_mass, sigmas, &result.sigma_resolved_by_parabola);
  result.probability = row_mass.asDiagonal() * alpha_mass;
  result.probability /= result.probability.sum();
  return result;
}

}  // namespace abcirl
