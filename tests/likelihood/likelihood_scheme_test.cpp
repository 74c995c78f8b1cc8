#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/prior.h>
#include <abcirl/core/error.h>
#include <abcirl/likelihood/likelihood_scheme.h>

namespace abcirl {
namespace {

// The first `count` steps of the AI-1 run, so the scheme's pooled fit stays cheap.
Trajectory first_steps(int count) {
  const Trajectory& run = testing::ai1_run();
  Trajectory part;
  part.transitions.assign(run.transitions.begin(), run.transitions.begin() + count);
  part.obstacles.assign(run.obstacles.begin(), run.obstacles.begin() + count);
  return part;
}

TEST(LikelihoodScheme, RegistersOnceAfterTheBuiltInMethods) {
  register_likelihood_methods();
  register_likelihood_methods();  // idempotent
  const SchemeRegistry& registry = SchemeRegistry::instance();
  ASSERT_TRUE(registry.contains("likelihood"));
  EXPECT_TRUE(registry.contains("grid"));
  const std::vector<std::string> names = registry.names();
  EXPECT_EQ(std::count(names.begin(), names.end(), "likelihood"), 1);
  EXPECT_LT(std::find(names.begin(), names.end(), "grid") - names.begin(),
            std::find(names.begin(), names.end(), "likelihood") - names.begin());
  const std::vector<std::string> methods = registry.default_methods();
  EXPECT_EQ(std::count(methods.begin(), methods.end(), "likelihood"), 1);
  EXPECT_FALSE(registry.summary("likelihood").empty());
  const std::unique_ptr<Scheme> scheme = registry.create("likelihood", "--method");
  EXPECT_EQ(scheme->spec(), "likelihood");
  EXPECT_NE(dynamic_cast<LikelihoodScheme*>(scheme.get()), nullptr);
  EXPECT_THROW(registry.create("likelihood/exponential", "--method"), InputError);
  EXPECT_THROW(registry.create("likelihood:beta=3", "--method"), InputError);
}

// Checks every posterior of the run and keeps a few for comparison.
class CheckingSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence& evidence, const StepPosterior& posterior,
               int) override {
    ++steps;
    ASSERT_EQ(posterior.log_probability.size(), 140);
    EXPECT_TRUE(posterior.log_probability.allFinite()) << "step " << evidence.index;
    EXPECT_NEAR(posterior.log_probability.array().exp().sum(), 1.0, 1e-12);
    EXPECT_NEAR(log_sum_exp(posterior.log_probability), 0.0, 1e-12);
    EXPECT_TRUE(posterior.on_support);
    EXPECT_EQ(posterior.particles, &evidence.simulator->support());
    EXPECT_EQ(posterior.headings, evidence.headings);
    if (evidence.index % 25 == 0) kept[evidence.index] = posterior.log_probability;
  }
  int steps = 0;
  std::map<int, Eigen::VectorXd> kept;
};

TEST(LikelihoodScheme, PosteriorIsTheNormalisedPolicyAtThePooledBeta) {
  const Trajectory part = first_steps(150);
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  const auto* scheme = static_cast<const LikelihoodScheme*>(schemes.front().get());
  CheckingSink sink;
  run_inference(part, prior, schemes, FieldEvaluation::kFast, sink);
  EXPECT_EQ(sink.steps, part.size());

  // The scheme's fit is the pooled MLE on all steps.
  const PooledFit& fit = scheme->fit();
  const PooledFit refit = fit_pooled_mle(part, all_steps(part));
  EXPECT_EQ(fit.n_steps, part.size());
  EXPECT_EQ(fit.beta, refit.beta);
  EXPECT_EQ(fit.sigma, refit.sigma);

  // p_t(i) is proportional to pi_{theta_i}(b_t | x_t) at the pooled beta (SPEC.md 6).
  const std::vector<FieldParameters>& cells = prior.support();
  for (const auto& [index, log_posterior] : sink.kept) {
    const Transition& step = part.transitions[static_cast<std::size_t>(index)];
    Eigen::VectorXd expected(static_cast<Eigen::Index>(cells.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const BoundaryFieldEvaluator evaluator({cells[i].sigma});
      BoundaryFields fields;
      evaluator.evaluate(step.position, part.obstacles[static_cast<std::size_t>(index)], step.goal,
                         fields);
      Eigen::VectorXd log_policy;
      lmdp_log_policy(fields.repulsive.col(0), fields.attractive,
                      lmdp_weights(cells[i].alpha, fit.beta), log_policy);
      expected(static_cast<Eigen::Index>(i)) = log_policy(step.heading - 1);
    }
    normalise_log_weights(expected);
    for (Eigen::Index i = 0; i < expected.size(); ++i) {
      EXPECT_TRUE(testing::near(log_posterior(i), expected(i), 1e-8, 1e-10))
          << "step " << index << " cell " << i;
    }
  }

  const auto facts = scheme->run_facts();
  ASSERT_EQ(facts.size(), 5u);
  EXPECT_EQ(facts[0].first, "pooled_sigma");
  EXPECT_EQ(facts[2].first, "pooled_beta");
  EXPECT_EQ(std::stod(facts[2].second), fit.beta);
  EXPECT_EQ(facts[4].second, fit.status);
}

TEST(LikelihoodScheme, AnEmptyRunHasNoPooledBeta) {
  const Trajectory empty;
  const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  LikelihoodScheme scheme;
  scheme.begin_run({empty, prior, simulator});
  EXPECT_EQ(scheme.fit().status, "no-steps");
  const auto facts = scheme.run_facts();
  EXPECT_EQ(facts[2].second, "n/a");
  // A step of another run cannot be scored without a beta.
  const Trajectory part = first_steps(1);
  StepEvidence evidence;
  simulator.evaluate(part, 0, evidence);
  StepPosterior posterior;
  EXPECT_THROW(scheme.step(evidence, posterior), NumericalError);
}

TEST(LikelihoodScheme, CellLogLikelihoodsUseEachCellsSigmaColumn) {
  const Trajectory& run = testing::ai1_run();
  const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kReference);
  StepEvidence evidence;
  simulator.evaluate(run, 1234, evidence);
  Eigen::VectorXd log_likelihood;
  const int heading = run.transitions[1234].heading;
  cell_log_likelihoods(evidence.fields, evidence.sigma_column, prior.support(), 2500.0, heading,
                       log_likelihood);
  ASSERT_EQ(log_likelihood.size(), 140);
  EXPECT_TRUE((log_likelihood.array() <= 0.0).all());
  const int cell = prior.cell(5, 7);  // sigma 0.55, alpha 0.75
  EXPECT_DOUBLE_EQ(log_likelihood(cell), lmdp_log_probability(evidence.fields.repulsive.col(5),
                                                              evidence.fields.attractive,
                                                              lmdp_weights(0.75, 2500.0), heading));
  EXPECT_THROW(
      cell_log_likelihoods(evidence.fields, {0, 1}, prior.support(), 1.0, heading, log_likelihood),
      std::invalid_argument);
}

}  // namespace
}  // namespace abcirl
