#include <gtest/gtest.h>

#include <abcirl/closed_loop/closed_loop.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/controllers/switching_controller.h>

namespace abcirl {
namespace {

WorldOptions short_world(int steps) {
  WorldOptions world;
  world.max_transitions = steps;
  return world;
}

Trajectory apf_run(FieldParameters theta, int steps, std::uint64_t set) {
  ApfController apf(theta);
  return simulate(short_world(steps), generate_obstacle_set(set), apf);
}

// Replaying the observed obstacles is the run on the same obstacle set: the RL controller run
// forward on an APF run's obstacles is exactly the RL controller simulated on that set.
TEST(ClosedLoop, ReplayingTheObstaclesIsSimulatingTheSameSet) {
  const FieldParameters theta{0.55, 0.72};
  const Trajectory observed = apf_run(theta, 400, 4);
  RlController rl(theta);
  const Trajectory simulated = simulate(short_world(400), generate_obstacle_set(4), rl);
  const Trajectory forward =
      run_forward(observed, {{theta, std::nullopt}, {}, {}}, short_world(400), 1);
  ASSERT_EQ(forward.size(), simulated.size());
  for (int k = 0; k < forward.size(); ++k) {
    EXPECT_EQ(forward.transitions[k].heading, simulated.transitions[k].heading) << "t = " << k;
    EXPECT_EQ(forward.transitions[k].next_position, simulated.transitions[k].next_position);
  }
}

// The RL controller at the truth, on data it made itself, reproduces them exactly: distance 0
// and the same behaviour.
TEST(ClosedLoop, TheDemonstratorsOwnControllerReproducesItsRun) {
  const FieldParameters theta{1.0, 0.75};
  RlController rl(theta);
  const WorldOptions world = short_world(600);
  const Trajectory observed = simulate(world, generate_obstacle_set(2), rl);
  const ClosedLoopResult result =
      closed_loop(observed, {{theta, std::nullopt}, {}, {}}, world, 20, 1);
  EXPECT_EQ(result.seeds, 1);  // deterministic: one run whatever the seeds
  ASSERT_TRUE(result.distance_100 && result.distance_500);
  EXPECT_EQ(*result.distance_100, 0.0);
  EXPECT_EQ(*result.distance_500, 0.0);
  const Behaviour own = behaviour_of(observed, world);
  EXPECT_EQ(result.goals_collected, own.goals_collected);
  EXPECT_EQ(result.collisions, own.collisions);
  ASSERT_TRUE(own.first_goal_steps);
  EXPECT_EQ(result.first_goal_steps, static_cast<double>(*own.first_goal_steps));
  // Another theta strays from the path.
  const ClosedLoopResult other =
      closed_loop(observed, {{{0.3, 0.2}, std::nullopt}, {}, {}}, world, 1, 1);
  ASSERT_TRUE(other.distance_500);
  EXPECT_GT(*other.distance_500, 0.1);
}

TEST(ClosedLoop, FirstGoalAndDistanceFollowTheirDefinitions) {
  WorldOptions world = short_world(10);
  world.goals = {{25.0, 0.52}, {0.0, 0.0}};
  Trajectory run;
  Vec2 position = world.robot_start;
  for (int t = 0; t < 6; ++t) {  // heading 90: +y; after 1 step y = 0.13 (0.39 from the goal)
    const Vec2 next = position + kStepLength * heading_vector(90);
    run.transitions.push_back(
        {t, position, next, 90, world.goals[t < 1 ? 0 : 1], ControllerRole::kPrimary});
    run.obstacles.push_back(Points(2, 0));
    position = next;
  }
  const Behaviour behaviour = behaviour_of(run, world);
  ASSERT_TRUE(behaviour.first_goal_steps);
  EXPECT_EQ(*behaviour.first_goal_steps, 1);
  EXPECT_EQ(behaviour.goals_collected, 1);
  Trajectory shifted = run;
  for (Transition& step : shifted.transitions) step.next_position += Vec2(0.3, 0.4);
  ASSERT_TRUE(mean_distance_to_path(shifted, run, 4));
  EXPECT_NEAR(*mean_distance_to_path(shifted, run, 4), 0.5, 1e-12);
  EXPECT_FALSE(mean_distance_to_path(shifted, run, 7));  // fewer steps than the window
}

// The fitted secondary takes over by the rule of docs/model.md 3: the same roles, decision for
// decision, as the study's switching controller on the same positions.
TEST(ClosedLoop, TheFittedSecondaryEngagesByTheStudysRule) {
  const FieldParameters primary{1.0, 0.75}, secondary{1.0, 1.0};
  const SwitchingOptions options{
      .rule = TakeoverRule::kEngaged, .trigger_distance = 1.0, .engaged_steps = 10};
  const Trajectory observed = apf_run(primary, 800, 3);
  const Trajectory forward = run_forward(
      observed, {{primary, std::nullopt}, FittedController{secondary, std::nullopt}, options},
      short_world(800), 1);
  SwitchingController reference(primary, secondary, options);
  int secondary_steps = 0;
  for (int k = 0; k < forward.size(); ++k) {
    const Transition& step = forward.transitions[k];
    const Decision expected = reference.decide({k, step.position, forward.obstacles[k], step.goal});
    EXPECT_EQ(step.controller, expected.controller) << "t = " << k;
    secondary_steps += step.controller == ControllerRole::kSecondary;
  }
  EXPECT_GT(secondary_steps, 0);
}

TEST(ClosedLoop, TheLmdpPolicyIsSeededAndTendsToTheRlControllerAsBetaGrows) {
  const FieldParameters theta{0.62, 0.98};
  const WorldOptions world = short_world(300);
  const Trajectory observed = apf_run(theta, 300, 5);
  const FittedModel warm{{theta, 50.0}, {}, {}};
  const Trajectory a = run_forward(observed, warm, world, 7),
                   b = run_forward(observed, warm, world, 7);
  const Trajectory c = run_forward(observed, warm, world, 8);
  int same = 0, differ = 0;
  for (int k = 0; k < a.size(); ++k) {
    same += a.transitions[k].heading == b.transitions[k].heading;
    differ += k < c.size() && a.transitions[k].heading != c.transitions[k].heading;
  }
  EXPECT_EQ(same, a.size());  // the same seed, the same run
  EXPECT_GT(differ, 0);       // another seed, another run
  // At a large beta the policy's mass sits on the argmin, the RL heading: the two runs agree
  // step for step for the first 100 steps at least, which the policy at beta 50 does not. (AI 1's
  // theta: with AI 2's alpha = 0.98 neighbouring headings differ by about 1e-7 in value.)
  const FieldParameters sharp{0.55, 0.72};
  const Trajectory rl = run_forward(observed, {{sharp, std::nullopt}, {}, {}}, world, 3);
  const auto agreeing_prefix = [&](const Trajectory& run) {
    int k = 0;
    while (k < run.size() && run.transitions[k].heading == rl.transitions[k].heading) ++k;
    return k;
  };
  EXPECT_GE(agreeing_prefix(run_forward(observed, {{sharp, 1e9}, {}, {}}, world, 3)), 100);
  EXPECT_LT(agreeing_prefix(run_forward(observed, {{sharp, 50.0}, {}, {}}, world, 3)), 100);
  const ClosedLoopResult result = closed_loop(observed, warm, world, 20, 1);
  EXPECT_EQ(result.seeds, 20);
}

}  // namespace
}  // namespace abcirl
