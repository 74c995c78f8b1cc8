#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "switching_samples.h"
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/switching/attribution.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/world/obstacles.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

// Runs whose takeover rule is none of the fit's models (docs/switching.md, "Measured on an
// unknown rule"): the secondary engages with a probability per free decision within a trigger
// distance and keeps control for a uniformly drawn dwell (SwitchingController's hazard rule,
// libs/controllers). The default fit, which does not know the rule, is held to AUROC >= 0.93
// and F1 >= 0.90 on the mean of the first three obstacle sets (the benchmark
// switching_rules_benchmark checks eight).
struct Case {
  double primary_alpha, secondary_alpha, trigger, hazard;
  int dwell_min, dwell_max;
};

void expect_found(const Case& c) {
  double auroc_sum = 0.0, f1_sum = 0.0;
  const int sets = 3;
  for (int set = 1; set <= sets; ++set) {
    SwitchingOptions rule;
    rule.rule = TakeoverRule::kHazard;
    rule.trigger_distance = c.trigger;
    rule.hazard = c.hazard;
    rule.dwell_min = c.dwell_min;
    rule.dwell_max = c.dwell_max;
    rule.seed = static_cast<std::uint64_t>(100 + set);
    SwitchingController controller({1.0, c.primary_alpha}, {1.0, c.secondary_alpha}, rule);
    const Trajectory run = simulate(WorldOptions{}, generate_obstacle_set(set), controller);
    const std::vector<bool> truth = testing::true_labels(run);
    const SwitchingResult result = fit_switching(testing::grid_evidence(run), {});
    const double a = auroc(result.p_secondary, truth);
    const double f = score_segmentation(result.segmentation, truth).f1;
    std::printf("set %d: auroc %.4f f1 %.4f (rule %s)\n", set, a, f,
                std::string(to_string(result.chosen().model)).c_str());
    auroc_sum += a;
    f1_sum += f;
  }
  EXPECT_GE(auroc_sum / sets, 0.93);
  EXPECT_GE(f1_sum / sets, 0.90);
}

TEST(UnknownRule, DefaultFitFindsAGoalSeekingSecondary) {
  expect_found({0.6, 0.05, 1.4, 0.35, 4, 18});
}

TEST(UnknownRule, DefaultFitFindsAnAvoidingSecondaryWithLongDwells) {
  expect_found({0.55, 0.9, 0.8, 0.5, 6, 25});
}

}  // namespace
}  // namespace abcirl
