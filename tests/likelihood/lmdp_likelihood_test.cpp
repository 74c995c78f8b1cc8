#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/core/error.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/pooled_mle.h>

namespace abcirl {
namespace {

const double kLog360 = std::log(360.0);

// NLL of docs/model.md 6 straight from the fields: sum_t [v(b_t) + log sum_b exp(-v(b))], with the
// log-sum-exp in long double.
double reference_nll(const Trajectory& run, const std::vector<int>& steps, double sigma,
                     const LmdpWeights& weights) {
  const BoundaryFieldEvaluator evaluator({sigma}, FieldEvaluation::kReference);
  BoundaryFields fields;
  long double total = 0.0L;
  for (const int k : steps) {
    const Transition& step = run.transitions[static_cast<std::size_t>(k)];
    evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(k)], step.goal,
                       fields);
    const Eigen::VectorXd value =
        weights(0) * fields.repulsive.col(0) + weights(1) * fields.attractive;
    const double lowest = value.minCoeff();
    long double sum = 0.0L;
    for (int h = 0; h < kHeadingCount; ++h) sum += std::exp(-(long double)(value(h) - lowest));
    total += value(step.heading - 1) - lowest + std::log(sum);
  }
  return static_cast<double>(total);
}

class LmdpLikelihood : public ::testing::Test {
 protected:
  LmdpLikelihood() : steps_(all_steps(testing::ai1_run())), data_(testing::ai1_run(), steps_) {
    data_.set_sigma(0.55);
  }
  std::vector<int> steps_;
  LikelihoodData data_;
};

// docs/model.md 6's check values on AI 1, Experiment 1, obstacle set 1 at the true sigma and alpha.
TEST_F(LmdpLikelihood, ReproducesTheSpecCheckValues) {
  const Trajectory& run = testing::ai1_run();
  ASSERT_EQ(run.size(), 2000);  // N = 2000: the run does not collect all six goals
  EXPECT_TRUE(testing::near(data_.nll(lmdp_weights(0.72, 0.0)), 2000 * kLog360, 1e-9, 1e-12));
  EXPECT_TRUE(testing::near(2000 * kLog360, 11772.2, 0.05));
  const double at_one = data_.nll(lmdp_weights(0.72, 1.0));
  EXPECT_TRUE(testing::near(at_one, 11701.0, 1.0)) << "measured " << at_one;
  // "falls to about 6600 near beta = 1000-10000": the NLL at both ends of that range is within
  // 2% of 6600, and the minimum over the range lies below it.
  const double at_1000 = data_.nll(lmdp_weights(0.72, 1000.0));
  const double at_10000 = data_.nll(lmdp_weights(0.72, 10000.0));
  EXPECT_TRUE(testing::near(at_1000, 6600.0, 0.0, 0.02)) << "measured " << at_1000;
  EXPECT_TRUE(testing::near(at_10000, 6600.0, 0.0, 0.02)) << "measured " << at_10000;
  WeightBounds fixed_alpha;
  fixed_alpha.alpha_min = fixed_alpha.alpha_max = 0.72;
  fixed_alpha.beta_min = 1000.0;
  fixed_alpha.beta_max = 10000.0;
  const WeightFit best = fit_weights(data_, fixed_alpha, lmdp_weights(0.72, 1000.0));
  EXPECT_LT(best.nll, 6600.0);
  EXPECT_GT(best.nll, 5900.0);
  std::cout << "[ measured ] NLL at sigma 0.55, alpha 0.72: beta 1 -> " << at_one
            << ", beta 1000 -> " << at_1000 << ", beta 10000 -> " << at_10000
            << ", minimum over [1000, 10000] " << best.nll << " at beta " << best.beta
            << "; uniform " << 2000 * kLog360 << "\n";
}

