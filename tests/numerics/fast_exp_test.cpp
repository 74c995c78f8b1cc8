#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <gtest/gtest.h>

#include <abcirl/numerics/fast_exp.h>

namespace abcirl {
namespace {

// Distance in units in the last place between two positive finite doubles: the number of
// doubles between them (their bit patterns are ordered like their values).
std::int64_t ulps_apart(double a, double b) {
  return std::llabs(std::bit_cast<std::int64_t>(a) - std::bit_cast<std::int64_t>(b));
}

// `count` evenly spaced arguments over [low, high], both ends included.
template <typename Check>
void sweep(double low, double high, int count, Check check) {
  for (int i = 0; i < count; ++i) check(low + (high - low) * i / (count - 1));
}

// fast_exp.h promises fast_exp within 2 ulp of std::exp on [kFastExpFloor, 0] (1 ulp with
// FMA): checked on a dense sweep of the whole domain, which crosses every 2^n of the range
// reduction many times.
TEST(FastExp, WithinTwoUlpOfStdExpOnItsDomain) {
  std::int64_t worst = 0;
  sweep(fast_math::kFastExpFloor, 0.0, 1'000'003, [&](double x) {
    const double fast = fast_math::fast_exp(x);
    const std::int64_t apart = ulps_apart(fast, std::exp(x));
    worst = std::max(worst, apart);
    ASSERT_LE(apart, 2) << "x = " << x << ": " << fast << " against " << std::exp(x);
  });
  RecordProperty("worst_ulps", static_cast<int>(worst));
}

TEST(FastExp, ExactAtZeroAndNormalAtTheFloor) {
  EXPECT_EQ(fast_math::fast_exp(0.0), 1.0);
  EXPECT_EQ(fast_math::fast_exp(-0.0), 1.0);
  const double floor = fast_math::fast_exp(fast_math::kFastExpFloor);
  EXPECT_TRUE(std::isnormal(floor));
  EXPECT_LE(ulps_apart(floor, std::exp(fast_math::kFastExpFloor)), 2);
}

// fast_exp2 within 1 ulp of the exact 2^y on [kFastExp2Floor, 0]; long double's exp2 (64-bit
// mantissa) stands in for the exact value, rounded to the nearest double.
TEST(FastExp2, WithinOneUlpOfTheExactPowerOnItsDomain) {
  sweep(fast_math::kFastExp2Floor, 0.0, 1'000'003, [&](double y) {
    const double fast = fast_math::fast_exp2(y);
    const auto exact = static_cast<double>(std::exp2(static_cast<long double>(y)));
    ASSERT_LE(ulps_apart(fast, exact), 1) << "y = " << y << ": " << fast << " against " << exact;
  });
}

TEST(FastExp2, ExactAtIntegersAndNormalAtTheFloor) {
  for (int n = 0; n >= -1020; --n) {
    ASSERT_EQ(fast_math::fast_exp2(n), std::ldexp(1.0, n)) << "2^" << n;
  }
  EXPECT_TRUE(std::isnormal(fast_math::fast_exp2(fast_math::kFastExp2Floor)));
}

std::int32_t ulps_apart(float a, float b) {
  return std::abs(std::bit_cast<std::int32_t>(a) - std::bit_cast<std::int32_t>(b));
}

// fast_expf within 2 ulp of the correctly rounded single-precision exp on [kFastExpfFloor, 0]:
// double's exp rounded to float stands in for it.
TEST(FastExpf, WithinTwoUlpOfTheRoundedExpOnItsDomain) {
  std::int32_t worst = 0;
  sweep(fast_math::kFastExpfFloor, 0.0, 1'000'003, [&](double x) {
    const auto argument = static_cast<float>(x);
    const float fast = fast_math::fast_expf(argument);
    const auto exact = static_cast<float>(std::exp(static_cast<double>(argument)));
    worst = std::max(worst, ulps_apart(fast, exact));
    ASSERT_LE(ulps_apart(fast, exact), 2)
        << "x = " << argument << ": " << fast << " against " << exact;
  });
  RecordProperty("worst_ulps", static_cast<int>(worst));
  EXPECT_EQ(fast_math::fast_expf(0.0f), 1.0f);
  EXPECT_EQ(fast_math::fast_expf(-0.0f), 1.0f);
  EXPECT_TRUE(std::isnormal(fast_math::fast_expf(fast_math::kFastExpfFloor)));
}

}  // namespace
}  // namespace abcirl
