#include <gtest/gtest.h>

#include <abcirl/analysis/pooled_distributions.h>

namespace abcirl {
namespace {

TEST(PooledDistributions, EpsilonSummaries) {
  std::vector<double> p(181, 0.0);
  p[0] = 0.5;
  p[2] = 0.25;
  p[180] = 0.25;
  const EpsilonSummary summary = summarize_epsilon(p);
  EXPECT_DOUBLE_EQ(summary.p0, 0.5);
  EXPECT_DOUBLE_EQ(summary.p_le2, 0.75);
  EXPECT_DOUBLE_EQ(summary.p_gt90, 0.25);
  EXPECT_DOUBLE_EQ(summary.mean, 0.5 + 45.0);
}

TEST(PooledDistributions, EpsilonIsTheMeanOverStepsSoRunsWeighByTheirSteps) {
  EpsilonRecord one_step, three_steps;
  one_step.n_steps = 1;
  one_step.probability = {1.0, 0.0};
  three_steps.n_steps = 3;
  three_steps.probability = {0.0, 1.0};
  const std::vector<double> pooled = pooled_epsilon({&one_step, &three_steps});
  ASSERT_EQ(pooled.size(), 2u);
  EXPECT_DOUBLE_EQ(pooled[0], 0.25);
  EXPECT_DOUBLE_EQ(pooled[1], 0.75);
  EXPECT_TRUE(pooled_epsilon({}).empty());
}

TEST(PooledDistributions, EntropySharesCountStepsOfEveryRun) {
  EntropyRecord first, second;
  first.n_steps = 4;
  first.histogram = {1, 3, 0};  // two bins below 0.2 bit
  first.near_max_share = 0.5;
  second.n_steps = 4;
  second.histogram = {0, 0, 4};
  second.near_max_share = 0.0;
  const std::vector<double> histogram = pooled_entropy_histogram({&first, &second});
  EXPECT_EQ(histogram, (std::vector<double>{1.0 / 8, 3.0 / 8, 4.0 / 8}));
  EXPECT_DOUBLE_EQ(share_of_steps_below({&first, &second}, 0.1), 1.0 / 8);
  EXPECT_DOUBLE_EQ(share_of_steps_below({&first, &second}, 0.2), 4.0 / 8);
  EXPECT_DOUBLE_EQ(pooled_near_max_share({&first, &second}), 0.25);
  EXPECT_DOUBLE_EQ(share_of_steps_below({}, 0.2), 0.0);
}

}  // namespace
}  // namespace abcirl
