// One ABC step and one whole ABC run (docs/model.md 4) with the three default grid schemes, on the
// simulated run of benchmark_support.h.

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmark_support.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/abc/smc_scheme.h>
#include <abcirl/abc/smc_subsample_scheme.h>

namespace abcirl {
namespace {

/// The three grid schemes of the default method list, one per built-in kernel.
std::vector<std::unique_ptr<Scheme>> grid_schemes() {
  register_builtin_methods();
  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const char* method : {"grid/exponential", "grid/gaussian", "grid/gaussian-variance"}) {
    schemes.push_back(SchemeRegistry::instance().create(method, "bench"));
  }
  return schemes;
}

/// Keeps the posteriors observable without doing any work of its own, so the benchmark
/// measures inference alone (a real sink writes tables; that cost belongs to the experiment).
class DiscardingSink : public PosteriorSink {
 public:
  void consume(std::size_t method, const StepEvidence& evidence, const StepPosterior& posterior,
               int one_step_ahead_heading) override {
    (void)method;
    (void)evidence;
    checksum_ += posterior.log_probability(0) + one_step_ahead_heading;
    benchmark::DoNotOptimize(checksum_);
  }

 private:
  double checksum_ = 0.0;
};

/// Stride through the run when picking states: coprime with its length, so the few
/// iterations of a short benchmark still sample the whole run evenly.
constexpr int kStateStride = 97;

/// One ABC step: the shared evidence (fields of the 14 sigmas, RL heading and distance of
/// the 140 cells; StepSimulator::evaluate) plus the three kernels' posteriors.
void abc_step(benchmark::State& state, FieldEvaluation field_evaluation) {
  const Trajectory& run = benchmarks::simulated_run();
  const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), field_evaluation);
  std::vector<std::unique_ptr<Scheme>> schemes = grid_schemes();
  const RunContext context{run, prior, simulator, nullptr};
  for (auto& scheme : schemes) scheme->begin_run(context);
  StepEvidence evidence;
  StepPosterior posterior;
  long long terms = 0;
  int index = 0;
  for (auto _ : state) {
    simulator.evaluate(run, index, evidence);
    terms += evidence.field_terms;
    for (auto& scheme : schemes) {
      scheme->step(evidence, posterior);
      benchmark::DoNotOptimize(posterior.log_probability.data());
    }
    index = (index + kStateStride) % run.size();
  }
  state.counters["terms"] =
      benchmark::Counter(static_cast<double>(terms), benchmark::Counter::kAvgIterations);
}

BENCHMARK_CAPTURE(abc_step, fast, FieldEvaluation::kFast)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(abc_step, reference, FieldEvaluation::kReference)->Unit(benchmark::kMicrosecond);

