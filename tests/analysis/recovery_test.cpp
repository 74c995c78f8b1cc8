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

TEST(Recovery, PseudoTrueValueOfARunIsTheMedianOfTheOtherRuns) {
  // Five runs; the fourth is not identified and the fifth has no estimate, so neither enters
  // any other run's target.
  const std::vector<PooledEstimate> estimates = {{0.50, 0.01, 0.01, true},
                                                 {0.56, 0.01, 0.01, true},
                                                 {0.53, 0.01, 0.01, true},
                                                 {0.90, 0.01, 0.01, false},
                                                 {kNaN, kNaN, kNaN, true}};
  const std::vector<double> targets = leave_one_out_pseudo_true(estimates);
  ASSERT_EQ(targets.size(), 5u);
  EXPECT_DOUBLE_EQ(targets[0], 0.5 * (0.56 + 0.53));  // not its own 0.50
  EXPECT_DOUBLE_EQ(targets[1], 0.5 * (0.50 + 0.53));
  EXPECT_DOUBLE_EQ(targets[2], 0.5 * (0.50 + 0.56));
  EXPECT_DOUBLE_EQ(targets[3], 0.53);  // the median of all three identified runs
  EXPECT_DOUBLE_EQ(targets[4], 0.53);
  // A single run has no other run to be judged by.
  EXPECT_TRUE(std::isnan(
      leave_one_out_pseudo_true(std::vector<PooledEstimate>{{0.5, 0.01, 0.01, true}})[0]));
}

TEST(Recovery, CoverageOfEachIntervalKindAgainstItsOwnTarget) {
  // Estimates 0.50 and 0.60 against targets 0.52 and 0.52: observed information (se 0.005)
  // covers neither, the sandwich (se 0.02) the first only, HAC (se 0.05) both; the bootstrap is
  // missing for the second; the profile interval [0.45, 0.51] misses 0.52 for the first.
  PooledEstimate first{0.50, 0.005, 0.02, true, 0.05, 0.02, 0.45, 0.51};
  PooledEstimate second{0.60, 0.005, 0.02, true, 0.05, kNaN, 0.50, 0.70};
  PooledEstimate unidentified{0.52, 0.1, 0.1, false, 0.1, 0.1, 0.0, 1.0};
  const std::vector<PooledEstimate> estimates = {first, second, unidentified};
  const std::vector<double> targets = {0.52, 0.52, 0.52};
  const auto check = [&](IntervalKind kind, int intervals, int covered) {
    const Coverage c = interval_coverage(estimates, targets, kind);
    EXPECT_EQ(c.intervals, intervals) << static_cast<int>(kind);
    EXPECT_EQ(c.covered, covered) << static_cast<int>(kind);
  };
  check(IntervalKind::kObservedInformation, 2, 0);
  check(IntervalKind::kSandwich, 2, 1);
  check(IntervalKind::kHac, 2, 2);
  check(IntervalKind::kBlockBootstrap, 1, 1);
  check(IntervalKind::kProfile, 2, 1);
  // A NaN target (no pseudo-true value) leaves the run out.
  const Coverage none =
      interval_coverage(estimates, std::vector<double>{kNaN, kNaN, kNaN}, IntervalKind::kHac);
  EXPECT_EQ(none.intervals, 0);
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
