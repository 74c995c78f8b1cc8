#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <abcirl/world/geometry.h>
#include <abcirl/world/obstacles.h>

namespace abcirl {

/// Which controller made a decision (docs/model.md 3, Experiments 2 and 3).
enum class ControllerRole : std::uint8_t { kPrimary, kSecondary };

/// "primary" or "secondary".
std::string_view to_string(ControllerRole role);

/// One recorded transition (docs/model.md 1, step 4). Obstacles live in Trajectory::obstacles.
struct Transition {
  int t = 0;
  Vec2 position;       ///< x_t
  Vec2 next_position;  ///< x'_t = x_t + 0.13 u(h_t)
  int heading = 0;     ///< h_t in 1..360
  Vec2 goal;           ///< G_t
  ControllerRole controller = ControllerRole::kPrimary;
};

/// A run: its transitions and the obstacle positions at each decision. A simulated run also
/// keeps the initial obstacle set, from which every later position follows (docs/model.md 1), so it
/// can be stored compactly; a recorded run has only the per-step positions.
struct Trajectory {
  std::vector<Transition> transitions;
  std::vector<Points> obstacles;  ///< obstacles[k]: positions O_t of transitions[k]
  std::optional<ObstacleSet> initial_obstacles;
  /// False when the recorded data does not say who was in control (docs/formats.md: no
  /// `controller` column, or `unknown`); every Transition::controller is then kPrimary and
  /// means nothing.
  bool controllers_known = true;

  int size() const { return static_cast<int>(transitions.size()); }
};

/// Positions at decision time for `steps` steps starting from `initial` (each step moves the
/// obstacles once before the decision, docs/model.md 1).
std::vector<Points> obstacle_track(const ObstacleSet& initial, int steps,
                                   const ObstacleOptions& options = {});

/// Distance from `point` to the nearest column of `obstacles` (infinity when there are none).
double nearest_obstacle_distance(const Vec2& point, const Points& obstacles);

}  // namespace abcirl