/// One whole run of ABC: run_inference over the 2000-step trajectory with the three grid
/// schemes. Counters split the time into shared evidence and the schemes (InferenceCost).
void abc_run(benchmark::State& state) {
  const Trajectory& run = benchmarks::simulated_run();
  const GridPrior prior = GridPrior::study_grid();
  double evidence_seconds = 0.0;
  double scheme_seconds = 0.0;
  long long terms = 0;
  for (auto _ : state) {
    std::vector<std::unique_ptr<Scheme>> schemes = grid_schemes();
    DiscardingSink sink;
    const InferenceCost cost = run_inference(run, prior, schemes, FieldEvaluation::kFast, sink);
    evidence_seconds += cost.evidence_seconds;
    for (const double seconds : cost.scheme_seconds) scheme_seconds += seconds;
    terms += cost.field_terms;
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(run.size());
  state.counters["evidence_s"] = Counter(evidence_seconds, Counter::kAvgIterations);
  state.counters["schemes_s"] = Counter(scheme_seconds, Counter::kAvgIterations);
  state.counters["terms_per_step"] =
      Counter(static_cast<double>(terms) / run.size(), Counter::kAvgIterations);
}

BENCHMARK(abc_run)->Unit(benchmark::kMillisecond);

/// The first `steps` steps of the benchmark run.
Trajectory first_steps(std::size_t steps) {
  Trajectory run = benchmarks::simulated_run();
  run.transitions.resize(std::min(steps, run.transitions.size()));
  run.obstacles.resize(run.transitions.size());
  return run;
}

/// The "smc" scheme of the default method list over a whole run, every step as data, and its
/// cost alone (`scheme_s`, from InferenceCost; the shared evidence, which the grid schemes pay
/// for, is the rest). The run length is the benchmark's argument: 2000 (the study's) and 400
/// (the calibration experiment's). The second argument, when given, is the population size
/// (smc:particles=N). Counters: resample-move events, lattice field columns evaluated.
void smc_run(benchmark::State& state) {
  const Trajectory run = first_steps(static_cast<std::size_t>(state.range(0)));
  const GridPrior prior = GridPrior::study_grid();
  register_builtin_methods();
  // Built as the registry builds "smc[:particles=N]/exponential", held as the concrete type
  // for its counters.
  SmcOptions options;
  if (state.range(1) > 0) options.particles = static_cast<int>(state.range(1));
  double scheme_seconds = 0.0;
  double resamplings = 0.0;
  double columns = 0.0;
  double pieces = 0.0;
  for (auto _ : state) {
    auto owned = std::make_unique<SmcScheme>(
        KernelRegistry::instance().create("exponential", "bench"), options);
    const SmcScheme& smc = *owned;
    std::vector<std::unique_ptr<Scheme>> schemes;
    schemes.push_back(std::move(owned));
    DiscardingSink sink;
    const InferenceCost cost = run_inference(run, prior, schemes, FieldEvaluation::kFast, sink);
    scheme_seconds += cost.scheme_seconds.front();
    resamplings += smc.resamplings();
    columns += static_cast<double>(smc.field_columns());
    pieces += static_cast<double>(smc.lattice_pieces());
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(run.size());
  state.counters["scheme_s"] = Counter(scheme_seconds, Counter::kAvgIterations);
  state.counters["resamplings"] = Counter(resamplings, Counter::kAvgIterations);
  state.counters["field_columns"] = Counter(columns, Counter::kAvgIterations);
  state.counters["pieces"] = Counter(pieces, Counter::kAvgIterations);
}

BENCHMARK(smc_run)
    ->Args({2000, 0})
    ->Args({400, 0})
    ->Args({2000, 2000})
    ->Args({2000, 20000})
    ->Unit(benchmark::kMillisecond);

/// The subsampled sampler ("smc-subsample", 48 steps scaled by T / D) on the same runs, for
/// comparison; the second argument, when given, is its population size.
void smc_subsample_run(benchmark::State& state) {
  const Trajectory run = first_steps(static_cast<std::size_t>(state.range(0)));
  const GridPrior prior = GridPrior::study_grid();
  register_builtin_methods();
  SmcSubsampleOptions options;
  if (state.range(1) > 0) options.particles = static_cast<int>(state.range(1));
  double scheme_seconds = 0.0;
  double simulations = 0.0;
  for (auto _ : state) {
    auto owned = std::make_unique<SmcSubsampleScheme>(
        KernelRegistry::instance().create("exponential", "bench"), options);
    const SmcSubsampleScheme& smc = *owned;
    std::vector<std::unique_ptr<Scheme>> schemes;
    schemes.push_back(std::move(owned));
    DiscardingSink sink;
    const InferenceCost cost = run_inference(run, prior, schemes, FieldEvaluation::kFast, sink);
    scheme_seconds += cost.scheme_seconds.front();
    simulations += static_cast<double>(smc.simulations());
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(run.size());
  state.counters["scheme_s"] = Counter(scheme_seconds, Counter::kAvgIterations);
  state.counters["simulations"] = Counter(simulations, Counter::kAvgIterations);
}

BENCHMARK(smc_subsample_run)->Args({2000, 0})->Args({2000, 20000})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abcirl
