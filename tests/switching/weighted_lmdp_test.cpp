#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {
namespace {

using testing::near;

using testing::first_steps;

TEST(WeightedLmdpSteps, LogProbabilitiesEqualTheLmdpPolicy) {
  const Trajectory part = first_steps(40);
  const WeightedLmdpSteps steps(part, 0.55);
  const LmdpWeights weights = lmdp_weights(0.72, 3000.0);
  const Eigen::VectorXd log_p = steps.log_probabilities(weights);
  const BoundaryFieldEvaluator evaluator({0.55});
  BoundaryFields fields;
  for (int t = 0; t < part.size(); ++t) {
    const Transition& step = part.transitions[static_cast<std::size_t>(t)];
    evaluator.evaluate(step.position, part.obstacles[static_cast<std::size_t>(t)], step.goal,
                       fields);
    const double expected =
        lmdp_log_probability(fields.repulsive.col(0), fields.attractive, weights, step.heading);
    EXPECT_TRUE(near(log_p(t), expected, 1e-9, 1e-12)) << "step " << t;
  }
}

TEST(WeightedLmdpSteps, GradientAndHessianMatchFiniteDifferences) {
  const Trajectory part = first_steps(60);
  const WeightedLmdpSteps steps(part, 0.55);
  Eigen::VectorXd weights(part.size());
  for (int t = 0; t < part.size(); ++t) weights(t) = 0.1 + 0.9 * ((t * 7) % 10) / 10.0;
  const LmdpWeights w(400.0, 250.0);
  const NllEvaluation at = steps.evaluate(w, weights, true);
  for (int i = 0; i < 2; ++i) {
    const double h = 1e-3;
    LmdpWeights up = w, down = w;
    up(i) += h;
    down(i) -= h;
    const NllEvaluation plus = steps.evaluate(up, weights, true);
    const NllEvaluation minus = steps.evaluate(down, weights, true);
    EXPECT_TRUE(near(at.gradient(i), (plus.nll - minus.nll) / (2 * h), 1e-5, 1e-5));
    for (int j = 0; j < 2; ++j) {
      EXPECT_TRUE(
          near(at.hessian(j, i), (plus.gradient(j) - minus.gradient(j)) / (2 * h), 1e-5, 1e-4));
    }
  }
}

TEST(FitWeightedLmdp, ZeroOneWeightsFitTheSelectedSteps) {
  const Trajectory part = first_steps(300);
  const WeightedLmdpSteps steps(part, 0.55);
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(part.size());
  weights.head(150).setOnes();
  const WeightedLmdpFit fit = fit_weighted_lmdp(steps, weights, lmdp_weights(0.5, 1000.0));
  ASSERT_TRUE(fit.converged);
  // The same steps given in full: the first 150 of the run.
  const Trajectory head = first_steps(150);
  const WeightedLmdpSteps head_steps(head, 0.55);
  const WeightedLmdpFit direct =
      fit_weighted_lmdp(head_steps, Eigen::VectorXd::Ones(150), lmdp_weights(0.9, 100.0));
  ASSERT_TRUE(direct.converged);
  EXPECT_TRUE(near(fit.nll, direct.nll, 1e-6, 1e-9));
  EXPECT_TRUE(near(fit.alpha, direct.alpha, 1e-5));
  EXPECT_TRUE(near(fit.beta, direct.beta, 0.0, 1e-4));
  // Stationary: the gradient vanishes at an interior optimum.
  const NllEvaluation at = steps.evaluate(fit.weights, weights, true);
  EXPECT_LT(std::abs(at.gradient.dot(at.hessian.inverse() * at.gradient)), 1e-5);
}

}  // namespace
}  // namespace abcirl
