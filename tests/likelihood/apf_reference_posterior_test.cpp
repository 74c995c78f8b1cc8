#include <cmath>

#include <gtest/gtest.h>

#include <abcirl/controllers/apf_controller.h>
#include <abcirl/likelihood/apf_reference_posterior.h>
#include <abcirl/likelihood/pooled_mle.h>

namespace abcirl {
namespace {

Trajectory apf_run(FieldParameters truth, int steps, std::uint64_t set) {
  WorldOptions options;
  options.max_transitions = steps;
  ApfController controller(truth);
  return simulate(options, generate_obstacle_set(set), controller);
}

// Whether the APF controller at theta reproduces every heading of `run`.
bool reproduces(const Trajectory& run, FieldParameters theta) {
  for (int t = 0; t < run.size(); ++t) {
    const Transition& step = run.transitions[static_cast<std::size_t>(t)];
    if (apf_heading(step.position, run.obstacles[static_cast<std::size_t>(t)], step.goal, theta) !=
        step.heading) {
      return false;
    }
  }
  return true;
}

TEST(ApfConsistentSet, HoldsTheTruthAndExactlyTheAlphasThatReproduceTheRun) {
  const FieldParameters truth{0.62, 0.48};
  const Trajectory run = apf_run(truth, 200, 3);
  std::vector<double> sigmas = {truth.sigma};
  for (int k = 0; k <= 40; ++k) sigmas.push_back(0.5 + 0.005 * k);
  const ApfConsistentSet set = apf_consistent_set(run, all_steps(run), sigmas, 0.0, 1.0);
  ASSERT_TRUE(set.consistent(0));
  EXPECT_LE(set.alpha_low[0], truth.alpha);
  EXPECT_GE(set.alpha_high[0], truth.alpha);
  EXPECT_LT(set.alpha_high[0] - set.alpha_low[0], 0.05);  // 200 steps pin alpha down
  int checked = 0;
  for (std::size_t k = 0; k < sigmas.size(); ++k) {
    if (!set.consistent(k)) {
      // No alpha reproduces the run at this sigma: a few probes confirm it.
      for (const double alpha : {0.1, 0.3, truth.alpha, 0.7, 0.9}) {
        EXPECT_FALSE(reproduces(run, {sigmas[k], alpha})) << sigmas[k] << " " << alpha;
      }
      continue;
    }
    ++checked;
    const double low = set.alpha_low[k];
    const double high = set.alpha_high[k];
    const double width = high - low;
    EXPECT_TRUE(reproduces(run, {sigmas[k], 0.5 * (low + high)}));
    if (width > 1e-9) {
      EXPECT_TRUE(reproduces(run, {sigmas[k], low + 1e-3 * width}));
      EXPECT_TRUE(reproduces(run, {sigmas[k], high - 1e-3 * width}));
    }
    // Just outside, some heading changes (unless the interval reaches the prior's end).
    if (low > 1e-6) {
      EXPECT_FALSE(reproduces(run, {sigmas[k], low - 1e-3 * (width + 1e-3)}));
    }
    if (high < 1.0 - 1e-6) {
      EXPECT_FALSE(reproduces(run, {sigmas[k], high + 1e-3 * (width + 1e-3)}));
    }
  }
  EXPECT_GE(checked, 1);
  EXPECT_EQ(set.consistent_sigmas(), checked);
  EXPECT_GT(set.gradient_evaluations, static_cast<long long>(run.size()));
}

}  // namespace
}  // namespace abcirl
