#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/analysis/recovery.h>

namespace abcirl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Recovery, CountsCoverageSpreadAndNotIdentifiedRuns) {
  // Truth 0.5. Errors 0.01, -0.03, 0.05, 0.2 (not identified), NaN (no estimate).
  const std::vector<PooledEstimate> estimates = {{0.51, 0.01, 0.02, true},
                                                 {0.47, 0.01, 0.02, true},
                                                 {0.55, kNaN, 0.03, true},
                                                 {0.70, 0.01, 0.01, false},
                                                 {kNaN, kNaN, kNaN, true}};
  const RecoverySummary summary = summarize_recovery(estimates, 0.5);
  EXPECT_EQ(summary.runs, 3);
  EXPECT_EQ(summary.not_identified, 1);
  EXPECT_DOUBLE_EQ(summary.median, 0.51);
  // Sample sd of 0.51, 0.47, 0.55: mean 0.51, squares 0 + 0.0016 + 0.0016.
  EXPECT_NEAR(summary.spread, std::sqrt(0.0032 / 2.0), 1e-15);
  EXPECT_EQ(summary.wald_intervals, 2);
  EXPECT_EQ(summary.wald_covered, 1);  // 0.01 <= 1.96 * 0.01; 0.03 > 0.0196
  EXPECT_EQ(summary.robust_intervals, 3);
  EXPECT_EQ(summary.robust_covered, 3);  // 0.01, 0.03 <= 0.0392; 0.05 <= 0.0588
  EXPECT_DOUBLE_EQ(summary.median_se, 0.01);
  EXPECT_DOUBLE_EQ(summary.median_robust_se, 0.02);
}

TEST(Recovery, EmptyGroupsHaveNoMedianOrSpread) {
  const RecoverySummary summary = summarize_recovery({}, 0.5);
  EXPECT_EQ(summary.runs, 0);
  EXPECT_TRUE(std::isnan(summary.median) && std::isnan(summary.spread));
  EXPECT_TRUE(std::isnan(summary.median_se));
}

TEST(Recovery, DistanceToTheNearestGridValue) {
  const std::vector<double> alphas = {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95};
  EXPECT_NEAR(distance_to_grid(0.98, alphas), 0.03, 1e-12);  // AI 2: beyond the last alpha
  EXPECT_NEAR(distance_to_grid(0.72, alphas), 0.03, 1e-12);
  EXPECT_EQ(distance_to_grid(0.75, alphas), 0.0);
  EXPECT_TRUE(std::isnan(distance_to_grid(0.5, {})));
}

}  // namespace
}  // namespace abcirl
