#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/evaluation/metrics.h>

namespace abcirl {
namespace {

TEST(Metrics, RSquaredIsOneForAPerfectPredictor) {
  const std::vector<Vec2> observed = {heading_vector(10), heading_vector(80), heading_vector(200)};
  EXPECT_DOUBLE_EQ(r_squared(observed, observed).value, 1.0);
}

TEST(Metrics, RSquaredMatchesAHandComputedCase) {
  // y = (1,0), (0,1), (-1,0); ybar = (0, 1/3); SS_tot = (1 + 1/9) + (4/9) + (1 + 1/9) = 8/3.
  // yhat = (1,0), (0,0), (0,0); SS_res = 0 + 1 + 1 = 2; R2 = 1 - 2 / (8/3) = 0.25.
  const std::vector<Vec2> observed = {{1, 0}, {0, 1}, {-1, 0}};
  const std::vector<Vec2> predicted = {{1, 0}, {0, 0}, {0, 0}};
  EXPECT_TRUE(testing::near(r_squared(observed, predicted).value, 0.25, 1e-15));
  // Predicting the mean everywhere gives 0; anything worse is negative (report section 2.4).
  const std::vector<Vec2> mean(3, Vec2(0.0, 1.0 / 3.0));
  EXPECT_TRUE(testing::near(r_squared(observed, mean).value, 0.0, 1e-15));
  const std::vector<Vec2> opposite = {{-1, 0}, {0, -1}, {1, 0}};
  EXPECT_LT(r_squared(observed, opposite).value, 0.0);
}

TEST(Metrics, RSquaredIsMissingWithAReasonWhenUndefined) {
  const std::vector<Vec2> one = {{1, 0}};
  const Measured few = r_squared(one, one);
  EXPECT_FALSE(few.exists());
  EXPECT_TRUE(std::isnan(few.value));
  EXPECT_EQ(few.note, "fewer than 2 steps");
  const std::vector<Vec2> same = {{1, 0}, {1, 0}, {1, 0}};
  EXPECT_EQ(r_squared(same, same).note, "observations have zero spread");
  // The same heading from different positions: equal up to rounding, still no spread.
  std::vector<Vec2> rounded;
  for (const double x : {8.2179784691155113, -3.1, 25.000000000000004}) {
    rounded.push_back((Vec2(x, 1.0) + kStepLength * heading_vector(243)) - Vec2(x, 1.0));
  }
  ASSERT_NE(rounded[0], rounded[1]);
  EXPECT_EQ(r_squared(rounded, same).note, "observations have zero spread");
  EXPECT_FALSE(r_squared({}, {}).exists());
}

TEST(Metrics, EntropyOfAUniformPosteriorIsLog2OfTheCells) {
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(140, -std::log(140.0));
  EXPECT_TRUE(testing::near(entropy_bits(uniform), std::log2(140.0), 1e-12));
  EXPECT_TRUE(testing::near(std::log2(140.0), 7.129, 5e-4));  // the report's maximum
  Eigen::VectorXd point = Eigen::VectorXd::Constant(140, -std::numeric_limits<double>::infinity());
  point(3) = 0.0;
  EXPECT_EQ(entropy_bits(point), 0.0);  // 0 log 0 = 0
  Eigen::VectorXd two = Eigen::VectorXd::Constant(4, -std::numeric_limits<double>::infinity());
  two(0) = two(1) = std::log(0.5);
  EXPECT_TRUE(testing::near(entropy_bits(two), 1.0, 1e-15));
}

TEST(Metrics, EpsilonIsZeroForTheObservedStepAnd180ForItsOpposite) {
  EXPECT_EQ(epsilon_degrees(243, 243), 0);
  EXPECT_EQ(epsilon_degrees(63, 243), 180);
  EXPECT_EQ(epsilon_degrees(359, 2), 3);
  EXPECT_EQ(epsilon_degrees(2, 359), 3);
  EXPECT_EQ(epsilon_degrees(360, 180), 180);
  for (int h = 1; h <= 360; ++h) {
    EXPECT_TRUE(testing::near(angle_between_degrees(heading_vector(h), heading_vector(100)),
                              epsilon_degrees(h, 100), 1e-9));
  }
}

TEST(Metrics, EpsilonDistributionAndPredictiveModeAggregateByHeading) {
  Eigen::VectorXd probability(4);
  probability << 0.1, 0.2, 0.3, 0.4;
  const std::vector<int> headings = {10, 20, 20, 190};
  const EpsilonDistribution distribution = epsilon_distribution(probability, headings, 10);
  EXPECT_DOUBLE_EQ(distribution[0], 0.1);
  EXPECT_DOUBLE_EQ(distribution[10], 0.5);
  EXPECT_DOUBLE_EQ(distribution[180], 0.4);
  EXPECT_EQ(predictive_mode(probability, headings), 20);  // 0.5 on heading 20 beats 0.4
  const std::vector<int> tied = {30, 30, 5, 5};
  Eigen::VectorXd even(4);
  even << 0.25, 0.25, 0.25, 0.25;
  EXPECT_EQ(predictive_mode(even, tied), 5);  // ties: the smallest heading
}

}  // namespace
}  // namespace abcirl
