// The study's claim on likelihood IRL (claim 9 of claims.h), from the pooled MLE fits of
// estimates.csv and the held-out scores.
#include <algorithm>
#include <cmath>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

LikelihoodUnderflowEvidence judge_likelihood_underflow(const ResultSet& results) {
  LikelihoodUnderflowEvidence evidence;
  std::vector<double> sigma_errors;
  std::vector<double> step_nll;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const EstimateRecord& row : experiment.estimates) {
      if (row.method != "mle" || row.subset != "primary") continue;
      ++evidence.fits;
      if (row.nll && std::isfinite(*row.nll) && row.sigma && row.alpha) ++evidence.finite;
      if (row.status.find("FAILURE") == std::string::npos &&
          row.status.find("ERROR") == std::string::npos && row.sigma) {
        ++evidence.converged;
      }
      if (row.nll && std::isfinite(*row.nll) && row.n_steps > 0) {
        step_nll.push_back(*row.nll / row.n_steps);
        evidence.longest_steps = std::max(evidence.longest_steps, row.n_steps);
      }
      if (row.sigma && row.true_sigma) {
        sigma_errors.push_back(std::abs(*row.sigma - *row.true_sigma));
      }
    }
  }
  if (evidence.fits == 0) return evidence;
  if (!sigma_errors.empty()) evidence.median_sigma_error = median(sigma_errors);
  // -log(4.9e-324) = 744.4: the smallest positive double, below which the product is 0.
  if (const auto nll = median_or_none(step_nll); nll && *nll > 0.0) {
    evidence.underflow_steps = static_cast<int>(std::ceil(744.4 / *nll));
  }
  const std::vector<std::string> study = study_methods(results);
  if (!study.empty()) {
    evidence.compared_method = study.front();
    evidence.held_out = compare_methods(experiment_list(results), 0, "mle", study.front(),
                                        "primary", Metric::kHeldOutLogScore);
  }
  // Threshold: the study's observation concerns the product of the per-step probabilities,
  // reproduced when that product underflows within the longest fitted run. Whether the method
  // fails is the fits' question (`fails`: at most half of them finite), reported beside it.
  evidence.fails = 2 * evidence.finite <= evidence.fits;
  if (evidence.underflow_steps) {
    evidence.verdict = *evidence.underflow_steps <= evidence.longest_steps
                           ? Verdict::kReproduced
                           : Verdict::kNotReproduced;
  }
  return evidence;
}

}  // namespace abcirl
