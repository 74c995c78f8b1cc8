#include <gtest/gtest.h>

#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

// Heads straight for the goal, from the attractive field alone.
class GoalSeeker : public Policy {
 public:
  Decision decide(const DecisionContext& context) override {
    return {heading_of(context.goal - context.position), ControllerRole::kPrimary};
  }
};

class FixedHeading : public Policy {
 public:
  Decision decide(const DecisionContext&) override { return {90, ControllerRole::kPrimary}; }
};

ObstacleSet no_obstacles() {
  ObstacleSet set;
  set.positions.resize(2, 0);
  return set;
}

TEST(Simulation, CollectsGoalsInOrderAndEndsAfterTheLast) {
  WorldOptions options;
  options.goals = {{25.0, 1.0}, {25.0, 2.0}};
  GoalSeeker policy;
  const Trajectory run = simulate(options, no_obstacles(), policy);
  // 0.13-steps from (25,0): the first goal is within 0.6 after 4 steps (0.52 from 1.0 => 0.48).
  ASSERT_FALSE(run.transitions.empty());
  EXPECT_EQ(run.transitions.front().goal, Vec2(25.0, 1.0));
  EXPECT_EQ(run.transitions.back().goal, Vec2(25.0, 2.0));
  EXPECT_LT((run.transitions.back().next_position - Vec2(25.0, 2.0)).norm(), 0.6);
  EXPECT_LT(run.size(), 20);
  EXPECT_EQ(summarize(run, options).goals_collected, 2);
  // The goal switches right after the step that came within 0.6 of it (docs/model.md 1, step 5).
  for (int k = 1; k < run.size(); ++k) {
    const Transition& before = run.transitions[k - 1];
    const bool collected = (before.next_position - before.goal).norm() < 0.6;
    EXPECT_EQ(run.transitions[k].goal != before.goal, collected) << "t = " << k;
  }
}

TEST(Simulation, StopsAtNTransitionsAndRecordsEveryStep) {
  WorldOptions options;
  options.max_transitions = 37;
  FixedHeading policy;
  const Trajectory run = simulate(options, generate_obstacle_set(3), policy);
  EXPECT_EQ(run.size(), 37);
  EXPECT_EQ(run.obstacles.size(), 37u);
  for (int k = 0; k < run.size(); ++k) {
    EXPECT_EQ(run.transitions[k].t, k);
    if (k > 0) {
      EXPECT_EQ(run.transitions[k].position, run.transitions[k - 1].next_position);
    }
  }
  // Obstacles move before the first decision (docs/model.md 1, step 1).
  ObstacleSet moved = generate_obstacle_set(3);
  advance_obstacles(moved);
  EXPECT_EQ(run.obstacles[0], moved.positions);
  EXPECT_EQ(obstacle_track(generate_obstacle_set(3), 37), run.obstacles);
}

TEST(Simulation, CountsCollisionsAtDecisionTimeWithoutEndingTheRun) {
  WorldOptions options;
  options.max_transitions = 5;
  ObstacleSet set;
  set.positions = Points(2, 1);
  set.positions.col(0) = Vec2(25.0, 0.2) - 0.13 * heading_vector(270);  // at (25, 0.2) at t = 0
  set.headings = {270};
  FixedHeading policy;
  const Trajectory run = simulate(options, set, policy);
  const RunSummary summary = summarize(run, options);
  EXPECT_EQ(summary.steps, 5);
  EXPECT_EQ(summary.collisions, 3);  // distances 0.2, 0.06, 0.32, then 0.58, 0.84
  EXPECT_DOUBLE_EQ(summary.primary_share, 1.0);
}

}  // namespace
}  // namespace abcirl
