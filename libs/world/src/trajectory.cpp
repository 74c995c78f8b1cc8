#include <cmath>
#include <limits>

#include <abcirl/world/trajectory.h>

namespace abcirl {

std::string_view to_string(ControllerRole role) {
  return role == ControllerRole::kPrimary ? "primary" : "secondary";
}

std::vector<Points> obstacle_track(const ObstacleSet& initial, int steps,
                                   const ObstacleOptions& options) {
  std::vector<Points> track;
  track.reserve(static_cast<std::size_t>(steps));
  ObstacleSet moving = initial;
  for (int t = 0; t < steps; ++t) {
    advance_obstacles(moving, options);
    track.push_back(moving.positions);
  }
  return track;
}

double nearest_obstacle_distance(const Vec2& point, const Points& obstacles) {
  if (obstacles.cols() == 0) return std::numeric_limits<double>::infinity();
  return std::sqrt((obstacles.colwise() - point).colwise().squaredNorm().minCoeff());
}

}  // namespace abcirl
