// One pooled maximum-likelihood fit (SPEC.md 6) over every step of the simulated run of
// benchmark_support.h, with the default LikelihoodOptions.

#include <vector>

#include <benchmark/benchmark.h>

#include "benchmark_support.h"
#include <abcirl/likelihood/pooled_mle.h>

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
  for (auto _ : state) {
    const PooledFit fit = fit_pooled_mle(run, steps, options);
    benchmark::DoNotOptimize(fit.nll);
    evaluations += static_cast<double>(fit.nll_evaluations);
    terms += static_cast<double>(fit.field_terms);
  }
  using benchmark::Counter;
  state.counters["steps"] = static_cast<double>(steps.size());
  state.counters["nll_evaluations"] = Counter(evaluations, Counter::kAvgIterations);
  state.counters["field_terms"] = Counter(terms, Counter::kAvgIterations);
}

BENCHMARK(pooled_mle)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abcirl
