// Boundary-field evaluation for one ABC step (the hot path of ABC, docs/model.md 4): the repulsive
// field of the 14 grid sigmas at the 360 boundary states, fast against reference.

#include <benchmark/benchmark.h>

#include "benchmark_support.h"
#include <abcirl/abc/prior.h>
#include <abcirl/controllers/boundary_fields.h>

namespace abcirl {
namespace {

/// Stride through the run when picking states: coprime with its length, so the few
/// iterations of a short benchmark (the reference) still sample the whole run evenly.
constexpr int kStateStride = 97;

/// One iteration evaluates the fields of one state of the simulated run, striding through
/// the whole run so the figure is the average over its states. Counters: `terms` is the Gaussian
/// terms evaluated per step; `per_term` is the time per term.
void evaluate_fields(benchmark::State& state, FieldEvaluation field_evaluation,
                     double cutoff_exponent) {
  const Trajectory& run = benchmarks::simulated_run();
  const BoundaryFieldEvaluator evaluator(GridPrior::study_grid().sigmas(), field_evaluation,
                                         cutoff_exponent);
  BoundaryFields fields;
  long long terms = 0;
  int index = 0;
  for (auto _ : state) {
    const Transition& step = run.transitions[static_cast<std::size_t>(index)];
    terms += evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(index)],
                                step.goal, fields);
    benchmark::DoNotOptimize(fields.repulsive.data());
    benchmark::ClobberMemory();
    index = (index + kStateStride) % run.size();
  }
  state.counters["terms"] =
      benchmark::Counter(static_cast<double>(terms), benchmark::Counter::kAvgIterations);
  // Seconds per term (printed with an SI prefix, e.g. 600p = 0.6 ns).
  state.counters["per_term"] = benchmark::Counter(
      static_cast<double>(terms), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["run_steps"] = static_cast<double>(run.size());
}

BENCHMARK_CAPTURE(evaluate_fields, fast, FieldEvaluation::kFast, kDefaultCutoffExponent)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(evaluate_fields, reference, FieldEvaluation::kReference, kDefaultCutoffExponent)
    ->Unit(benchmark::kMicrosecond);

// The fast path at tighter cutoffs (exponent 20, 25, 30 instead of 60 ln 2 = 41.6): cost is
// proportional to the kept terms; docs/performance.md, "Cutoff", has what they do to the RL
// choices.
BENCHMARK_CAPTURE(evaluate_fields, fast_cutoff_20, FieldEvaluation::kFast, 20.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(evaluate_fields, fast_cutoff_25, FieldEvaluation::kFast, 25.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(evaluate_fields, fast_cutoff_30, FieldEvaluation::kFast, 30.0)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace abcirl
