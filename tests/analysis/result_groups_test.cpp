#include <gtest/gtest.h>

#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

R2Record r2_row(int ai, long long set, const std::string& method, const std::string& subset,
                std::optional<double> r2, const std::string& predictor = kMainPredictor) {
  R2Record row;
  row.ai = ai;
  row.set = set;
  row.method = method;
  row.subset = subset;
  row.n_steps = 10;
  row.predictor = predictor;
  row.r2 = r2;
  return row;
}

TEST(ResultGroups, PosteriorMethodsFollowTheSetOrderAndLeaveOutEstimateOnlyMethods) {
  ResultSet results;
  results.methods = {"mle", "grid/b", "grid/a"};
  ExperimentResults experiment;
  experiment.methods = results.methods;
  experiment.r2 = {r2_row(1, 1, "grid/a", "all", 0.1), r2_row(1, 1, "grid/b", "all", 0.2)};
  EstimateRecord estimate;
  estimate.method = "mle";
  experiment.estimates = {estimate};
  results.experiments = {experiment};
  EXPECT_EQ(posterior_methods(results), (std::vector<std::string>{"grid/b", "grid/a"}));
  EXPECT_EQ(posterior_methods(results.experiments[0]),
            (std::vector<std::string>{"grid/b", "grid/a"}));
  EXPECT_EQ(estimate_methods(results), (std::vector<std::string>{"mle"}));
}

TEST(ResultGroups, R2ValuesOfEveryAiFollowTheExperimentsAiOrder) {
  ExperimentResults experiment;
  experiment.ais = {2, 1};
  experiment.r2 = {r2_row(1, 1, "m", "primary", 0.1), r2_row(2, 1, "m", "primary", 0.2),
                   r2_row(1, 2, "m", "primary", std::nullopt),
                   r2_row(1, 3, "m", "primary", 0.3, "map"), r2_row(1, 4, "m", "all", 0.4)};
  EXPECT_EQ(r2_values(experiment, 1, "m", "primary", kMainPredictor), std::vector<double>{0.1});
  EXPECT_EQ(r2_values_any_ai(experiment, 0, "m", "primary", kMainPredictor),
            (std::vector<double>{0.2, 0.1}));
  EXPECT_EQ(r2_values_any_ai(experiment, 2, "m", "primary", kMainPredictor),
            std::vector<double>{0.2});
  // Only subsets with a defined value count; "all" is not a controller subset.
  EXPECT_EQ(controller_subsets(experiment), std::vector<std::string>{"primary"});
}

TEST(ResultGroups, R2AgainstSharePairsRowsWithTheirRuns) {
  ExperimentResults experiment;
  experiment.ais = {1};
  RunRecord first, second;
  first.ai = second.ai = 1;
  first.set = 1;
  first.primary_share = 0.9;
  second.set = 2;
  second.primary_share = 0.7;
  experiment.runs = {first, second};
  // Set 3 has no run and the last row no value; the others keep the table order.
  experiment.r2 = {r2_row(1, 2, "m", "all", 0.5), r2_row(1, 3, "m", "all", 0.6),
                   r2_row(1, 1, "m", "all", 0.4), r2_row(1, 2, "m", "all", std::nullopt)};
  const SharePoints points = r2_against_share(experiment, 1, "m", "all", kMainPredictor);
  EXPECT_EQ(points.share, (std::vector<double>{0.7, 0.9}));
  EXPECT_EQ(points.r2, (std::vector<double>{0.5, 0.4}));
}

TEST(ResultGroups, DistributionRowsLeaveOutRunsWithoutSteps) {
  ExperimentResults experiment;
  EpsilonRecord with_steps, without_steps, other_ai;
  with_steps.ai = 1;
  with_steps.method = without_steps.method = other_ai.method = "m";
  with_steps.subset = without_steps.subset = other_ai.subset = "secondary";
  with_steps.n_steps = 4;
  without_steps.ai = 1;
  without_steps.n_steps = 0;
  other_ai.ai = 2;
  other_ai.n_steps = 1;
  experiment.epsilon = {with_steps, without_steps, other_ai};
  EXPECT_EQ(epsilon_rows(experiment, 1, "m", "secondary").size(), 1u);
  EXPECT_EQ(epsilon_rows(experiment, 0, "m", "secondary").size(), 2u);
  EXPECT_TRUE(epsilon_rows(experiment, 0, "m", "primary").empty());
  EXPECT_TRUE(in_group(other_ai, 0, "m", "secondary"));
  EXPECT_FALSE(in_group(other_ai, 1, "m", "secondary"));
}

}  // namespace
}  // namespace abcirl
