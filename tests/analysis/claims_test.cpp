#include <limits>

#include <gtest/gtest.h>

#include "method_fixtures.h"
#include <abcirl/analysis/claims.h>

namespace abcirl {
namespace {

TEST(ClaimVerdicts, RulesCountAgreeingComparisons) {
  EXPECT_EQ(verdict_of_two(true, true), Verdict::kReproduced);
  EXPECT_EQ(verdict_of_two(false, true), Verdict::kPartly);
  EXPECT_EQ(verdict_of_two(false, false), Verdict::kNotReproduced);
  EXPECT_EQ(verdict_all_or_some(3, 3), Verdict::kReproduced);
  EXPECT_EQ(verdict_all_or_some(1, 3), Verdict::kPartly);
  EXPECT_EQ(verdict_all_or_some(0, 3), Verdict::kNotReproduced);
  EXPECT_EQ(verdict_all_or_most(2, 3), Verdict::kPartly);
  EXPECT_EQ(verdict_all_or_most(2, 4), Verdict::kNotReproduced);  // half is not most
}

R2Record r2_row(int ai, long long set, const std::string& method, double r2) {
  R2Record row;
  row.ai = ai;
  row.set = set;
  row.method = method;
  row.subset = "primary";
  row.n_steps = 10;
  row.predictor = "predictive-mode";
  row.r2 = r2;
  return row;
}

TEST(ClaimMethods, StudyMethodsAreTheGridWithItsTwoKernelsAndPairsShareAScheme) {
  ResultSet results;
  results.method_descriptions = {
      testing::grid_exponential(),          testing::gaussian_method("gaussian-variance"),
      testing::bare_method("likelihood"),   testing::windowed_exponential(),
      testing::gaussian_method("gaussian"), testing::gaussian_method("gaussian", 1.0, 5),
      testing::grid_exponential(20.0),      testing::gaussian_method("gaussian", 2.0)};
  // A kernel whose name starts with the study's is not the study's kernel.
  MethodDescription lookalike = testing::grid_exponential();
  lookalike.kernel = "exponential-x";
  lookalike.label = "grid/exponential-x:gamma=10";
  results.method_descriptions.push_back(lookalike);
  for (const MethodDescription& method : results.method_descriptions) {
    results.methods.push_back(method.label);
  }
  ExperimentResults experiment;
  for (const std::string& method : results.methods)
    experiment.r2.push_back(r2_row(1, 1, method, 0));
  results.experiments = {experiment};
  // Every gamma is the exponential kernel; only the Gaussian at its default bandwidth is the
  // study's Gaussian.
  EXPECT_EQ(study_methods(results),
            (std::vector<std::string>{"grid/exponential:gamma=10", "grid/gaussian",
                                      "grid/exponential:gamma=20"}));
  using Pair = std::pair<std::string, std::string>;
  EXPECT_EQ(kernel_pairs(results),
            (std::vector<Pair>{{"grid/exponential:gamma=10", "grid/gaussian"},
                               {"windowed:w=5/exponential:gamma=10", "windowed:w=5/gaussian"},
                               {"grid/exponential:gamma=20", "grid/gaussian"}}));
  // Without the study's kernels every posterior method stands in.
  ResultSet other;
  other.methods = {"likelihood"};
  ExperimentResults likelihood_only;
  likelihood_only.r2 = {r2_row(1, 1, "likelihood", 0)};
  other.experiments = {likelihood_only};
  EXPECT_EQ(study_methods(other), std::vector<std::string>{"likelihood"});
  EXPECT_TRUE(kernel_pairs(other).empty());
}

TEST(ClaimAi2Hardest, LowestInEveryGroupAndMostlyNegativeIsReproduced) {
  ResultSet results;
  results.methods = {"grid/exponential:gamma=10"};
  results.ais = {1, 2};
  ExperimentResults experiment;
  experiment.name = "experiment1";
  experiment.ais = {1, 2};
  for (long long set = 1; set <= 8; ++set) {
    const double base = 0.1 * static_cast<double>(set);
    experiment.r2.push_back(r2_row(1, set, results.methods[0], 0.5 + base));
    experiment.r2.push_back(r2_row(2, set, results.methods[0], base - 0.6));  // 5 of 8 negative
  }
  results.experiments = {experiment};
  const Ai2HardestEvidence evidence = judge_ai2_hardest(results);
  EXPECT_TRUE(evidence.comparable);
  EXPECT_EQ(evidence.groups, 1);
  EXPECT_EQ(evidence.lowest, 1);
  EXPECT_EQ(evidence.map_groups, 0);  // no map rows
  EXPECT_EQ(evidence.negative, 5);
  EXPECT_EQ(evidence.runs, 8);
  ASSERT_EQ(evidence.versus.size(), 1u);
  EXPECT_EQ(evidence.versus[0].first, 1);
  EXPECT_NEAR(evidence.versus[0].second.median_difference, -1.1, 1e-12);
  EXPECT_EQ(evidence.verdict, Verdict::kReproduced);
  // Without AI 2 there is nothing to judge.
  results.ais = {1};
  EXPECT_EQ(judge_ai2_hardest(results).verdict, Verdict::kNotAssessable);
  EXPECT_FALSE(judge_ai2_hardest(results).comparable);
}

TEST(ClaimEpsilonZero, TheModeAtZeroIsNotFarMoreWithoutTwiceTheRunnerUp) {
  ResultSet results;
  ExperimentResults experiment;
  experiment.ais = {1};
  experiment.methods = {"a", "b", "c"};
  const std::vector<std::vector<double>> distributions = {
      {0.6, 0.2, 0.2}, {0.5, 0.1, 0.4}, {0.2, 0.8, 0.0}};
  for (std::size_t k = 0; k < distributions.size(); ++k) {
    R2Record r2 = r2_row(1, 1, experiment.methods[k], 0.0);
    experiment.r2.push_back(r2);
    EpsilonRecord row;
    row.ai = 1;
    row.set = 1;
    row.method = experiment.methods[k];
    row.subset = "all";
    row.n_steps = 5;
    row.probability = distributions[k];
    experiment.epsilon.push_back(row);
  }
  results.experiments = {experiment};
  const EpsilonZeroEvidence evidence = judge_epsilon_zero(results);
  EXPECT_EQ(evidence.groups, 3);
  EXPECT_EQ(evidence.mode_zero, 2);
  // Only the first group's P(0) is at least twice the runner-up's: 1 of 3 is not most.
  EXPECT_EQ(evidence.far_more, 1);
  EXPECT_EQ(evidence.verdict, Verdict::kNotReproduced);
  // P(0) over the runner-up: 3, 1.25 and 0.25.
  ASSERT_TRUE(evidence.median_ratio && evidence.lowest_ratio);
  EXPECT_DOUBLE_EQ(*evidence.median_ratio, 1.25);
  EXPECT_DOUBLE_EQ(*evidence.lowest_ratio, 0.25);
  EXPECT_EQ(judge_epsilon_zero(ResultSet{}).verdict, Verdict::kNotAssessable);
}

TEST(ClaimPrimaryShare, TypicalSharesWithoutAi3WidestArePartly) {
  ResultSet results;
  ExperimentResults experiment;
  experiment.secondary_alpha = 1.0;
  experiment.ais = {1, 3};
  // AI 1 spreads over [0.91, 0.99], AI 3 over [0.95, 0.96]: every share above 90%.
  const std::vector<std::pair<int, double>> shares = {{1, 0.91}, {1, 0.95},  {1, 0.99},
                                                      {3, 0.95}, {3, 0.955}, {3, 0.96}};
  long long set = 0;
  for (const auto& [ai, share] : shares) {
    RunRecord run;
    run.ai = ai;
    run.set = ++set;
    run.primary_share = share;
    experiment.runs.push_back(run);
  }
  results.experiments = {experiment};
  const PrimaryShareEvidence evidence = judge_primary_share(results);
  ASSERT_EQ(evidence.experiments.size(), 1u);
  EXPECT_EQ(evidence.experiments[0].above, 6);
  EXPECT_DOUBLE_EQ(evidence.experiments[0].lowest, 0.91);
  EXPECT_EQ(evidence.experiments[0].widest_ai, 1);
  EXPECT_NEAR(evidence.experiments[0].widest_iqr, 0.04, 1e-12);
  EXPECT_TRUE(evidence.typical_everywhere);
  EXPECT_FALSE(evidence.dispersion);
  EXPECT_EQ(evidence.verdict, Verdict::kPartly);
}

TEST(ClaimLikelihoodUnderflow, TheProductUnderflowsOnlyWithinALongEnoughRun) {
  ResultSet results;
  ExperimentResults experiment;
  for (const double sigma : {0.1, 0.4, 0.2}) {
    EstimateRecord fit;
    fit.method = "mle";
    fit.subset = "primary";
    fit.sigma = sigma;
    fit.true_sigma = 0.2;
    fit.alpha = 0.5;
    fit.n_steps = 2000;
    fit.nll = 100.0;  // 0.05 nats a step: the product underflows after 14888 steps
    fit.status = "SUCCESS";
    experiment.estimates.push_back(fit);
  }
  results.experiments = {experiment};
  LikelihoodUnderflowEvidence evidence = judge_likelihood_underflow(results);
  EXPECT_EQ(evidence.fits, 3);
  EXPECT_EQ(evidence.finite, 3);
  EXPECT_EQ(evidence.converged, 3);
  ASSERT_TRUE(evidence.median_sigma_error);
  EXPECT_NEAR(*evidence.median_sigma_error, 0.1, 1e-15);
  ASSERT_TRUE(evidence.underflow_steps);
  EXPECT_EQ(*evidence.underflow_steps, 14888);
  EXPECT_EQ(evidence.longest_steps, 2000);
  EXPECT_FALSE(evidence.fails);
  EXPECT_EQ(evidence.verdict, Verdict::kNotReproduced);
  // One nat a step: the product underflows after 745 of the 2000 steps.
  for (EstimateRecord& fit : results.experiments[0].estimates) fit.nll = 2000.0;
  evidence = judge_likelihood_underflow(results);
  ASSERT_TRUE(evidence.underflow_steps);
  EXPECT_EQ(*evidence.underflow_steps, 745);
  EXPECT_FALSE(evidence.fails);
  EXPECT_EQ(evidence.verdict, Verdict::kReproduced);
  // Two of three fits without a finite NLL: the method fails as well.
  results.experiments[0].estimates[0].nll = std::nullopt;
  results.experiments[0].estimates[1].nll = std::numeric_limits<double>::infinity();
  evidence = judge_likelihood_underflow(results);
  EXPECT_EQ(evidence.finite, 1);
  EXPECT_TRUE(evidence.fails);
  EXPECT_EQ(evidence.verdict, Verdict::kReproduced);
}

}  // namespace
}  // namespace abcirl