TEST_F(LmdpLikelihood, MatchesTheDirectFormula) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> some = testing::spread_steps(50, run.size());
  LikelihoodData data(run, some, FieldEvaluation::kReference);
  data.set_sigma(0.55);
  // Up to the betas where the log-sum-exp skips most boundary states (their weights below
  // 2^-60 of the largest; lmdp_likelihood.cpp).
  for (const double beta : {1.0, 100.0, 3000.0, 10000.0, 1e5}) {
    const LmdpWeights weights = lmdp_weights(0.72, beta);
    const double expected = reference_nll(run, some, 0.55, weights);
    EXPECT_TRUE(testing::near(data.nll(weights), expected, 1e-9, 1e-12)) << "beta " << beta;
    EXPECT_TRUE(testing::near(data.evaluate(weights).nll, expected, 1e-9, 1e-12));
  }
}

// The gradient -sum_t E[c_t] and Hessian sum_t Cov[c_t] over all 360 states in long double,
// against evaluate(), which skips blocks of states of negligible weight: the skipped weight is
// below 360 * 2^-60 of a step's total, so the moments agree to rounding.
TEST_F(LmdpLikelihood, DerivativesMatchTheDirectMoments) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> some = testing::spread_steps(50, run.size());
  LikelihoodData data(run, some, FieldEvaluation::kReference);
  data.set_sigma(0.55);
  const Eigen::MatrixXd& r = data.repulsive_offsets();
  const Eigen::MatrixXd& g = data.attractive_offsets();
  for (const double beta : {3000.0, 6760.0, 1e5}) {
    const LmdpWeights weights = lmdp_weights(0.72, beta);
    long double gradient[2] = {0.0L, 0.0L};
    long double hessian[3] = {0.0L, 0.0L, 0.0L};  // rr, rg, gg
    for (Eigen::Index t = 0; t < r.cols(); ++t) {
      long double top = -std::numeric_limits<long double>::infinity();
      for (int b = 0; b < kHeadingCount; ++b) {
        top =
            std::max(top, -((long double)weights(0) * r(b, t) + (long double)weights(1) * g(b, t)));
      }
      long double total = 0.0L, mean_r = 0.0L, mean_g = 0.0L;
      std::vector<long double> weight(kHeadingCount);
      for (int b = 0; b < kHeadingCount; ++b) {
        weight[b] = std::exp(
            -((long double)weights(0) * r(b, t) + (long double)weights(1) * g(b, t)) - top);
        total += weight[b];
        mean_r += weight[b] * r(b, t);
        mean_g += weight[b] * g(b, t);
      }
      mean_r /= total;
      mean_g /= total;
      gradient[0] -= mean_r;
      gradient[1] -= mean_g;
      for (int b = 0; b < kHeadingCount; ++b) {
        const long double dr = r(b, t) - mean_r;
        const long double dg = g(b, t) - mean_g;
        hessian[0] += weight[b] * dr * dr / total;
        hessian[1] += weight[b] * dr * dg / total;
        hessian[2] += weight[b] * dg * dg / total;
      }
    }
    const NllEvaluation at = data.evaluate(weights);
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(testing::near(at.gradient(i), static_cast<double>(gradient[i]), 1e-12, 1e-10))
          << "beta " << beta << " component " << i;
    }
    EXPECT_TRUE(testing::near(at.hessian(0, 0), static_cast<double>(hessian[0]), 1e-12, 1e-9));
    EXPECT_TRUE(testing::near(at.hessian(0, 1), static_cast<double>(hessian[1]), 1e-12, 1e-9));
    EXPECT_TRUE(testing::near(at.hessian(1, 1), static_cast<double>(hessian[2]), 1e-12, 1e-9));
  }
}

TEST_F(LmdpLikelihood, GradientAndHessianMatchFiniteDifferences) {
  for (const double beta : {1.0, 50.0, 3000.0}) {
    for (const double alpha : {0.3, 0.72}) {
      const LmdpWeights weights = lmdp_weights(alpha, beta);
      const NllEvaluation at = data_.evaluate(weights);
      for (int i = 0; i < 2; ++i) {
        const double step = 1e-3;
        LmdpWeights above = weights;
        LmdpWeights below = weights;
        above(i) += step;
        below(i) -= step;
        const double gradient = (data_.nll(above) - data_.nll(below)) / (2 * step);
        EXPECT_TRUE(testing::near(at.gradient(i), gradient, 1e-6 * data_.size(), 1e-5))
            << "beta " << beta << " alpha " << alpha << " component " << i;
        const Eigen::Vector2d hessian_column =
            (data_.evaluate(above).gradient - data_.evaluate(below).gradient) / (2 * step);
        for (int j = 0; j < 2; ++j) {
          EXPECT_TRUE(testing::near(at.hessian(j, i), hessian_column(j), 1e-6, 1e-4))
              << "beta " << beta << " alpha " << alpha << " entry " << j << "," << i;
        }
      }
      EXPECT_DOUBLE_EQ(at.hessian(0, 1), at.hessian(1, 0));
      EXPECT_GE(at.hessian.determinant(), 0.0);  // convex in w
    }
  }
}

