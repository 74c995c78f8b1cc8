#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// How reference_posterior() integrates.
struct ReferenceOptions {
  /// The prior of beta: log-uniform on [beta_min, beta_max] (docs/model.md 6's search range).
  double beta_min = 1e-2;
  double beta_max = 1e6;
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
};

/// The LMDP likelihood's posterior (docs/model.md 6) over (sigma, alpha), beta integrated out,
/// as probabilities of the bins of a grid whose bin centres are `sigmas` x `alphas` (equal
/// spacing on each axis).
struct ReferencePosterior {
  /// probability(i, j) of bin (sigmas[i], alphas[j]); sums to one.
  Eigen::MatrixXd probability;
  Eigen::VectorXd profile;  ///< min over the weights of the NLL at each sigma
  /// Whether the sigma marginal was narrower than a bin, so that its bin masses come from the
  /// Gaussian through the three best profile values rather than the midpoint rule.
  bool sigma_resolved_by_parabola = false;
  long long evaluations = 0;  ///< NLL evaluations, with or without derivatives
};

/// Laplace's integral over log beta along the ray w = beta (alpha, 1 - alpha) at one sigma, as a
/// log, given the weight fit there (its NLL and optimum w*, the NLL's Hessian H at w*): with
/// NLL(w) ~ NLL* + (w - w*)' H (w - w*) / 2 it is a Gaussian integral in beta,
/// -NLL* - r / 2 + log sqrt(2 pi / a'Ha) - log beta_a, r = w*'Hw* - (a'Hw*)^2 / a'Ha, at its mode
/// beta_a = a'Hw* / a'Ha (at least beta_min).
double laplace_ray_log_integral(const Eigen::Matrix2d& hessian, const Eigen::Vector2d& optimum,
                                double nll, double alpha, double beta_min);

/// Unnormalised masses of the sigma rows (bins centred on `sigmas`, equal spacing) from the
/// logs of their integrals at the centres: the midpoint rule, or, when the Gaussian through the
/// logs of the best row and its two neighbours is narrower than a bin, that Gaussian's bin
/// masses (`*by_parabola` says which, when given).
Eigen::VectorXd sigma_row_masses(const Eigen::VectorXd& log_row_mass,
                                 const std::vector<double>& sigmas, bool* by_parabola = nullptr);

/// p(sigma, alpha | steps) prop. to the integral over beta of exp(-NLL(sigma, alpha, beta))
/// under uniform priors on sigma and alpha and the log-uniform prior of beta.
///
/// At each sigma of the grid the fields are evaluated once (LikelihoodData::set_sigma) and the
/// weights w = beta (alpha, 1 - alpha) refitted exactly (fit_weights, warm-started from the
/// previous sigma). The integral over w at that sigma is Laplace's: the NLL is convex in w with
/// the analytic Hessian H at the optimum w*, and under NLL(w) ~ NLL* + (w - w*)'H(w - w*) / 2
/// the integral over log beta along each ray w = beta (alpha, 1 - alpha) is a Gaussian
/// integral in beta, done in closed form at 8 midpoints of every alpha bin (so alpha's
/// conditional keeps the skew that alpha = w_r / (w_r + w_g) gives it). Over sigma the row
/// masses are taken at the bin centres (the midpoint rule), except when the posterior is
/// narrower than a bin: then the Gaussian through the logs of the three best rows gives each
/// bin its mass. With hundreds of steps the likelihood is sharp and Laplace's relative error
/// is of the order of 1 / steps (tests/likelihood/reference_posterior_test.cpp checks it
/// against a direct quadrature in (alpha, log beta) of exact NLLs). Bounds of beta are not
/// imposed on the Gaussian integral.
/// Throws NumericalError when a weight fit fails, std::invalid_argument for an axis with fewer
/// than two values.
ReferencePosterior reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                       const std::vector<double>& sigmas,
                                       const std::vector<double>& alphas,
                                       const ReferenceOptions& options = {});

}  // namespace abcirl
