// The unlabelled switching fit (libs/switching, docs/switching.md) on real runs of Experiment 2
// (obstacle set 1): the ABC evidence of every step is computed once beforehand, as the
// inference loop shares it, so the benchmark measures what the switching fit adds to a run.

#include <vector>

#include <benchmark/benchmark.h>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/world/obstacles.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

// AI k of docs/model.md 3 (Table 1), with the Experiment 2 secondary (alpha 1, same sigma).
const Trajectory& experiment2_run(int ai) {
  static const std::vector<Trajectory> runs = [] {
    const FieldParameters truth[4] = {{0.55, 0.72}, {0.62, 0.98}, {1.40, 0.75}, {1.00, 0.75}};
    std::vector<Trajectory> all;
    for (const FieldParameters& primary : truth) {
      SwitchingController controller(primary, {primary.sigma, 1.0}, SwitchingOptions{});
      all.push_back(simulate(WorldOptions{}, generate_obstacle_set(1), controller));
    }
    return all;
  }();
  return runs[static_cast<std::size_t>(ai - 1)];
}

const SwitchingEvidence& evidence_of(int ai) {
  static const GridPrior prior = GridPrior::study_grid();
  static std::vector<SwitchingEvidence> cache = [] {
    std::vector<SwitchingEvidence> all(4);
    const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
    StepEvidence step;
    for (int k = 1; k <= 4; ++k) {
      const Trajectory& run = experiment2_run(k);
      SwitchingEvidence& evidence = all[static_cast<std::size_t>(k - 1)];
      evidence.begin(run, prior.support());
      for (int t = 0; t < run.size(); ++t) {
        simulator.evaluate(run, t, step);
        evidence.observe(step);
      }
    }
    return all;
  }();
  return cache[static_cast<std::size_t>(ai - 1)];
}

void fit(benchmark::State& state, SwitchingFitOptions options) {
  const int ai = static_cast<int>(state.range(0));
  const SwitchingEvidence& evidence = evidence_of(ai);
  double terms = 0.0, kernel_iterations = 0.0, lmdp_iterations = 0.0;
  for (auto _ : state) {
    const SwitchingResult result = fit_switching(evidence, options);
    benchmark::DoNotOptimize(result.log_likelihood);
    terms += static_cast<double>(result.field_terms);
    kernel_iterations += result.kernel_iterations;
    lmdp_iterations += result.lmdp_iterations;
  }
  using benchmark::Counter;
  state.counters["steps"] = evidence.observed();
  state.counters["field_terms"] = Counter(terms, Counter::kAvgIterations);
  state.counters["kernel_iterations"] = Counter(kernel_iterations, Counter::kAvgIterations);
  state.counters["lmdp_iterations"] = Counter(lmdp_iterations, Counter::kAvgIterations);
}

void switching_fit_default(benchmark::State& state) { fit(state, SwitchingFitOptions{}); }
BENCHMARK(switching_fit_default)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

void switching_fit_lmdp(benchmark::State& state) {
  SwitchingFitOptions options;
  options.emissions = SwitchingEmissions::kLmdp;
  fit(state, options);
}
BENCHMARK(switching_fit_lmdp)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

// The kernel stage alone (no LMDP refinement of the thetas).
void switching_fit_kernel(benchmark::State& state) {
  SwitchingFitOptions options;
  options.refine_thetas = false;
  fit(state, options);
}
BENCHMARK(switching_fit_kernel)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

void switching_fit_hmm(benchmark::State& state) {
  SwitchingFitOptions options;
  options.dwell_model = DwellModel::kHmm;
  fit(state, options);
}
BENCHMARK(switching_fit_hmm)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

// What observing the evidence costs per run (a row copy per step).
void switching_observe(benchmark::State& state) {
  const SwitchingEvidence& source = evidence_of(1);
  static const GridPrior prior = GridPrior::study_grid();
  const Trajectory& run = experiment2_run(1);
  StepEvidence step;
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  simulator.evaluate(run, 0, step);
  for (auto _ : state) {
    SwitchingEvidence evidence;
    evidence.begin(run, prior.support());
    for (int k = 0; k < source.observed(); ++k) {
      step.index = k;
      evidence.observe(step);
    }
    benchmark::DoNotOptimize(evidence.distances().data());
  }
}
BENCHMARK(switching_observe)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abcirl
