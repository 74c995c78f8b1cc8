// The study's claim on likelihood IRL (claim 9 of claims.h), from the pooled MLE fits of
// estimates.csv and the held-out scores.
#include <cmath>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

LikelihoodUnderflowEvidence judge_likelihood_underflow(const ResultSet& results) {
  LikelihoodUnderflowEvidence evidence;
  std::vector<double> sigma_errors;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const EstimateRecord& row : experiment.estimates) {
      if (row.method != "mle" || row.subset != "primary") continue;
      ++evidence.fits;
      if (row.nll && std::isfinite(*row.nll) && row.sigma && row.alpha) ++evidence.finite;
      if (row.status.find("FAILURE") == std::string::npos &&
          row.status.find("ERROR") == std::string::npos && row.sigma) {
        ++evidence.converged;
      }
      if (row.sigma && row.true_sigma) {
        sigma_errors.push_back(std::abs(*row.sigma - *row.true_sigma));
      }
    }
  }
  if (evidence.fits == 0) return evidence;
  if (!sigma_errors.empty()) evidence.median_sigma_error = median(sigma_errors);
  const std::vector<std::string> study = study_methods(results);
  if (!study.empty()) {
    evidence.compared_method = study.front();
    evidence.held_out = compare_methods(experiment_list(results), 0, "mle", study.front(),
                                        "primary", Metric::kHeldOutLogScore);
  }
  // Threshold: the study's failure is reproduced when most fits are not finite or do not
  // converge; with every fit finite and converged it is not.
  evidence.fails = 2 * evidence.finite <= evidence.fits;
  evidence.verdict = evidence.fails ? Verdict::kReproduced
                     : evidence.finite == evidence.fits && evidence.converged == evidence.fits
                         ? Verdict::kNotReproduced
                         : Verdict::kPartly;
  return evidence;
}

}  // namespace abcirl
