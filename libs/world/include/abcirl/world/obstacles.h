#pragma once

#include <cstdint>
#include <vector>

#include <abcirl/world/geometry.h>

namespace abcirl {

/// Obstacle positions and their fixed headings (docs/model.md 1).
struct ObstacleSet {
  Points positions;           ///< 2 x n
  std::vector<int> headings;  ///< n headings in 1..360, fixed for the whole run

  int size() const { return static_cast<int>(headings.size()); }
};

/// Parameters of obstacle generation and motion (docs/model.md 1).
struct ObstacleOptions {
  int count = 120;                 ///< obstacles per set
  double start_half_width = 20.0;  ///< start positions ~ U(-w, w) in x and y
  double speed = kStepLength;      ///< distance per step
  double wrap_radius = 50.0;       ///< [choice] wrap when |o| > this and moving outward
};

/// Obstacle set `seed` exactly as docs/model.md 1 draws it: std::mt19937_64 seeded with `seed`;
/// for each obstacle x, then y, then h; u = (draw >> 11) * 2^-53; x = -w + 2wu;
/// h = 1 + floor(360u). Portable: no std::uniform_*_distribution.
ObstacleSet generate_obstacle_set(std::uint64_t seed, const ObstacleOptions& options = {});

/// Step 1 of docs/model.md 1: every obstacle moves by speed * u(h), then wraps to -o when it is
/// farther than wrap_radius from the origin and moving outward (o . u(h) > 0).
void advance_obstacles(ObstacleSet& obstacles, const ObstacleOptions& options = {});

}  // namespace abcirl
