#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The profile negative log-likelihood over a grid of (sigma, alpha) (docs/model.md 6):
/// min over beta of NLL(sigma, alpha, beta), the inverse temperature profiled out.
struct ProfileGrid {
  std::vector<double> sigmas;
  std::vector<double> alphas;
  Eigen::MatrixXd nll;   ///< sigmas x alphas
  Eigen::MatrixXd beta;  ///< the minimising beta of each cell
  long long nll_evaluations = 0;
  int n_steps = 0;
};

/// profile NLL(sigma, alpha) = min_beta NLL(sigma, alpha, beta) over the steps `steps` of
/// `trajectory`, at every (sigma, alpha) of the grid, beta within options.weights' bounds: at
/// each sigma the fields are evaluated once, and the convex solve of fit_weights() runs with
/// alpha fixed (both alpha bounds at the cell's alpha), warm-started from the neighbouring
/// alpha's beta, to a Newton decrement of `tolerance` nats. Throws as fit_weights() does,
/// InputError for empty or out-of-range axes, and Interrupted (polled at every sigma).
ProfileGrid profile_over_grid(const Trajectory& trajectory, std::span<const int> steps,
                              const std::vector<double>& sigmas, const std::vector<double>& alphas,
                              const LikelihoodOptions& options = {}, double tolerance = 1e-3);

}  // namespace abcirl
