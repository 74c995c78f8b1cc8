#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/random.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

// The 200 transitions of AI 1 (sigma 0.55, alpha 0.72), Experiment 1, obstacle set 1
// (docs/model.md 1 and 3), computed independently from docs/model.md.
TEST(Controllers, ApfRunReproducesTheFixtureTransitions) {
  WorldOptions options;
  options.max_transitions = 200;
  ApfController ai1({0.55, 0.72});
  const Trajectory run = simulate(options, generate_obstacle_set(1), ai1);
  const CsvTable fixture =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-transitions.csv"));
  ASSERT_EQ(fixture.rows().size(), 200u);
  ASSERT_EQ(run.size(), 200);
  for (const CsvRow& row : fixture.rows()) {
    const auto k = static_cast<int>(row.integer(0));
    const Transition& step = run.transitions[k];
    ASSERT_EQ(step.heading, row.integer(3)) << "t = " << k;
    EXPECT_TRUE(testing::points_near(step.position, Vec2(row.number(1), row.number(2)), 1e-9));
    EXPECT_TRUE(testing::points_near(step.next_position, Vec2(row.number(4), row.number(5)), 1e-9));
    EXPECT_EQ(step.goal, Vec2(row.number(6), row.number(7)));
    EXPECT_EQ(to_string(step.controller), row.text(8));
  }
  // The fixture's obstacle positions at decision time, t = 180..199.
  const CsvTable obstacles =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-obstacles-t180-199.csv"));
  for (const CsvRow& row : obstacles.rows()) {
    const auto t = static_cast<int>(row.integer(0));
    const auto j = static_cast<Eigen::Index>(row.integer(1));
    EXPECT_TRUE(
        testing::points_near(run.obstacles[t].col(j), Vec2(row.number(2), row.number(3)), 1e-9));
  }
}

TEST(Controllers, ApfHeadsForTheGoalWhenTheFieldIsFlat) {
  Points none(2, 0);
  EXPECT_EQ(apf_heading(Vec2(0.0, 0.0), none, Vec2(0.0, 5.0), {0.5, 0.5}), 90);
  // Pure repulsion (alpha = 1) with no obstacles: d = 0, so straight for the goal.
  EXPECT_EQ(apf_heading(Vec2(0.0, 0.0), none, Vec2(-3.0, 0.0), {0.5, 1.0}), 180);
}

TEST(Controllers, RlControllerPicksTheLowestValueBoundaryStateAndBreaksTiesLow) {
  Eigen::VectorXd repulsive = Eigen::VectorXd::Zero(360);
  Eigen::VectorXd attractive = Eigen::VectorXd::Constant(360, 1.0);
  EXPECT_EQ(rl_heading(repulsive, attractive, 0.5), 1);  // all tied: the smallest heading
  attractive(99) = 0.5;
  attractive(199) = 0.5;
  EXPECT_EQ(rl_heading(repulsive, attractive, 0.5), 100);
  repulsive(99) = 2.0;
  EXPECT_EQ(rl_heading(repulsive, attractive, 0.5), 200);
  EXPECT_EQ(rl_heading(repulsive, attractive, 0.0), 100);  // alpha 0: only the goal counts
}

// rl_heading takes its minimum in 8 lanes; it must agree with a plain running argmin (first
// minimum wins) on values with ties inside a lane, across lanes and at both ends.
TEST(Controllers, RlHeadingEqualsARunningArgminWithTies) {
  std::mt19937_64 generator(7);
  for (int trial = 0; trial < 2000; ++trial) {
    // Few levels (many ties, mostly early) or many (a unique minimum anywhere).
    std::uniform_int_distribution<int> level(0, trial % 2 == 0 ? 5 : 5000);
    Eigen::VectorXd repulsive(360);
    Eigen::VectorXd attractive(360);
    for (int h = 0; h < 360; ++h) {
      repulsive(h) = level(generator);
      attractive(h) = level(generator);
    }
    const double alpha = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 1.0 : 0.25);
    int expected = 1;
    double lowest = alpha * repulsive(0) + (1.0 - alpha) * attractive(0);
    for (int h = 1; h < 360; ++h) {
      const double value = alpha * repulsive(h) + (1.0 - alpha) * attractive(h);
      if (value < lowest) {
        lowest = value;
        expected = h + 1;
      }
    }
    ASSERT_EQ(rl_heading(repulsive, attractive, alpha), expected) << "trial " << trial;
  }
}

