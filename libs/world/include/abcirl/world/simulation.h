#pragma once

#include <vector>

#include <abcirl/world/obstacles.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The task of docs/model.md 1. Every field is a documented default of the study.
struct WorldOptions {
  ObstacleOptions obstacles;
  Vec2 robot_start{25.0, 0.0};
  std::vector<Vec2> goals{{0.0, 0.0}, {25.0, 25.0},  {-25.0, -25.0},
                          {0.0, 0.0}, {25.0, -25.0}, {-25.0, 25.0}};
  double goal_radius = 0.60;      ///< collected when |x' - G| < this, after the move
  double collision_radius = 0.5;  ///< [choice] min_j |x - o_j| < this at decision time
  int max_transitions = 2000;     ///< N
};

/// What a controller sees at decision time (docs/model.md 1, step 2).
struct DecisionContext {
  int t;
  const Vec2& position;
  const Points& obstacles;
  const Vec2& goal;
};

/// A heading and the controller that chose it.
struct Decision {
  int heading;
  ControllerRole controller;
};

/// Anything that steers the robot. Implementations may keep state across calls (the
/// switching controller does); use a fresh object per run.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual Decision decide(const DecisionContext& context) = 0;
};

/// Runs one episode in the step order of docs/model.md 1 until every goal is collected or
/// max_transitions transitions are recorded.
Trajectory simulate(const WorldOptions& options, const ObstacleSet& initial, Policy& policy);

/// Per-run behaviour (docs/model.md 5, "Also per run").
struct RunSummary {
  int steps = 0;
  int goals_collected = 0;
  int collisions = 0;        ///< decisions with an obstacle within collision_radius
  double primary_share = 0;  ///< share of transitions made by the primary controller
};

RunSummary summarize(const Trajectory& trajectory, const WorldOptions& options);

}  // namespace abcirl