// At beta = 1 the LMDP's policy is almost uniform (docs/model.md 6), which is why beta is free.
TEST_F(LmdpLikelihood, PolicyAtBetaOneIsNearlyUniform) {
  const Trajectory& run = testing::ai1_run();
  const BoundaryFieldEvaluator evaluator({0.55});
  BoundaryFields fields;
  Eigen::VectorXd log_policy;
  std::vector<double> ratios;
  for (int k = 0; k < run.size(); k += 10) {
    const Transition& step = run.transitions[static_cast<std::size_t>(k)];
    evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(k)], step.goal,
                       fields);
    lmdp_log_policy(fields.repulsive.col(0), fields.attractive, lmdp_weights(0.72, 1.0),
                    log_policy);
    EXPECT_NEAR(log_policy.array().exp().sum(), 1.0, 1e-12);
    ratios.push_back(std::exp(log_policy.maxCoeff() - log_policy.minCoeff()));
  }
  std::sort(ratios.begin(), ratios.end());
  const double median = ratios[ratios.size() / 2];
  // g spans at most 0.26 over the boundary states, so (1 - alpha) g moves pi by < 8%.
  EXPECT_LT(median, 1.1) << "median max/min probability ratio";
  EXPECT_GE(ratios.front(), 1.0);
  EXPECT_GT(data_.nll(lmdp_weights(0.72, 1.0)), 0.99 * data_.size() * kLog360);
  std::cout << "[ measured ] beta = 1: median max/min policy ratio " << median << ", largest "
            << ratios.back() << "\n";
}

// The policy of a cell's values (the forecast's mixture) and the log probability of a heading
// (the step's posterior) share one normaliser: lmdp_add_policy_of_values() returns the same bits
// as lmdp_log_sum_of_values(), its masses are the probabilities of
// lmdp_log_probability_of_values(), and the probability from the shared normaliser is the same
// bits as the one formed alone.
TEST(LmdpPolicyOfValues, ForecastMassesAndLogProbabilitiesShareOneNormaliser) {
  const Trajectory& run = testing::ai1_run();
  const BoundaryFieldEvaluator evaluator({0.55});
  BoundaryFields fields;
  for (const double beta : {1.0, 300.0, 6760.0}) {
    for (int k = 0; k < run.size(); k += 97) {
      const Transition& step = run.transitions[static_cast<std::size_t>(k)];
      evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(k)], step.goal,
                         fields);
      const Eigen::VectorXd values = 0.72 * fields.repulsive.col(0) + 0.28 * fields.attractive;
      const double lowest = values.minCoeff();
      std::vector<double> masses(kHeadingCount, 0.0);
      const double log_sum =
          lmdp_add_policy_of_values(values.data(), lowest, beta, 0.25, masses.data());
      EXPECT_EQ(log_sum, lmdp_log_sum_of_values(values.data(), lowest, beta));
      double total = 0.0;
      for (int h = 1; h <= kHeadingCount; ++h) {
        const double alone = lmdp_log_probability_of_values(values.data(), lowest, beta, h);
        EXPECT_EQ(alone, lmdp_log_probability_of_values(values.data(), lowest, beta, h, log_sum));
        const double mass = masses[static_cast<std::size_t>(h - 1)];
        // A state left out of the mixture weighs under 2^-60 of the most probable one.
        if (mass == 0.0) {
          EXPECT_LT(alone, -60.0 * std::log(2.0) + 1e-9);
        } else {
          EXPECT_NEAR(mass, 0.25 * std::exp(alone), 1e-15);
        }
        total += mass;
      }
      EXPECT_NEAR(total, 0.25, 1e-15) << "beta " << beta << " step " << k;
    }
  }
}

