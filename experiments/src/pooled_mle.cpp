#include <chrono>
#include <cmath>

#include <abcirl/experiments/pooled_mle.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/run_fits.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {
namespace {

Measured measured(double value, const std::string& why) {
  return std::isfinite(value) ? Measured::of(value) : Measured::missing(why);
}

EstimateRow row_of(const PooledFit& fit, Subset subset) {
  EstimateRow row;
  row.method = "mle";
  row.subset = subset;
  row.n_steps = fit.n_steps;
  const std::string why = fit.note.empty() ? "no estimate" : fit.note;
  row.sigma = measured(fit.sigma, why);
  row.alpha = measured(fit.alpha, why);
  row.beta = measured(fit.beta, why);
  const std::string se_why = fit.se_note.empty() ? why : fit.se_note;
  row.se_sigma = measured(fit.se_sigma, se_why);
  row.se_alpha = measured(fit.se_alpha, se_why);
  row.se_log_beta = measured(fit.se_log_beta, se_why);
  row.robust_se_sigma = measured(fit.robust_se_sigma, se_why);
  row.robust_se_alpha = measured(fit.robust_se_alpha, se_why);
  row.robust_se_log_beta = measured(fit.robust_se_log_beta, se_why);
  row.hac_se_sigma = measured(fit.hac_se_sigma, se_why);
  row.hac_se_alpha = measured(fit.hac_se_alpha, se_why);
  row.hac_se_log_beta = measured(fit.hac_se_log_beta, se_why);
  row.hac_bandwidth =
      measured(std::isfinite(fit.hac_se_sigma) ? fit.hac_bandwidth : std::nan(""), se_why);
  row.bootstrap_se_sigma = measured(fit.bootstrap_se_sigma, se_why);
  row.bootstrap_se_alpha = measured(fit.bootstrap_se_alpha, se_why);
  row.bootstrap_se_log_beta = measured(fit.bootstrap_se_log_beta, se_why);
  const std::string interval_why = fit.n_steps == 0 ? why : "no profile interval (a grid fit)";
  row.profile_lower_sigma = measured(fit.profile_lower_sigma, interval_why);
  row.profile_upper_sigma = measured(fit.profile_upper_sigma, interval_why);
  const double variance = fit.covariance(0, 0) * fit.covariance(1, 1);
  row.corr_sigma_alpha =
      measured(variance > 0.0 ? fit.covariance(0, 1) / std::sqrt(variance) : std::nan(""), se_why);
  row.nll = measured(fit.nll, why);
  row.profile_gap = measured(fit.profile_gap, why);
  row.sigma_identified =
      fit.n_steps == 0 || fit.status == "failed" ? "n/a" : (fit.sigma_identified ? "yes" : "no");
  row.status = fit.status;
  row.evaluations = fit.nll_evaluations;
  row.note = fit.note;
  return row;
}

}  // namespace

std::vector<EstimateRow> pooled_mle_rows(const Trajectory& trajectory,
                                         const std::vector<std::unique_ptr<Scheme>>& schemes,
                                         const std::vector<double>& grid_sigmas,
                                         FieldEvaluation field_evaluation,
                                         std::vector<TimingRow>& timings) {
  const RunFits* shared = likelihood_run_fits(schemes);
  RunFits computed;
  if (!shared) {
    // No per-step likelihood scheme ran, so nobody fitted the run yet; no prefixes needed.
    RunFitOptions options;
    options.likelihood.field_evaluation = field_evaluation;
    options.likelihood.profile_sigmas = profile_sigmas_of_grid(grid_sigmas);
    options.likelihood.grid_fit_sigmas = grid_fit_sigmas_of_grid(grid_sigmas);
    options.first_checkpoint = 0;
    const auto start = std::chrono::steady_clock::now();
    computed = fit_run(trajectory, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timings.push_back({"mle", "fit", seconds,
                       computed.all.nll_evaluations + computed.primary.nll_evaluations +
                           computed.secondary.nll_evaluations});
  }
  // Fitted once per subset: by the scheme (timed with it) when it ran, else just above.
  const RunFits& fits = shared ? *shared : computed;
  std::vector<EstimateRow> rows;
  for (const auto& [fit, subset] :
       {std::pair{&fits.all, Subset::kAll}, std::pair{&fits.primary, Subset::kPrimary},
        std::pair{&fits.secondary, Subset::kSecondary}}) {
    if (fit->n_steps > 0) rows.push_back(row_of(*fit, subset));  // empty subsets are skipped
  }
  return rows;
}

}  // namespace abcirl
