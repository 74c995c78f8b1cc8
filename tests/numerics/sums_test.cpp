#include <array>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <abcirl/numerics/lane_sum.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(LogSumExp, MatchesTheDirectSumWhereThatIsSafe) {
  Eigen::VectorXd values(4);
  values << -1.5, 0.25, 2.0, -30.0;
  const double direct = std::log(values.array().exp().sum());
  EXPECT_NEAR(log_sum_exp(values), direct, 1e-15 * std::abs(direct));
}

// Shifted by the maximum, so values far outside exp's range (a sharp kernel's log weights)
// neither overflow nor underflow: log(e^(a) + e^(a - ln 3)) = a + log(4 / 3).
TEST(LogSumExp, StableForHugeMagnitudes) {
  for (const double a : {-1e300, -800.0, 800.0, 1e6}) {
    Eigen::VectorXd values(2);
    values << a, a - std::log(3.0);
    const double expected = a + std::log(4.0 / 3.0);
    EXPECT_NEAR(log_sum_exp(values), expected, 4e-16 * std::max(1.0, std::abs(a))) << a;
  }
}

TEST(LogSumExp, EmptyAndInfiniteInputs) {
  EXPECT_EQ(log_sum_exp(Eigen::VectorXd()), -kInfinity);
  EXPECT_EQ(log_sum_exp(Eigen::VectorXd::Constant(3, -kInfinity)), -kInfinity);
  Eigen::VectorXd with_infinity(2);
  with_infinity << 1.0, kInfinity;
  EXPECT_EQ(log_sum_exp(with_infinity), kInfinity);
  Eigen::VectorXd some_impossible(2);
  some_impossible << -kInfinity, 0.5;
  EXPECT_EQ(log_sum_exp(some_impossible), 0.5);
}

TEST(NormaliseLogWeights, ExpSumsToOneAndDifferencesStay) {
  Eigen::VectorXd log_weights(5);
  log_weights << 1e4, 1e4 - 1.0, 1e4 - 2.5, -kInfinity, 1e4 - 40.0;
  const Eigen::VectorXd before = log_weights;
  normalise_log_weights(log_weights);
  EXPECT_NEAR(log_weights.array().exp().sum(), 1.0, 1e-15);
  EXPECT_NEAR(log_sum_exp(log_weights), 0.0, 1e-15);
  EXPECT_EQ(log_weights(3), -kInfinity);
  for (const int i : {1, 2, 4}) {
    EXPECT_NEAR(log_weights(i) - log_weights(0), before(i) - before(0), 1e-12) << i;
  }
}

TEST(NormaliseLogWeights, LeavesEmptyAndAllImpossibleWeightsAlone) {
  Eigen::VectorXd empty;
  normalise_log_weights(empty);
  EXPECT_EQ(empty.size(), 0);
  Eigen::VectorXd impossible = Eigen::VectorXd::Constant(3, -kInfinity);
  normalise_log_weights(impossible);
  EXPECT_TRUE((impossible.array() == -kInfinity).all());
}

// Lane partials are added first to last, so the result is that order's rounding, not another:
// 1e16 + 1 rounds back to 1e16 (ties to even), so the 1 in lane 1 is lost and the one in lane
// 3 survives after the cancellation.
TEST(LaneSum, AddsLanesInIndexOrder) {
  const std::array<double, 4> partial = {1e16, 1.0, -1e16, 1.0};
  EXPECT_EQ(lane_sum(partial), 1.0);
  const std::array<double, 4> reordered = {1e16, -1e16, 1.0, 1.0};
  EXPECT_EQ(lane_sum(reordered), 2.0);
  EXPECT_EQ(lane_sum(std::array<double, 8>{}), 0.0);
}

}  // namespace
}  // namespace abcirl
