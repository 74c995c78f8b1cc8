#include <cmath>

#include <gtest/gtest.h>

#include <abcirl/world/geometry.h>

namespace abcirl {
namespace {

TEST(Geometry, HeadingVectorFollowsTheSpecConvention) {
  // docs/model.md 1: 0 deg = +x, counter-clockwise; 360 is due +x.
  EXPECT_NEAR(heading_vector(90).x(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(heading_vector(90).y(), 1.0);
  EXPECT_DOUBLE_EQ(heading_vector(180).x(), -1.0);
  EXPECT_DOUBLE_EQ(heading_vector(360).x(), 1.0);
  EXPECT_EQ(heading_vector(0), heading_vector(360));
  EXPECT_EQ(heading_vector(361), heading_vector(1));
}

TEST(Geometry, HeadingOfRoundsToNearestDegreeAndMapsZeroTo360) {
  EXPECT_EQ(heading_of(Vec2(1.0, 0.0)), 360);
  EXPECT_EQ(heading_of(Vec2(0.0, 1.0)), 90);
  EXPECT_EQ(heading_of(Vec2(-1.0, 0.0)), 180);
  EXPECT_EQ(heading_of(Vec2(0.0, -1.0)), 270);
  EXPECT_EQ(heading_of(Vec2(std::cos(0.4 * M_PI / 180), -std::sin(0.4 * M_PI / 180))), 360);
  EXPECT_EQ(heading_of(Vec2(std::cos(0.6 * M_PI / 180), -std::sin(0.6 * M_PI / 180))), 359);
  for (int h = 1; h <= kHeadingCount; ++h) EXPECT_EQ(heading_of(heading_vector(h)), h);
}

TEST(Geometry, AngleBetweenIsZeroForSameAnd180ForOpposite) {
  const Vec2 step = heading_vector(37);
  EXPECT_DOUBLE_EQ(angle_between_degrees(step, step), 0.0);
  EXPECT_NEAR(angle_between_degrees(step, -step), 180.0, 1e-12);
  EXPECT_NEAR(angle_between_degrees(heading_vector(10), heading_vector(350)), 20.0, 1e-12);
}

}  // namespace
}  // namespace abcirl