// A step whose observed boundary state sits on an obstacle: at sigma 0.05 and beta 1e4 its
// probability is about exp(-8e4), far below 1e-300, and the NLL must still be finite.
TEST(LmdpLikelihoodStability, FiniteForTinyProbabilitiesAndLargeBeta) {
  Trajectory run;
  Transition step;
  step.position = Vec2(1.0, 2.0);
  step.heading = 90;
  step.next_position = step.position + kStepLength * heading_vector(90);
  step.goal = Vec2(10.0, 2.0);
  run.transitions.push_back(step);
  Points obstacles(2, 2);
  obstacles.col(0) = step.next_position;
  obstacles.col(1) = Vec2(-5.0, -5.0);
  run.obstacles.push_back(obstacles);
  const std::vector<int> steps = {0};
  LikelihoodData data(run, steps);
  data.set_sigma(0.05);
  const double peak = 1.0 / std::sqrt(2.0 * M_PI * 0.05 * 0.05);
  for (const double beta : {1.0, 1e2, 1e4, 1e6}) {
    const LmdpWeights weights = lmdp_weights(0.95, beta);
    const NllEvaluation evaluation = data.evaluate(weights);
    ASSERT_TRUE(std::isfinite(evaluation.nll)) << "beta " << beta;
    ASSERT_TRUE(evaluation.gradient.allFinite() && evaluation.hessian.allFinite());
    EXPECT_EQ(data.nll(weights), evaluation.nll);
    if (beta >= 1e4) {
      // -log pi(b_t) ~ w_r (r(b_t) - r_min) - w_g (g(b_t) - g_min) > 700: pi(b_t) < 1e-300.
      EXPECT_GT(evaluation.nll, 700.0);
      EXPECT_TRUE(testing::near(evaluation.nll, 0.95 * beta * peak, 0.0, 0.01));
      EXPECT_EQ(std::exp(-evaluation.nll), 0.0);  // the probability itself underflows
    }
  }
  Eigen::VectorXd log_policy;
  const BoundaryFieldEvaluator evaluator({0.05});
  BoundaryFields fields;
  evaluator.evaluate(step.position, obstacles, step.goal, fields);
  lmdp_log_policy(fields.repulsive.col(0), fields.attractive, lmdp_weights(0.95, 1e4), log_policy);
  EXPECT_TRUE(log_policy.allFinite());
  EXPECT_NEAR(log_policy.array().exp().sum(), 1.0, 1e-12);
  EXPECT_LT(log_policy(89), std::log(1e-300));
  EXPECT_EQ(
      lmdp_log_probability(fields.repulsive.col(0), fields.attractive, lmdp_weights(0.95, 1e4), 90),
      log_policy(89));
}

TEST_F(LmdpLikelihood, AllAiOneBetasGiveFiniteNll) {
  LikelihoodData data(testing::ai1_run(), steps_);
  for (const double sigma : {0.05, 0.55, 1.5}) {
    data.set_sigma(sigma);
    for (const double beta : {1e-2, 1.0, 1e2, 1e4, 1e6}) {
      for (const double alpha : {0.0, 0.5, 1.0}) {
        EXPECT_TRUE(std::isfinite(data.nll(lmdp_weights(alpha, beta))))
            << "sigma " << sigma << " beta " << beta << " alpha " << alpha;
      }
    }
  }
}

