#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include <abcirl/core/random.h>
#include <abcirl/likelihood/long_run_covariance.h>

namespace abcirl {
namespace {

// Three AR(1) score series s_t = phi s_{t-1} + scale e_t (e_t standard normal, fixed seed), of
// very different scales, whose long-run variance Var(sum_t s_t) / n tends to
// scale^2 / (1 - phi)^2, while each step's variance is scale^2 / (1 - phi^2).
struct Series {
  double phi;
  double scale;
};
constexpr Series kSeries[3] = {{0.8, 1.0}, {0.5, 100.0}, {0.0, 0.01}};

Eigen::MatrixXd ar1_scores(int n, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  Eigen::MatrixXd scores(3, n);
  for (int i = 0; i < 3; ++i) {
    const Series& series = kSeries[i];
    // Started from the stationary distribution.
    double value =
        series.scale / std::sqrt(1.0 - series.phi * series.phi) * portable_normal(generator);
    for (int t = 0; t < n; ++t) {
      scores(i, t) = value;
      value = series.phi * value + series.scale * portable_normal(generator);
    }
  }
  return scores;
}

// The HAC variance of the sum is within 10% of the true long-run variance for every component;
// the independence sandwich (bandwidth 0) is not for the dependent ones (phi 0.8: 11% of it;
// phi 0.5: a third).
TEST(LongRunCovariance, NeweyWestFindsTheLongRunVarianceOfAnAr1Score) {
  constexpr int kSteps = 200000;
  const Eigen::MatrixXd scores = ar1_scores(kSteps, 20261222);
  const double bandwidth = bartlett_bandwidth(scores);
  const Eigen::MatrixXd hac = newey_west_covariance(scores, bandwidth);
  const Eigen::MatrixXd independent = newey_west_covariance(scores, 0.0);
  EXPECT_TRUE(independent.isApprox(scores * scores.transpose()));
  for (int i = 0; i < 3; ++i) {
    const Series& series = kSeries[i];
    const double truth = kSteps * series.scale * series.scale / std::pow(1.0 - series.phi, 2);
    const double ratio = hac(i, i) / truth;
    const double independent_ratio = independent(i, i) / truth;
    std::cout << "[ measured ] phi " << series.phi << ": bandwidth " << bandwidth
              << ", HAC / true long-run variance " << ratio << ", independence sandwich / true "
              << independent_ratio << "\n";
    EXPECT_NEAR(ratio, 1.0, 0.10) << "phi " << series.phi;
    if (series.phi > 0.0) {
      EXPECT_LT(independent_ratio, 0.9) << "phi " << series.phi;
    }
  }
  // Andrews' bandwidth grows as n^(1/3) and stays within the series.
  EXPECT_GT(bandwidth, 10.0);
  const double shorter = bartlett_bandwidth(scores.leftCols(kSteps / 8));
  EXPECT_NEAR(bandwidth / shorter, 2.0, 0.3);
  EXPECT_EQ(bartlett_bandwidth(scores.leftCols(2)), 0.0);
}

// The moving-block bootstrap of the scores estimates the same long-run variance (its own
// sampling error with 1000 replicates is about 4.5%), and is reproducible from its seed.
TEST(LongRunCovariance, BlockBootstrapFindsTheLongRunVarianceOfAnAr1Score) {
  constexpr int kSteps = 200000;
  const Eigen::MatrixXd scores = ar1_scores(kSteps, 7);
  const auto block = static_cast<int>(std::ceil(bartlett_bandwidth(scores)));
  const Eigen::MatrixXd bootstrap = block_bootstrap_covariance(scores, block, 1000, 3);
  for (int i = 0; i < 3; ++i) {
    const Series& series = kSeries[i];
    const double truth = kSteps * series.scale * series.scale / std::pow(1.0 - series.phi, 2);
    std::cout << "[ measured ] phi " << series.phi << ": block " << block
              << ", bootstrap / true long-run variance " << bootstrap(i, i) / truth << "\n";
    EXPECT_NEAR(bootstrap(i, i) / truth, 1.0, 0.15) << "phi " << series.phi;
  }
  EXPECT_EQ(bootstrap, block_bootstrap_covariance(scores, block, 1000, 3));
  EXPECT_THROW(block_bootstrap_covariance(scores, block, 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace abcirl
