// The reference posterior of calibration.csv (libs/likelihood/reference_posterior.h) on the
// common fine grid (54 x 40 bins of 0.025 over sigma [0.05, 1.4], alpha [0, 1]), over the
// first N steps of the simulated run of benchmark_support.h: N = 400, the calibration
// experiment's runs, and 2000, the study's.

#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmark_support.h"
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/reference_posterior.h>

namespace abcirl {
namespace {

std::vector<double> centres(double low, double high, int bins) {
  std::vector<double> values;
  for (int k = 0; k < bins; ++k) values.push_back(low + (k + 0.5) * (high - low) / bins);
  return values;
}

void reference(benchmark::State& state) {
  Trajectory run = benchmarks::simulated_run();
  const auto steps = std::min(static_cast<std::size_t>(state.range(0)), run.transitions.size());
  run.transitions.resize(steps);
  run.obstacles.resize(steps);
  const std::vector<int> indices = all_steps(run);
  const std::vector<double> sigmas = centres(0.05, 1.4, 54);
  const std::vector<double> alphas = centres(0.0, 1.0, 40);
  double evaluations = 0.0;
  for (auto _ : state) {
    const ReferencePosterior posterior = reference_posterior(run, indices, sigmas, alphas);
    benchmark::DoNotOptimize(posterior.probability.data());
    evaluations += static_cast<double>(posterior.evaluations);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["nll_evaluations"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
}

BENCHMARK(reference)->Arg(400)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abcirl