TEST_F(LmdpLikelihood, WeightFitReachesTheInteriorOptimumFromAnyStart) {
  const WeightFit from_uniform = fit_weights(data_, {}, lmdp_weights(0.5, 1.0));
  const WeightFit from_far = fit_weights(data_, {}, lmdp_weights(0.1, 1e5));
  EXPECT_TRUE(testing::near(from_far.nll, from_uniform.nll, 1e-6));
  EXPECT_TRUE(testing::near(from_far.beta, from_uniform.beta, 0.0, 1e-5));
  EXPECT_TRUE(testing::near(from_far.alpha, from_uniform.alpha, 1e-7));
  const NllEvaluation at = data_.evaluate(from_uniform.weights);
  // Stationary: the Newton decrement is within the solver's tolerance (1e-7).
  EXPECT_LT(0.5 * at.gradient.dot(at.hessian.inverse() * at.gradient), 1e-6);
  EXPECT_GT(at.hessian.determinant(), 0.0);
  EXPECT_LT(from_uniform.nll, data_.nll(lmdp_weights(0.72, 3000.0)));
  EXPECT_TRUE(testing::near(from_uniform.nll, data_.nll(from_uniform.weights), 1e-9));
}

// Newton decrement of the NLL along direction `d` at `weights`: what a 1-D Newton step along
// it would still gain. Stationary along d (to the solver's tolerance, 1e-7) when tiny.
double decrement_along(const LikelihoodData& data, const LmdpWeights& weights,
                       const Eigen::Vector2d& d) {
  const NllEvaluation at = data.evaluate(weights);
  const double slope = at.gradient.dot(d);
  return slope * slope / (2.0 * d.dot(at.hessian * d));
}

TEST_F(LmdpLikelihood, WeightFitRespectsTheBounds) {
  // beta capped below its optimum (about 6700): the fit sits on the cap and the NLL still
  // falls along the ray beyond it (KKT), while along the cap (alpha free) it is stationary.
  WeightBounds capped;
  capped.beta_max = 100.0;
  const WeightFit on_cap = fit_weights(data_, capped, lmdp_weights(0.5, 1.0));
  EXPECT_DOUBLE_EQ(on_cap.beta, 100.0);
  EXPECT_LT(data_.evaluate(on_cap.weights).gradient.dot(on_cap.weights), 0.0);
  EXPECT_LT(decrement_along(data_, on_cap.weights, Eigen::Vector2d(1.0, -1.0)), 1e-6);
  // alpha fixed: a 1-D convex problem in beta.
  WeightBounds fixed;
  fixed.alpha_min = fixed.alpha_max = 0.72;
  const WeightFit on_ray = fit_weights(data_, fixed, lmdp_weights(0.5, 1.0));
  EXPECT_DOUBLE_EQ(on_ray.alpha, 0.72);
  EXPECT_LT(decrement_along(data_, on_ray.weights, lmdp_weights(0.72, 1.0)), 1e-6);
  // alpha capped at 0.3 (below its optimum, about 0.74): on the cap.
  WeightBounds low_alpha;
  low_alpha.alpha_max = 0.3;
  const WeightFit on_alpha_cap = fit_weights(data_, low_alpha, lmdp_weights(0.1, 1.0));
  EXPECT_NEAR(on_alpha_cap.alpha, 0.3, 1e-12);
  EXPECT_GT(on_alpha_cap.nll, on_ray.nll);
  EXPECT_LT(decrement_along(data_, on_alpha_cap.weights, lmdp_weights(0.3, 1.0)), 1e-6);
  EXPECT_THROW(fit_weights(data_, WeightBounds{0.5, 0.4, 1e-2, 1e6}, lmdp_weights(0.5, 1.0)),
               std::invalid_argument);
}

TEST(LmdpLikelihoodInput, RejectsBadStepsAndHeadings) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> outside = {0, run.size()};
  EXPECT_THROW(LikelihoodData(run, outside), InputError);
  Trajectory bad = run;
  bad.transitions[3].heading = 0;
  const std::vector<int> third = {3};
  EXPECT_THROW(LikelihoodData(bad, third), InputError);
  bad.obstacles.pop_back();
  EXPECT_THROW(LikelihoodData(bad, third), InputError);
  LikelihoodData unset(run, third);
  EXPECT_THROW(unset.nll(lmdp_weights(0.5, 1.0)), std::logic_error);
  EXPECT_THROW(unset.set_sigma(0.0), std::invalid_argument);
  const std::vector<int> none;
  LikelihoodData empty(run, none);
  empty.set_sigma(0.5);
  EXPECT_EQ(empty.nll(lmdp_weights(0.5, 1.0)), 0.0);
}

}  // namespace
}  // namespace abcirl
