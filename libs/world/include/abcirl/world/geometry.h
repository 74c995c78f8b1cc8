#pragma once

#include <array>

#include <Eigen/Core>

namespace abcirl {

using Vec2 = Eigen::Vector2d;

/// Obstacles (or any point set) as a 2 x n matrix, one column per point.
using Points = Eigen::Matrix2Xd;

/// Distance covered by the robot and by every obstacle in one step (docs/model.md 1).
inline constexpr double kStepLength = 0.13;

/// Number of integer headings, 1..360 (docs/model.md 1).
inline constexpr int kHeadingCount = 360;

/// Unit vector u(h) = (cos h deg, sin h deg): 0 deg = +x, counter-clockwise (docs/model.md 1). Any
/// real h is accepted; integer headings come from a table so every caller gets the same bits.
Vec2 heading_vector(int heading_degrees);

/// The 360 unit vectors u(1) .. u(360); element k is u(k + 1).
const std::array<Vec2, kHeadingCount>& heading_table();

/// Heading of a direction vector, rounded to the nearest integer degree (floor(a + 0.5)) and
/// mapped into 1..360 with 0 -> 360 (docs/model.md 3). `direction` must be non-zero.
int heading_of(const Vec2& direction);

/// Angle in degrees, in [0, 180], between two non-zero vectors (docs/model.md 5, epsilon).
double angle_between_degrees(const Vec2& a, const Vec2& b);

}  // namespace abcirl
