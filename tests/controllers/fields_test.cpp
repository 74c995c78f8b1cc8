#include <cmath>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/controllers/fields.h>
#include <abcirl/world/obstacles.h>

namespace abcirl {
namespace {

// Central differences of a scalar field, for checking analytic gradients.
template <typename Field>
Vec2 numerical_gradient(const Field& field, const Vec2& point, double step = 1e-6) {
  const Vec2 dx(step, 0.0);
  const Vec2 dy(0.0, step);
  return Vec2((field(point + dx) - field(point - dx)) / (2 * step),
              (field(point + dy) - field(point - dy)) / (2 * step));
}

Points nearby_obstacles() {
  Points obstacles(2, 4);
  obstacles << 0.3, -0.5, 1.2, 0.1,  //
      0.4, 0.2, -0.7, -1.1;
  return obstacles;
}

TEST(Fields, RepulsiveFieldIsASumOfGaussianDensities) {
  Points one(2, 1);
  one << 1.0, 2.0;
  const double sigma = 0.62;
  EXPECT_TRUE(testing::near(repulsive_field(Vec2(1.0, 2.0), one, sigma),
                            1.0 / std::sqrt(2 * M_PI * sigma * sigma), 1e-15));
  EXPECT_TRUE(testing::near(repulsive_field(Vec2(1.0 + sigma, 2.0), one, sigma),
                            std::exp(-0.5) / std::sqrt(2 * M_PI * sigma * sigma), 1e-15));
}

TEST(Fields, GradientsMatchFiniteDifferences) {
  const Points obstacles = nearby_obstacles();
  const Vec2 goal(2.0, -1.0);
  for (const double sigma : {0.05, 0.3, 0.55, 1.4}) {
    for (const Vec2& point : {Vec2(0.0, 0.0), Vec2(0.25, 0.45), Vec2(-1.0, 0.7)}) {
      const auto repulsive = [&](const Vec2& p) { return repulsive_field(p, obstacles, sigma); };
      const Vec2 numeric = numerical_gradient(repulsive, point, sigma * 1e-5);
      const Vec2 analytic = repulsive_gradient(point, obstacles, sigma);
      EXPECT_TRUE(testing::points_near(analytic, numeric, 1e-6 * (1 + numeric.norm())))
          << "sigma " << sigma;
      const FieldParameters parameters{sigma, 0.72};
      const auto v = [&](const Vec2& p) { return value(p, obstacles, goal, parameters); };
      EXPECT_TRUE(testing::points_near(value_gradient(point, obstacles, goal, parameters),
                                       numerical_gradient(v, point, sigma * 1e-5),
                                       1e-6 * (1 + numeric.norm())));
    }
  }
  const auto g = [&](const Vec2& p) { return attractive_field(p, goal); };
  EXPECT_TRUE(testing::points_near(attractive_gradient(Vec2(0.3, 0.9), goal),
                                   numerical_gradient(g, Vec2(0.3, 0.9)), 1e-8));
  EXPECT_EQ(attractive_gradient(goal, goal), Vec2::Zero());
}

}  // namespace
}  // namespace abcirl
