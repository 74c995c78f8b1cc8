// The default `smc` against the exact posterior of its own target (docs/model.md 4): the
// product over every step of the exponential kernel (gamma 10) under the uniform prior on the
// grid's hull, computed here by brute force on a 0.01 grid with the plain RL controller
// (rl_heading at every grid point and step), independently of the sampler's lattice and its
// pieces in alpha. Data: 400 steps from the LMDP policy (the likelihood's model) and from the
// RL controller (ABC's simulator), at parameter points and seeds no other test uses.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "particle_test_support.h"
#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/likelihood/lmdp_policy.h>

namespace abcirl {
namespace {

constexpr int kSteps = 400;
constexpr double kGamma = 10.0;
constexpr double kGridStep = 0.01;

struct Case {
  const char* demonstrator;  // "lmdp" or "rl"
  FieldParameters truth;
  double beta;  // of the LMDP policy
  std::uint64_t obstacle_set;
};

std::ostream& operator<<(std::ostream& out, const Case& c) {
  return out << c.demonstrator << " sigma " << c.truth.sigma << " alpha " << c.truth.alpha
             << " set " << c.obstacle_set;
}

Trajectory demonstration(const Case& c) {
  if (std::string(c.demonstrator) == "rl") return testing::rl_run(c.truth, kSteps, c.obstacle_set);
  WorldOptions options;
  options.max_transitions = kSteps;
  LmdpPolicy policy(c.truth, c.beta, 11);
  return simulate(options, generate_obstacle_set(c.obstacle_set), policy);
}

// The exact posterior's moments from the 0.01 grid over the hull (sigma 0.05..1.40, alpha
// 0..1), each grid point standing for its cell: the variance of the cell-wise uniform density
// is the grid's plus spacing^2 / 12.
testing::Moments exact_moments(const Trajectory& run) {
  std::vector<double> sigmas;
  std::vector<double> alphas;
  for (int i = 0; i <= 135; ++i) sigmas.push_back(0.05 + kGridStep * i);
  for (int j = 0; j <= 100; ++j) alphas.push_back(kGridStep * j);
  Eigen::MatrixXd log_posterior = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sigmas.size()),
                                                        static_cast<Eigen::Index>(alphas.size()));
  const BoundaryFieldEvaluator evaluator(sigmas);
  BoundaryFields fields;
  for (int t = 0; t < run.size(); ++t) {
    const Transition& step = run.transitions[static_cast<std::size_t>(t)];
    evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(t)], step.goal,
                       fields);
    for (Eigen::Index i = 0; i < log_posterior.rows(); ++i) {
      for (Eigen::Index j = 0; j < log_posterior.cols(); ++j) {
        const int heading = rl_heading(fields.repulsive.col(i), fields.attractive,
                                       alphas[static_cast<std::size_t>(j)]);
        log_posterior(i, j) -= kGamma * predicted_distance(step, heading);
      }
    }
  }
  const Eigen::MatrixXd p = (log_posterior.array() - log_posterior.maxCoeff()).exp();
  const double total = p.sum();
  testing::Moments m;
  double square_sigma = 0.0;
  double square_alpha = 0.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      const double w = p(i, j) / total;
      const double sigma = sigmas[static_cast<std::size_t>(i)];
      const double alpha = alphas[static_cast<std::size_t>(j)];
      m.mean.sigma += w * sigma;
      m.mean.alpha += w * alpha;
      square_sigma += w * sigma * sigma;
      square_alpha += w * alpha * alpha;
    }
  }
  const double cell = kGridStep * kGridStep / 12.0;
  m.sd.sigma = std::sqrt(square_sigma - m.mean.sigma * m.mean.sigma + cell);
  m.sd.alpha = std::sqrt(square_alpha - m.mean.alpha * m.mean.alpha + cell);
  return m;
}

class SmcExactTarget : public ::testing::TestWithParam<Case> {};

TEST_P(SmcExactTarget, PosteriorMeanWithinHalfAnExactSdAndSdRatioWithinLimits) {
  const Trajectory run = demonstration(GetParam());
  ASSERT_EQ(run.size(), kSteps);
  const testing::Moments exact = exact_moments(run);
  // The criterion means something only where the grid resolves the posterior.
  ASSERT_GE(exact.sd.sigma, 2 * kGridStep);
  ASSERT_GE(exact.sd.alpha, 2 * kGridStep);
  const testing::Moments smc = testing::moments(testing::fit(run, "smc/exponential"));
  const double offset_sigma = (smc.mean.sigma - exact.mean.sigma) / exact.sd.sigma;
  const double offset_alpha = (smc.mean.alpha - exact.mean.alpha) / exact.sd.alpha;
  const double ratio_sigma = smc.sd.sigma / exact.sd.sigma;
  const double ratio_alpha = smc.sd.alpha / exact.sd.alpha;
  RecordProperty("offset_sigma", std::to_string(offset_sigma));
  RecordProperty("offset_alpha", std::to_string(offset_alpha));
  RecordProperty("sd_ratio_sigma", std::to_string(ratio_sigma));
  RecordProperty("sd_ratio_alpha", std::to_string(ratio_alpha));
  SCOPED_TRACE("exact sigma " + std::to_string(exact.mean.sigma) + " (" +
               std::to_string(exact.sd.sigma) + "), alpha " + std::to_string(exact.mean.alpha) +
               " (" + std::to_string(exact.sd.alpha) + "); smc sigma " +
               std::to_string(smc.mean.sigma) + " (" + std::to_string(smc.sd.sigma) + "), alpha " +
               std::to_string(smc.mean.alpha) + " (" + std::to_string(smc.sd.alpha) + ")");
  EXPECT_LE(std::abs(offset_sigma), 0.5);
  EXPECT_LE(std::abs(offset_alpha), 0.5);
  EXPECT_GE(ratio_sigma, 0.6);
  EXPECT_LE(ratio_sigma, 1.6);
  EXPECT_GE(ratio_alpha, 0.6);
  EXPECT_LE(ratio_alpha, 1.6);
}

INSTANTIATE_TEST_SUITE_P(
    LmdpAndRlData, SmcExactTarget,
    ::testing::Values(Case{"lmdp", {0.70, 0.55}, 400.0, 5}, Case{"lmdp", {0.35, 0.80}, 1000.0, 6},
                      Case{"lmdp", {1.10, 0.30}, 700.0, 7}, Case{"lmdp", {0.90, 0.65}, 2000.0, 8},
                      Case{"rl", {0.45, 0.62}, 0.0, 5}, Case{"rl", {1.20, 0.40}, 0.0, 6},
                      Case{"rl", {0.28, 0.50}, 0.0, 8}, Case{"rl", {0.95, 0.35}, 0.0, 9}));

}  // namespace
}  // namespace abcirl
