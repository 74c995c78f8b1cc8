#include <limits>

#include <abcirl/core/error.h>
#include <abcirl/likelihood/run_fits.h>

namespace abcirl {
namespace {

void check_options(const RunFitOptions& options) {
  if (options.first_checkpoint < 0) {
    throw InputError(describe_bad_value("likelihood run fits", "first_checkpoint",
                                        std::to_string(options.first_checkpoint), ">= 0"));
  }
  if (options.checkpoint_growth < 2) {
    throw InputError(describe_bad_value("likelihood run fits", "checkpoint_growth",
                                        std::to_string(options.checkpoint_growth), ">= 2"));
  }
}

// The refined requests of a run: all steps, the secondary's, and the primary's unless it made
// every step (then `primary_is_all`).
std::vector<FitRequest> subset_requests(const Trajectory& trajectory, bool& primary_is_all) {
  const std::vector<int> all = all_steps(trajectory);
  const std::vector<int> primary = steps_of(trajectory, ControllerRole::kPrimary);
  primary_is_all = primary.size() == all.size();
  std::vector<FitRequest> requests = {{all, true},
                                      {steps_of(trajectory, ControllerRole::kSecondary), true}};
  if (!primary_is_all) requests.push_back({primary, true});
  return requests;
}

FitRequest prefix_request(int checkpoint) {
  FitRequest request{std::vector<int>(static_cast<std::size_t>(checkpoint)), false};
  for (int k = 0; k < checkpoint; ++k) request.steps[static_cast<std::size_t>(k)] = k;
  return request;
}

}  // namespace

double RunFits::beta_before(int step) const {
  double beta = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < checkpoints.size() && checkpoints[k] <= step; ++k) {
    beta = checkpoint_betas[k];
  }
  return beta;
}

std::vector<int> run_checkpoints(int steps, const RunFitOptions& options) {
  check_options(options);
  std::vector<int> checkpoints;
  if (options.first_checkpoint > 0) {
    for (long long t = options.first_checkpoint; t < steps; t *= options.checkpoint_growth) {
      checkpoints.push_back(static_cast<int>(t));
    }
  }
  return checkpoints;
}

double checkpoint_beta(const Trajectory& trajectory, int checkpoint, const RunFitOptions& options,
                       const FieldBank* bank) {
  return fit_pooled_mles(trajectory, {prefix_request(checkpoint)}, options.likelihood, bank)
      .front()
      .beta;
}

void fit_subsets(const Trajectory& trajectory, const RunFitOptions& options, const FieldBank* bank,
                 RunFits& fits) {
  bool primary_is_all = false;
  const std::vector<FitRequest> requests = subset_requests(trajectory, primary_is_all);
  const std::vector<PooledFit> results =
      fit_pooled_mles(trajectory, requests, options.likelihood, bank);
  fits.all = results[0];
  fits.secondary = results[1];
  fits.primary = primary_is_all ? results[0] : results[2];
}

RunFits fit_run(const Trajectory& trajectory, const RunFitOptions& options) {
  RunFits fits;
  fits.checkpoints = run_checkpoints(trajectory.size(), options);
  bool primary_is_all = false;
  std::vector<FitRequest> requests = subset_requests(trajectory, primary_is_all);
  const std::size_t first_prefix = requests.size();
  for (const int checkpoint : fits.checkpoints) requests.push_back(prefix_request(checkpoint));
  const std::vector<PooledFit> results = fit_pooled_mles(trajectory, requests, options.likelihood);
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
