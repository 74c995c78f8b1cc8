#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/csv.h>
#include <abcirl/world/obstacles.h>

namespace abcirl {
namespace {

TEST(Obstacles, SetOneReproducesTheFixtureExactly) {
  const ObstacleSet set = generate_obstacle_set(1);
  const CsvTable fixture = CsvTable::read(testing::data_path("fixtures/obstacle-set-1.csv"));
  ASSERT_EQ(fixture.rows().size(), 120u);
  ASSERT_EQ(set.size(), 120);
  for (const CsvRow& row : fixture.rows()) {
    const auto j = static_cast<int>(row.integer(0));
    EXPECT_EQ(set.positions(0, j), row.number(1)) << "obstacle " << j;
    EXPECT_EQ(set.positions(1, j), row.number(2)) << "obstacle " << j;
    EXPECT_EQ(set.headings[j], row.integer(3)) << "obstacle " << j;
  }
}

TEST(Obstacles, DrawsStayInRange) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const ObstacleSet set = generate_obstacle_set(seed);
    EXPECT_LE(set.positions.cwiseAbs().maxCoeff(), 20.0);
    for (const int h : set.headings) {
      EXPECT_GE(h, 1);
      EXPECT_LE(h, 360);
    }
  }
  EXPECT_NE(generate_obstacle_set(1).positions, generate_obstacle_set(2).positions);
}

TEST(Obstacles, WrapsOnlyWhenOutsideAndMovingOutward) {
  ObstacleSet set;
  set.positions.resize(2, 3);
  set.positions.col(0) = Vec2(49.9, 0.0);  // moves out past 50 heading +x: wraps
  set.positions.col(1) = Vec2(50.5, 0.0);  // beyond 50 but heading inward: no wrap
  set.positions.col(2) = Vec2(49.0, 0.0);  // stays inside
  set.headings = {360, 180, 360};
  advance_obstacles(set);
  EXPECT_NEAR(set.positions(0, 0), -(49.9 + 0.13), 1e-12);
  EXPECT_NEAR(set.positions(0, 1), 50.5 - 0.13, 1e-12);
  EXPECT_NEAR(set.positions(0, 2), 49.13, 1e-12);
  EXPECT_EQ(set.headings, (std::vector<int>{360, 180, 360}));  // headings never change
}

}  // namespace
}  // namespace abcirl
