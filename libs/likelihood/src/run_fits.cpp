#include <limits>

#include <abcirl/core/error.h>
#include <abcirl/likelihood/run_fits.h>

namespace abcirl {

double RunFits::beta_before(int step) const {
  double beta = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < checkpoints.size() && checkpoints[k] <= step; ++k) {
    beta = checkpoint_betas[k];
  }
  return beta;
}

RunFits fit_run(const Trajectory& trajectory, const RunFitOptions& options) {
  if (options.first_checkpoint < 0) {
    throw InputError(describe_bad_value("likelihood run fits", "first_checkpoint",
                                        std::to_string(options.first_checkpoint), ">= 0"));
  }
  if (options.checkpoint_growth < 2) {
    throw InputError(describe_bad_value("likelihood run fits", "checkpoint_growth",
                                        std::to_string(options.checkpoint_growth), ">= 2"));
  }
  const std::vector<int> all = all_steps(trajectory);
  const std::vector<int> primary = steps_of(trajectory, ControllerRole::kPrimary);
  const std::vector<int> secondary = steps_of(trajectory, ControllerRole::kSecondary);
  const bool primary_is_all = primary.size() == all.size();
  std::vector<FitRequest> requests = {{all, true}, {secondary, true}};
  if (!primary_is_all) requests.push_back({primary, true});
  RunFits fits;
  const std::size_t first_prefix = requests.size();
  if (options.first_checkpoint > 0) {
    for (long long t = options.first_checkpoint; t < trajectory.size();
         t *= options.checkpoint_growth) {
      fits.checkpoints.push_back(static_cast<int>(t));
      requests.push_back({std::vector<int>(all.begin(), all.begin() + t), false});
    }
  }
  std::vector<PooledFit> results = fit_pooled_mles(trajectory, requests, options.likelihood);
  fits.all = results[0];
  fits.secondary = results[1];
  fits.primary = primary_is_all ? results[0] : results[2];
  for (std::size_t r = first_prefix; r < results.size(); ++r) {
    // The per-step posterior cannot do without a prefix's beta: its failure is the run's.
    if (results[r].status == "failed") {
      throw NumericalError("the beta fit on the first " +
                           std::to_string(fits.checkpoints[r - first_prefix]) +
                           " steps: " + results[r].note);
    }
    fits.checkpoint_betas.push_back(results[r].beta);
  }
  return fits;
}

}  // namespace abcirl
