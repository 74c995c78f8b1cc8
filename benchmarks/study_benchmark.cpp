// The ABC part of the full reproduction: run_inference with the three grid schemes over the
// study's 120 runs (4 AIs x 3 experiments x 10 obstacle sets; docs/model.md 3), spread over the
// machine's cores as the experiments spread them. Compare with the arithmetic estimate in
// docs/performance.md (terms x time per vectorised exp / cores).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include <abcirl/abc/inference.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

/// The 120 runs of the study (experiments/configs/experiment{1,2,3}.json): every AI of report
/// Table 1 on obstacle sets 1..10, alone (Experiment 1) or with a secondary controller of the
/// primary's sigma and alpha 1 (Experiment 2) or 0.01 (Experiment 3). Simulated once; about
/// 0.5 GB of obstacle positions.
const std::vector<Trajectory>& study_runs() {
  static const std::vector<Trajectory> runs = [] {
    const FieldParameters ais[] = {{0.55, 0.72}, {0.62, 0.98}, {1.40, 0.75}, {1.00, 0.75}};
    const std::optional<double> secondary_alphas[] = {std::nullopt, 1.0, 0.01};
    std::vector<Trajectory> all;
    for (const std::optional<double>& secondary_alpha : secondary_alphas) {
      for (const FieldParameters& ai : ais) {
        for (std::uint64_t set = 1; set <= 10; ++set) {
          const ObstacleSet obstacles = generate_obstacle_set(set);
          if (secondary_alpha) {
            SwitchingController controller(ai, {ai.sigma, *secondary_alpha});
            all.push_back(simulate(WorldOptions{}, obstacles, controller));
          } else {
            ApfController controller(ai);
            all.push_back(simulate(WorldOptions{}, obstacles, controller));
          }
        }
      }
    }
    return all;
  }();
  return runs;
}

class DiscardingSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence&, const StepPosterior& posterior,
               int one_step_ahead_heading) override {
    checksum_ += posterior.log_probability(0) + one_step_ahead_heading;
    benchmark::DoNotOptimize(checksum_);
  }

 private:
  double checksum_ = 0.0;
};

/// Wall time of ABC over all 120 runs on state.range(0) threads, each taking the next run.
/// The CPU column is the process's CPU time (all threads): on a machine shared with other
/// work, CPU / threads is what the wall time would be on an idle one.
void abc_study(benchmark::State& state) {
  register_builtin_methods();
  const std::vector<Trajectory>& runs = study_runs();
  const GridPrior prior = GridPrior::study_grid();
  const auto thread_count = static_cast<std::size_t>(state.range(0));
  std::atomic<long long> terms{0};
  for (auto _ : state) {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t r = next++; r < runs.size(); r = next++) {
        std::vector<std::unique_ptr<Scheme>> schemes;
        for (const char* method : {"grid/exponential", "grid/gaussian", "grid/gaussian-variance"}) {
          schemes.push_back(SchemeRegistry::instance().create(method, "bench"));
        }
        DiscardingSink sink;
        terms += run_inference(runs[r], prior, schemes, FieldEvaluation::kFast, sink).field_terms;
      }
    };
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < thread_count; ++t) threads.emplace_back(work);
    for (std::thread& thread : threads) thread.join();
  }
  long long steps = 0;
  for (const Trajectory& run : runs) steps += run.size();
  using benchmark::Counter;
  state.counters["runs"] = static_cast<double>(runs.size());
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["terms"] = Counter(static_cast<double>(terms), Counter::kAvgIterations);
  state.counters["terms_per_step"] =
      Counter(static_cast<double>(terms) / static_cast<double>(steps), Counter::kAvgIterations);
}

// One thread and all of them: the ratio of the two wall times is the scaling of the runs.
BENCHMARK(abc_study)
    ->Arg(1)
    ->Arg(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))
    ->ArgName("threads")
    ->Iterations(3)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace abcirl
