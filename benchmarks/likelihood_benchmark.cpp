// One pooled maximum-likelihood fit (docs/model.md 6) over every step of the simulated run of
// benchmark_support.h, with the default LikelihoodOptions.

#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmark_support.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/run_fits.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {
namespace {

/// Counters: NLL evaluations and Gaussian field terms per fit (PooledFit), so a change in
/// the search (more evaluations) can be told apart from a change in the cost of one.
void pooled_mle(benchmark::State& state) {
  const Trajectory& run = benchmarks::simulated_run();
  const std::vector<int> steps = all_steps(run);
  const LikelihoodOptions options;
  double evaluations = 0.0;
  double terms = 0.0;
  double sigmas = 0.0;
  for (auto _ : state) {
    const PooledFit fit = fit_pooled_mle(run, steps, options);
    benchmark::DoNotOptimize(fit.nll);
    evaluations += static_cast<double>(fit.nll_evaluations);
    terms += static_cast<double>(fit.field_terms);
    sigmas += static_cast<double>(fit.profile_evaluations);
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(steps.size());
  state.counters["nll_evaluations"] = Counter(evaluations, Counter::kAvgIterations);
  state.counters["field_terms"] = Counter(terms, Counter::kAvgIterations);
  state.counters["sigma_evaluations"] = Counter(sigmas, Counter::kAvgIterations);
}

BENCHMARK(pooled_mle)->Unit(benchmark::kMillisecond);

/// Every likelihood fit of one Experiment 2 run (fit_run: all steps, each controller's, and,
/// with the argument 1, the prefixes of the look-ahead-free beta), as the pipeline does it.
void run_fits(benchmark::State& state) {
  const Trajectory& run = benchmarks::switching_run();
  RunFitOptions options;
  if (state.range(0) == 0) options.first_checkpoint = 0;
  double evaluations = 0.0;
  for (auto _ : state) {
    const RunFits fits = fit_run(run, options);
    benchmark::DoNotOptimize(fits.all.nll);
    evaluations += static_cast<double>(fits.all.nll_evaluations + fits.primary.nll_evaluations +
                                       fits.secondary.nll_evaluations);
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(run.size());
  state.counters["secondary_steps"] =
      static_cast<double>(steps_of(run, ControllerRole::kSecondary).size());
  state.counters["nll_evaluations"] = Counter(evaluations, Counter::kAvgIterations);
}

BENCHMARK(run_fits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The parts of a fit, to tell where its time goes (docs/performance.md): the repulsive field
// of every step at one sigma, and one NLL evaluation with and without its derivatives.

/// Every step of the benchmark run, with its repulsive offsets at AI 1's sigma, 0.55.
LikelihoodData run_data() {
  const Trajectory& run = benchmarks::simulated_run();
  LikelihoodData data(run, all_steps(run), FieldEvaluation::kFast, kDefaultCutoffExponent);
  data.set_sigma(0.55);
  return data;
}

void likelihood_set_sigma(benchmark::State& state) {
  LikelihoodData data = run_data();
  for (auto _ : state) benchmark::DoNotOptimize(data.set_sigma(0.55));
}
BENCHMARK(likelihood_set_sigma)->Unit(benchmark::kMillisecond);

void likelihood_nll(benchmark::State& state) {
  const LikelihoodData data = run_data();
  const LmdpWeights weights = lmdp_weights(0.72, static_cast<double>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(data.nll(weights));
}
BENCHMARK(likelihood_nll)->Arg(1)->Arg(300)->Arg(1000)->Arg(6760)->Unit(benchmark::kMicrosecond);

void likelihood_evaluate(benchmark::State& state) {
  const LikelihoodData data = run_data();
  const LmdpWeights weights = lmdp_weights(0.72, 1000.0);
  for (auto _ : state) benchmark::DoNotOptimize(data.evaluate(weights).nll);
}
BENCHMARK(likelihood_evaluate)->Unit(benchmark::kMillisecond);

/// One step of the "likelihood" scheme: the 140 cells' log-likelihoods at the pooled beta
/// from the shared evidence (evaluated beforehand for a sample of states, with the per-cell
/// values the scheme reads, so only the scheme's own work is timed). The scheme has seen the
/// whole run first (its fits), as in run_inference.
class NoSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
};

void likelihood_scheme_step(benchmark::State& state) {
  const Trajectory& run = benchmarks::simulated_run();
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  NoSink sink;
  run_inference(run, prior, schemes, FieldEvaluation::kFast, sink);
  auto& scheme = static_cast<LikelihoodScheme&>(*schemes.front());
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast, scheme.uses_cell_values());
  std::vector<StepEvidence> sample(64);
  for (std::size_t k = 0; k < sample.size(); ++k) {
    // Steps past the first checkpoints, which all have a fitted beta.
    simulator.evaluate(run, static_cast<int>(200 + k * 27 % 1800), sample[k]);
  }
  StepPosterior posterior;
  std::size_t next = 0;
  for (auto _ : state) {
    scheme.step(sample[next], posterior);
    benchmark::DoNotOptimize(posterior.log_probability.data());
    next = (next + 1) % sample.size();
  }
  state.counters["pooled_beta"] = scheme.fits().all.beta;
}
BENCHMARK(likelihood_scheme_step)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace abcirl
