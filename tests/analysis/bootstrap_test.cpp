#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/analysis/bootstrap.h>

namespace abcirl {
namespace {

TEST(PairedMedianDifference, ConstantShiftHasAZeroWidthInterval) {
  const std::vector<double> b = {0.1, 0.5, -0.3, 2.0, 0.7};
  std::vector<double> a = b;
  for (double& value : a) value += 0.25;
  const PairedDifference difference = paired_median_difference(a, b);
  EXPECT_EQ(difference.pairs, 5);
  EXPECT_NEAR(difference.median_difference, 0.25, 1e-15);
  EXPECT_NEAR(difference.low, 0.25, 1e-15);
  EXPECT_NEAR(difference.high, 0.25, 1e-15);
  EXPECT_THROW(paired_median_difference(a, std::vector<double>{1.0}), std::invalid_argument);
}

TEST(PairedMedianDifference, IntervalCoversTheShiftAtRoughlyTheNominalRate) {
  // 200 samples of 30 pairs whose differences are N(1, 1) (Box-Muller on the portable
  // uniform): a 95% interval should cover the true median 1 in about 95% of them; the
  // percentile bootstrap of a median of 30 is a little liberal, so accept 85%..99%.
  std::mt19937_64 generator(7);
  const auto uniform = [&] { return (static_cast<double>(generator() >> 11) + 0.5) * 0x1.0p-53; };
  int covered = 0;
  const int samples = 200;
  for (int s = 0; s < samples; ++s) {
    std::vector<double> a(30), b(30, 0.0);
    for (double& value : a) {
      value = 1.0 + std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform());
    }
    const PairedDifference difference = paired_median_difference(a, b, 11, 500);
    EXPECT_LE(difference.low, difference.median_difference);
    EXPECT_GE(difference.high, difference.median_difference);
    if (difference.low <= 1.0 && 1.0 <= difference.high) ++covered;
  }
  EXPECT_GE(covered, 170);
  EXPECT_LE(covered, 198);
}

TEST(PairedMedianDifference, SameSeedSameInterval) {
  const std::vector<double> a = {1, 4, 2, 8, 5, 7}, b = {2, 1, 2, 3, 3, 1};
  const PairedDifference first = paired_median_difference(a, b, 3);
  const PairedDifference second = paired_median_difference(a, b, 3);
  EXPECT_EQ(first.low, second.low);
  EXPECT_EQ(first.high, second.high);
}

}  // namespace
}  // namespace abcirl
