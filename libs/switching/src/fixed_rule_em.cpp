#include <algorithm>
#include <limits>
#include <tuple>

#include "kernel_stage.h"

namespace abcirl::switching_detail {
namespace {

ChainParameters initial_chain(const SwitchingFitOptions& options, double secondary_share) {
  ChainParameters chain;
  chain.model = options.dwell_model;
  chain.dwell = options.dwell;
  const double share = std::clamp(secondary_share, 1e-3, 0.5);
  if (chain.model == DwellModel::kEngaged) {
    chain.onset = share / (options.dwell * (1.0 - share) + share);
    chain.onset_near = chain.onset;
  } else {
    chain.release = 0.1;
    chain.onset = share * chain.release / (1.0 - share);
    chain.onset_near = chain.onset;
  }
  return chain;
}

// The study's rule starts takeovers only at triggered steps: with a trigger and a fixed
// untriggered onset, the chain's M-step leaves that one alone.
void fix_untriggered(const SwitchingFitOptions& options, const Triggers& triggers,
                     ChainParameters& chain) {
  if (!triggers.empty() && options.untriggered_onset >= 0.0)
    chain.onset = options.untriggered_onset;
}

}  // namespace

void fixed_rule_m_step(const SwitchingFitOptions& options, const Triggers& triggers,
                       const ChainPosterior& posterior, ChainParameters& chain) {
  update_chain(posterior, chain);
  fix_untriggered(options, triggers, chain);
}

KernelRun fixed_rule_em(const KernelStage& stage, const SwitchingFitOptions& options,
                        const Triggers& triggers, Eigen::VectorXd secondary,
                        const std::pair<KernelChoice, KernelChoice>* start) {
  KernelRun run;
  run.chain = initial_chain(options, secondary.mean());
  fix_untriggered(options, triggers, run.chain);
  LogEmissions emissions(secondary.size(), 2);
  double previous = -std::numeric_limits<double>::infinity();
  for (run.iterations = 1; run.iterations <= options.kernel_iterations; ++run.iterations) {
    if (start != nullptr && run.iterations == 1) {
      std::tie(run.primary, run.secondary) = *start;
    } else {
      std::tie(run.primary, run.secondary) = stage.pair(secondary);
    }
    stage.emissions(run.primary, emissions.col(0));
    stage.emissions(run.secondary, emissions.col(1));
    const ChainPosterior posterior = forward_backward(emissions, run.chain, triggers);
    secondary = posterior.secondary;
    run.secondary_probability = posterior.secondary;
    run.log_likelihood = posterior.log_likelihood;
    const double gain = posterior.log_likelihood - previous;
    previous = posterior.log_likelihood;
    fixed_rule_m_step(options, triggers, posterior, run.chain);
    if (gain < options.tolerance) break;
  }
  run.iterations = std::min(run.iterations, options.kernel_iterations);
  return run;
}

}  // namespace abcirl::switching_detail
