#include <cassert>

#include <abcirl/core/interrupt.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

Trajectory simulate(const WorldOptions& options, const ObstacleSet& initial, Policy& policy) {
  assert(!options.goals.empty());
  Trajectory trajectory;
  trajectory.initial_obstacles = initial;
  trajectory.transitions.reserve(static_cast<std::size_t>(options.max_transitions));
  trajectory.obstacles.reserve(static_cast<std::size_t>(options.max_transitions));

  ObstacleSet obstacles = initial;
  Vec2 position = options.robot_start;
  std::size_t goal_index = 0;
  for (int t = 0; t < options.max_transitions && goal_index < options.goals.size(); ++t) {
    throw_if_interrupted();  // a run that never reaches a goal lasts max_transitions steps
    advance_obstacles(obstacles, options.obstacles);  // step 1
    const Vec2& goal = options.goals[goal_index];
    const Decision decision = policy.decide({t, position, obstacles.positions, goal});  // 2
    const Vec2 next = position + kStepLength * heading_vector(decision.heading);        // 3
    trajectory.transitions.push_back(
        {t, position, next, decision.heading, goal, decision.controller});  // 4
    trajectory.obstacles.push_back(obstacles.positions);
    if ((next - goal).norm() < options.goal_radius) ++goal_index;  // 5
    position = next;
  }
  return trajectory;
}

RunSummary summarize(const Trajectory& trajectory, const WorldOptions& options) {
  RunSummary summary;
  summary.steps = trajectory.size();
  int primary = 0;
  for (int k = 0; k < trajectory.size(); ++k) {
    const Transition& step = trajectory.transitions[k];
    if ((step.next_position - step.goal).norm() < options.goal_radius) ++summary.goals_collected;
    if (nearest_obstacle_distance(step.position, trajectory.obstacles[k]) <
        options.collision_radius) {
      ++summary.collisions;
    }
    if (step.controller == ControllerRole::kPrimary) ++primary;
  }
  summary.primary_share = summary.steps > 0 ? static_cast<double>(primary) / summary.steps : 0.0;
  return summary;
}

}  // namespace abcirl
