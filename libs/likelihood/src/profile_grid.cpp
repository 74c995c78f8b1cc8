#include <cmath>

#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/profile_grid.h>

namespace abcirl {

ProfileGrid profile_over_grid(const Trajectory& trajectory, std::span<const int> steps,
                              const std::vector<double>& sigmas, const std::vector<double>& alphas,
                              const LikelihoodOptions& options, double tolerance) {
  if (sigmas.empty() || alphas.empty()) {
    throw InputError("profile grid: expected at least one sigma and one alpha");
  }
  for (const double sigma : sigmas) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw InputError("profile grid: sigma " + std::to_string(sigma) + ": expected > 0");
    }
  }
  for (const double alpha : alphas) {
    if (!(alpha >= options.weights.alpha_min && alpha <= options.weights.alpha_max)) {
      throw InputError("profile grid: alpha " + std::to_string(alpha) +
                       ": expected within the weight bounds");
    }
  }
  ProfileGrid grid{sigmas,
                   alphas,
                   Eigen::MatrixXd(static_cast<Eigen::Index>(sigmas.size()),
                                   static_cast<Eigen::Index>(alphas.size())),
                   Eigen::MatrixXd(static_cast<Eigen::Index>(sigmas.size()),
                                   static_cast<Eigen::Index>(alphas.size())),
                   0,
                   static_cast<int>(steps.size())};
  LikelihoodData data(trajectory, steps, options.field_evaluation, options.field_cutoff_exponent);
  WeightSolverOptions solver = options.weight_solver;
  solver.tolerance = tolerance;
  // The APF's data need beta in the thousands (docs/model.md 6): a start there, then each cell
  // starts from its neighbour's beta, which changes smoothly along the grid.
  double start_beta = 1000.0;
  for (std::size_t s = 0; s < sigmas.size(); ++s) {
    throw_if_interrupted();
    data.set_sigma(sigmas[s]);
    double beta = start_beta;
    for (std::size_t a = 0; a < alphas.size(); ++a) {
      WeightBounds bounds = options.weights;
      bounds.alpha_min = bounds.alpha_max = alphas[a];
      const WeightFit fit = fit_weights(data, bounds, lmdp_weights(alphas[a], beta), solver);
      grid.nll(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = fit.nll;
      grid.beta(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = fit.beta;
      grid.nll_evaluations += fit.evaluations;
      beta = fit.beta;
      if (a == 0) start_beta = fit.beta;
    }
  }
  return grid;
}

}  // namespace abcirl
