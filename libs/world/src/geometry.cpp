#include <cassert>
#include <cmath>
#include <numbers>

#include <abcirl/world/geometry.h>

namespace abcirl {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

std::array<Vec2, kHeadingCount> make_heading_table() {
  std::array<Vec2, kHeadingCount> table;
  for (int h = 1; h <= kHeadingCount; ++h) {
    const double radians = h * kRadiansPerDegree;
    table[h - 1] = Vec2(std::cos(radians), std::sin(radians));
  }
  return table;
}

}  // namespace

const std::array<Vec2, kHeadingCount>& heading_table() {
  static const std::array<Vec2, kHeadingCount> table = make_heading_table();
  return table;
}

Vec2 heading_vector(int heading_degrees) {
  const int wrapped = ((heading_degrees - 1) % kHeadingCount + kHeadingCount) % kHeadingCount;
  return heading_table()[wrapped];
}

int heading_of(const Vec2& direction) {
  assert(direction.squaredNorm() > 0.0);
  const double degrees = std::atan2(direction.y(), direction.x()) * kDegreesPerRadian;
  const int rounded = static_cast<int>(std::floor(degrees + 0.5));
  const int heading = ((rounded % kHeadingCount) + kHeadingCount) % kHeadingCount;
  return heading == 0 ? kHeadingCount : heading;
}

double angle_between_degrees(const Vec2& a, const Vec2& b) {
  // atan2 of cross and dot is accurate near 0 and 180 degrees, where acos of the cosine is not.
  const double cross = a.x() * b.y() - a.y() * b.x();
  const double dot = a.dot(b);
  return std::abs(std::atan2(cross, dot)) * kDegreesPerRadian;
}

}  // namespace abcirl
