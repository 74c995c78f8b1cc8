#include <cmath>
#include <random>

#include <abcirl/world/obstacles.h>

namespace abcirl {
namespace {

// docs/model.md 1: the top 53 bits of one 64-bit draw, scaled into [0, 1).
double uniform_unit(std::mt19937_64& generator) {
  constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
  return static_cast<double>(generator() >> 11) * kTwoToMinus53;
}

}  // namespace

ObstacleSet generate_obstacle_set(std::uint64_t seed, const ObstacleOptions& options) {
  std::mt19937_64 generator(seed);
  ObstacleSet set;
  set.positions.resize(2, options.count);
  set.headings.resize(static_cast<std::size_t>(options.count));
  const double w = options.start_half_width;
  for (int j = 0; j < options.count; ++j) {
    set.positions(0, j) = -w + 2.0 * w * uniform_unit(generator);
    set.positions(1, j) = -w + 2.0 * w * uniform_unit(generator);
    set.headings[j] = 1 + static_cast<int>(std::floor(kHeadingCount * uniform_unit(generator)));
  }
  return set;
}

void advance_obstacles(ObstacleSet& obstacles, const ObstacleOptions& options) {
  const double wrap_squared = options.wrap_radius * options.wrap_radius;
  for (int j = 0; j < obstacles.size(); ++j) {
    const Vec2 direction = heading_vector(obstacles.headings[j]);
    auto position = obstacles.positions.col(j);
    position += options.speed * direction;
    if (position.squaredNorm() > wrap_squared && position.dot(direction) > 0.0) {
      position = -position;
    }
  }
}

}  // namespace abcirl