TEST(Controllers, RlControllerWithNoObstaclesHeadsForTheGoal) {
  RlController rl({0.5, 0.7});
  Points none(2, 0);
  const Vec2 position(0.0, 0.0);
  const Vec2 goal(-3.0, 3.0);
  EXPECT_EQ(rl.decide({0, position, none, goal}).heading, 135);
}

// Secondary schedule (docs/model.md 3): triggered when not engaged and an obstacle is within 1; it
// then makes that decision and the next 9, after which the primary decides and the trigger is
// checked again.
TEST(Controllers, SwitchingControllerRunsTheSecondaryForTenDecisions) {
  SwitchingController controller({0.5, 0.7}, {0.5, 1.0});
  Points near(2, 1);
  near << 0.5, 0.0;
  Points far(2, 1);
  far << 30.0, 0.0;
  const Vec2 position(0.0, 0.0);
  const Vec2 goal(0.0, 10.0);
  std::vector<ControllerRole> roles;
  for (int t = 0; t < 25; ++t) {
    // Near at t = 0 (triggers), near again during the takeover (ignored), far from 9 to 10,
    // near again from 11 (triggers as soon as the primary has decided once).
    const bool is_near = t < 9 || t >= 11;
    roles.push_back(controller.decide({t, position, is_near ? near : far, goal}).controller);
  }
  for (int t = 0; t < 10; ++t) EXPECT_EQ(roles[t], ControllerRole::kSecondary) << t;
  EXPECT_EQ(roles[10], ControllerRole::kPrimary);
  for (int t = 11; t < 21; ++t) EXPECT_EQ(roles[t], ControllerRole::kSecondary) << t;
  EXPECT_EQ(roles[21], ControllerRole::kSecondary);  // still near at 21: re-triggered
}

// The stochastic rule (docs/model.md 3): with an obstacle always near, the takeovers start only
// at free decisions, last dwell_min..dwell_max decisions (each length drawn), a share of about
// hazard of the free decisions start one, and the same seed gives the same sequence, replayed
// here from the documented draw order.
TEST(Controllers, HazardRuleDrawsTakeoversAndDwellsAsDocumented) {
  SwitchingOptions rule;
  rule.rule = TakeoverRule::kHazard;
  rule.hazard = 0.3;
  rule.dwell_min = 4;
  rule.dwell_max = 9;
  rule.seed = 5;
  SwitchingController controller({0.5, 0.7}, {0.5, 1.0}, rule);
  Points near(2, 1);
  near << 0.5, 0.0;
  const Vec2 position(0.0, 0.0), goal(0.0, 10.0);
  std::mt19937_64 replay(5);
  int remaining = 0, free = 0, onsets = 0;
  std::vector<int> lengths(10, 0);
  for (int t = 0; t < 20000; ++t) {
    bool expected = false;
    if (remaining == 0) {
      ++free;
      if (portable_uniform(replay) < rule.hazard) {
        remaining = 4 + static_cast<int>(std::floor(6.0 * portable_uniform(replay)));
        ++onsets;
        ++lengths[static_cast<std::size_t>(remaining)];
      }
    }
    if (remaining > 0) {
      expected = true;
      --remaining;
    }
    const bool secondary =
        controller.decide({t, position, near, goal}).controller == ControllerRole::kSecondary;
    ASSERT_EQ(secondary, expected) << t;
  }
  EXPECT_TRUE(testing::near(static_cast<double>(onsets) / free, 0.3, 0.02));
  for (int d = 4; d <= 9; ++d) EXPECT_GT(lengths[static_cast<std::size_t>(d)], onsets / 8) << d;
  EXPECT_EQ(lengths[3], 0);
}

}  // namespace
}  // namespace abcirl
