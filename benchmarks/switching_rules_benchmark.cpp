// The switching fit on runs whose takeover rule is unlike the study's (docs/switching.md,
// "Measured on an unknown rule"): the secondary engages with a probability per decision
// within a trigger distance and keeps control for a uniformly drawn dwell
// (SwitchingController with TakeoverRule::kHazard, libs/controllers), which is none of the
// fit's models. Each benchmark fits one case on several obstacle sets and reports the mean
// AUROC and F1 of the default fit over them, and the CPU time of the fit alone.

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <benchmark/benchmark.h>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/switching/attribution.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/world/obstacles.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

struct RuleCase {
  double sigma, primary_alpha, secondary_alpha, trigger, hazard;
  int dwell_min, dwell_max;
};

// The two cases of docs/switching.md: a goal-seeking and an avoiding secondary.
const double kSigma = std::getenv("SIGMA") ? std::atof(std::getenv("SIGMA")) : 0.55;
const RuleCase kCases[2] = {{kSigma, 0.6, 0.05, 1.4, 0.35, 4, 18},
                            {kSigma, 0.55, 0.9, 0.8, 0.5, 6, 25}};
constexpr int kSets = 8;

struct Run {
  Trajectory trajectory;
  SwitchingEvidence evidence;
};

const std::vector<Run>& runs_of(int which) {
  static std::vector<std::vector<Run>> all = [] {
    static const GridPrior prior = GridPrior::study_grid();
    const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
    std::vector<std::vector<Run>> cases(2);
    for (int c = 0; c < 2; ++c) {
      const RuleCase& k = kCases[c];
      cases[static_cast<std::size_t>(c)].resize(kSets);
      for (int set = 1; set <= kSets; ++set) {
        SwitchingOptions rule;
        rule.rule = TakeoverRule::kHazard;
        rule.trigger_distance = k.trigger;
        rule.hazard = k.hazard;
        rule.dwell_min = k.dwell_min;
        rule.dwell_max = k.dwell_max;
        rule.seed = static_cast<std::uint64_t>(100 + set);
        SwitchingController controller({k.sigma, k.primary_alpha}, {k.sigma, k.secondary_alpha},
                                       rule);
        Run& run = cases[static_cast<std::size_t>(c)][static_cast<std::size_t>(set - 1)];
        run.trajectory = simulate(WorldOptions{}, generate_obstacle_set(set), controller);
      }
    }
    for (auto& runs : cases) {
      for (Run& run : runs) {
        run.evidence.begin(run.trajectory, prior.support());
        StepEvidence step;
        for (int t = 0; t < run.trajectory.size(); ++t) {
          simulator.evaluate(run.trajectory, t, step);
          run.evidence.observe(step);
        }
      }
    }
    return cases;
  }();
  return all[static_cast<std::size_t>(which)];
}

std::vector<bool> labels_of(const Trajectory& trajectory) {
  std::vector<bool> labels;
  for (const Transition& step : trajectory.transitions) {
    labels.push_back(step.controller == ControllerRole::kSecondary);
  }
  return labels;
}

void fit_case(benchmark::State& state, SwitchingFitOptions options) {
  const int which = static_cast<int>(state.range(0));
  const std::vector<Run>& runs = runs_of(which);
  double iterations = 0.0;
  double auroc_sum = 0.0, f1_sum = 0.0, worst_auroc = 1.0, worst_f1 = 1.0;
  for (auto _ : state) {
    auroc_sum = f1_sum = 0.0;
    worst_auroc = worst_f1 = 1.0;
    for (const Run& run : runs) {
      const SwitchingResult result = fit_switching(run.evidence, options);
      const std::vector<bool> truth = labels_of(run.trajectory);
      const double a = auroc(result.p_secondary, truth);
      const double f = score_segmentation(result.segmentation, truth).f1;
      auroc_sum += a;
      f1_sum += f;
      worst_auroc = std::min(worst_auroc, a);
      worst_f1 = std::min(worst_f1, f);
      {
        iterations += result.kernel_iterations;
        std::vector<bool> marginal;
        for (Eigen::Index t = 0; t < result.p_secondary.size(); ++t)
          marginal.push_back(result.p_secondary(t) > 0.5);
        const SegmentationScore ms = score_segmentation(marginal, truth);
        const SegmentationScore vs = score_segmentation(result.segmentation, truth);
        std::fprintf(stderr,
                     "case %d steps %d: auroc %.4f f1 %.4f (p %.3f r %.3f) marginal f1 %.4f (p "
                     "%.3f r %.3f) takeover recall %.3f rule %s\n",
                     which + 1, run.trajectory.size(), a, f, vs.precision, vs.recall, ms.f1,
                     ms.precision, ms.recall, vs.takeover_recall,
                     std::string(to_string(result.chosen().model)).c_str());
      }
    }
  }
  state.counters["auroc"] = auroc_sum / kSets;
  state.counters["f1"] = f1_sum / kSets;
  state.counters["worst_auroc"] = worst_auroc;
  state.counters["worst_f1"] = worst_f1;
  state.counters["runs"] = kSets;
  state.counters["em_iterations"] = iterations / kSets;
}

void unknown_rule_default(benchmark::State& state) { fit_case(state, SwitchingFitOptions{}); }
BENCHMARK(unknown_rule_default)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->Iterations(1);

void unknown_rule_negative_binomial(benchmark::State& state) {
  SwitchingFitOptions options;
  options.models = {TakeoverModel::kFixed, TakeoverModel::kNegativeBinomial};
  fit_case(state, options);
}
BENCHMARK(unknown_rule_negative_binomial)
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void unknown_rule_fixed(benchmark::State& state) {
  SwitchingFitOptions options;
  options.models = {TakeoverModel::kFixed};
  fit_case(state, options);
}
BENCHMARK(unknown_rule_fixed)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->Iterations(1);

// What the fit is measured against: the shared ABC evidence of one of these runs (the 140
// cells' distances of every step), which the inference loop computes anyway.
void unknown_rule_evidence(benchmark::State& state) {
  static const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  const Trajectory& run = runs_of(0).front().trajectory;
  StepEvidence step;
  for (auto _ : state) {
    for (int t = 0; t < run.size(); ++t) simulator.evaluate(run, t, step);
    benchmark::DoNotOptimize(step.distances.data());
  }
  state.counters["steps"] = run.size();
}
BENCHMARK(unknown_rule_evidence)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace abcirl
