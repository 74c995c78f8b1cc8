#include <algorithm>
#include <limits>
#include <tuple>

#include "kernel_stage.h"
#include <abcirl/switching/semi_markov.h>

namespace abcirl::switching_detail {

KernelRun learned_rule_em(const KernelStage& stage, const SwitchingFitOptions& options,
                          TakeoverModel model, const Eigen::VectorXd& distance,
                          const KernelRun& start, int max_iterations) {
  const Eigen::Index steps = distance.size();
  KernelRun run = start;
  Eigen::VectorXd secondary = start.secondary_probability;
  LogEmissions emissions(steps, 2);
  Eigen::VectorXd onset(steps);
  double previous = -std::numeric_limits<double>::infinity();
  for (run.iterations = 1; run.iterations <= max_iterations; ++run.iterations) {
    if (run.iterations > 1) std::tie(run.primary, run.secondary) = stage.separated_pair(secondary);
    stage.emissions(run.primary, emissions.col(0));
    stage.emissions(run.secondary, emissions.col(1));
    for (Eigen::Index t = 0; t < steps; ++t) onset(t) = run.hazard.probability(distance(t));
    const SemiMarkovPosterior posterior = semi_markov_forward_backward(emissions, onset, run.dwell);
    secondary = posterior.secondary;
    run.secondary_probability = posterior.secondary;
    run.log_likelihood = posterior.log_likelihood;
    const double gain = posterior.log_likelihood - previous;
    previous = posterior.log_likelihood;
    // The chain's M-step: the hazard by weighted logistic regression on the expected onsets
    // at the expected free decisions, the dwell from the expected takeover lengths.
    run.hazard = fit_logistic_hazard(distance, posterior.free, posterior.onset, run.hazard);
    if (model == TakeoverModel::kNegativeBinomial) {
      run.negative_binomial =
          fit_negative_binomial_dwell(posterior.ended, posterior.continued, run.negative_binomial);
      run.dwell = negative_binomial_dwell(run.negative_binomial, options.dwell_cap);
    } else {
      run.dwell = fit_nonparametric_dwell(posterior.ended, posterior.continued, run.dwell);
    }
    if (gain < options.learned_tolerance) break;
  }
  run.iterations = std::min(run.iterations, max_iterations);
  return run;
}

}  // namespace abcirl::switching_detail
