#include <chrono>

#include <abcirl/abc/inference.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int argmax(const Eigen::VectorXd& values) {
  int best = 0;
  for (Eigen::Index i = 1; i < values.size(); ++i) {
    if (values(i) > values(best)) best = static_cast<int>(i);
  }
  return best;
}

InferenceCost run_inference(const Trajectory& trajectory, const Prior& prior,
                            std::vector<std::unique_ptr<Scheme>>& schemes,
                            FieldEvaluation evaluation, PosteriorSink& sink,
                            const Prior* continuous_prior, EvidenceObserver* observer) {
  const StepSimulator simulator(prior.support(), evaluation);
  InferenceCost cost;
  cost.scheme_seconds.assign(schemes.size(), 0.0);
  const RunContext context{trajectory, prior, simulator, continuous_prior};
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    const auto start = std::chrono::steady_clock::now();
    schemes[m]->begin_run(context);
    cost.scheme_seconds[m] += seconds_since(start);
  }
  // The MAP particle of each method's previous step, for the one-step-ahead predictor.
  std::vector<FieldParameters> previous_map(schemes.size());
  std::vector<int> previous_map_cell(schemes.size(), -1);
  StepEvidence evidence;
  StepPosterior posterior;
  for (int k = 0; k < trajectory.size(); ++k) {
    throw_if_interrupted();
    const auto evidence_start = std::chrono::steady_clock::now();
    simulator.evaluate(trajectory, k, evidence);
    cost.evidence_seconds += seconds_since(evidence_start);
    cost.field_terms += evidence.field_terms;
    sink.begin_step(evidence);
    if (observer != nullptr) {
      const auto observer_start = std::chrono::steady_clock::now();
      observer->observe(evidence);
      cost.observer_seconds += seconds_since(observer_start);
    }
    for (std::size_t m = 0; m < schemes.size(); ++m) {
      const auto start = std::chrono::steady_clock::now();
      schemes[m]->step(evidence, posterior);
      int one_step_ahead = 0;
      if (k > 0) {
        one_step_ahead = previous_map_cell[m] >= 0
                             ? evidence.headings[static_cast<std::size_t>(previous_map_cell[m])]
                             : evidence.simulate({&previous_map[m], 1}).front();
      }
      const int map = argmax(posterior.log_probability);
      previous_map[m] = (*posterior.particles)[static_cast<std::size_t>(map)];
      previous_map_cell[m] = posterior.on_support ? map : -1;
      cost.scheme_seconds[m] += seconds_since(start);
      sink.consume(m, evidence, posterior, one_step_ahead);
    }
  }
  return cost;
}

}  // namespace abcirl
