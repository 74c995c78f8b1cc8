#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

using abcirl::testing::near;

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median(std::vector<double>{3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{-7.0}), -7.0);
  EXPECT_EQ(median_or_none(std::vector<double>{4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_FALSE(median_or_none(std::vector<double>{}).has_value());
}

TEST(Statistics, QuartilesInterpolateLinearly) {
  // R type 7: h = (n - 1) p; for 1..4, Q1 at h = 0.75 and Q3 at h = 2.25.
  const std::vector<double> values = {4.0, 2.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(quantile(values, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(values, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(values, 1.0), 4.0);
  // Ten runs, as in the study: Q1 at h = 2.25, Q3 at h = 6.75.
  const std::vector<double> ten = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(quantile(ten, 0.25), 3.25);
  EXPECT_DOUBLE_EQ(quantile(ten, 0.75), 7.75);
}

TEST(Statistics, SummaryHoldsCountQuartilesAndRange) {
  const auto summary = summarize(std::vector<double>{5.0, 1.0, 3.0, 2.0, 4.0});
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->count, 5);
  EXPECT_DOUBLE_EQ(summary->median, 3.0);
  EXPECT_DOUBLE_EQ(summary->lower_quartile, 2.0);
  EXPECT_DOUBLE_EQ(summary->upper_quartile, 4.0);
  EXPECT_DOUBLE_EQ(summary->mean, 3.0);
  EXPECT_DOUBLE_EQ(summary->minimum, 1.0);
  EXPECT_DOUBLE_EQ(summary->maximum, 5.0);
  EXPECT_FALSE(summarize(std::vector<double>{}).has_value());
}

TEST(Statistics, EmptySampleOrBadProbabilityThrows) {
  EXPECT_THROW(median(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(mean(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(quantile(std::vector<double>{1.0}, 1.5), std::invalid_argument);
}

TEST(Statistics, PearsonMatchesHandComputedValue) {
  // x mean 3, y mean 4: Sxy = 6, Sxx = 10, Syy = 6, so r = 6 / sqrt(60).
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const std::vector<double> y = {2, 4, 5, 4, 5};
  const auto r = pearson_correlation(x, y);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(near(*r, 0.7745966692414834, 1e-15));
  const auto negative = pearson_correlation(x, std::vector<double>{10, 8, 6, 4, 2});
  ASSERT_TRUE(negative.has_value());
  EXPECT_DOUBLE_EQ(*negative, -1.0);
}

TEST(Statistics, PearsonDoesNotExistWithoutSpreadOrPairs) {
  // Experiment 1: every run at a primary share of 1.
  EXPECT_FALSE(
      pearson_correlation(std::vector<double>{1, 1, 1, 1}, std::vector<double>{0.2, 0.5, 0.7, 0.9})
          .has_value());
  EXPECT_FALSE(
      pearson_correlation(std::vector<double>{1, 2}, std::vector<double>{3, 4}).has_value());
  EXPECT_THROW(pearson_correlation(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}),
               std::invalid_argument);
}

TEST(Statistics, CountAboveIsStrict) {
  EXPECT_EQ(count_above(std::vector<double>{-1.0, 0.0, 0.5, 0.51, 2.0}, 0.5), 2);
  EXPECT_EQ(count_above(std::vector<double>{}, 0.0), 0);
}

}  // namespace
}  // namespace abcirl
