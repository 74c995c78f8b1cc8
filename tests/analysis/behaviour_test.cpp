#include <cmath>

#include <gtest/gtest.h>

#include <abcirl/analysis/closed_loop_summary.h>
#include <abcirl/analysis/identifiability.h>
#include <abcirl/analysis/run_length.h>

namespace abcirl {
namespace {

// Runs of one cluster move together: two clusters of very different means give an interval
// spanning both (resampling runs as independent would give a far narrower one).
TEST(ClusterBootstrap, ResamplesWholeClustersAndCoversTheirMeans) {
  const std::vector<double> values{1, 1, 1, 1, 5, 5, 5, 5};
  const std::vector<long long> sets{1, 1, 1, 1, 2, 2, 2, 2};
  const std::optional<ClusterMean> result = cluster_bootstrap_mean(values, sets);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->clusters, 2);
  EXPECT_EQ(result->values, 8);
  EXPECT_DOUBLE_EQ(result->mean, 3.0);
  // Each resample is all of set 1, all of set 2 or one of each: means 1, 3, 5 (1/4, 1/2, 1/4).
  EXPECT_DOUBLE_EQ(result->low, 1.0);
  EXPECT_DOUBLE_EQ(result->high, 5.0);
  // The same inputs, the same interval.
  EXPECT_DOUBLE_EQ(cluster_bootstrap_mean(values, sets)->low, result->low);
  EXPECT_FALSE(cluster_bootstrap_mean(std::vector<double>{}, std::vector<long long>{}));
  EXPECT_THROW(cluster_bootstrap_mean(values, std::vector<long long>{1}), std::invalid_argument);
}

ClosedLoopRecord record(int ai, long long set, const std::string& method, const std::string& policy,
                        double goals, std::optional<double> first, int first_seeds,
                        double collisions, std::optional<double> distance) {
  ClosedLoopRecord r;
  r.ai = ai;
  r.set = set;
  r.method = method;
  r.policy = policy;
  r.seeds = 1;
  r.steps = 600;
  r.goals_collected = goals;
  r.first_goal_steps = first;
  r.first_goal_seeds = first_seeds;
  r.collisions = collisions;
  r.distance_100 = distance;
  r.distance_500 = distance;
  return r;
}

TEST(ClosedLoopSummary, ModelsAreComparedWithTheDemonstratorOfTheSameRun) {
  const std::vector<ClosedLoopRecord> records{
      record(1, 6, "demonstrator", "observed", 3, 200, 1, 4, 0.0),
      record(1, 6, "mle", "rl", 2, 260, 1, 1, 2.0),
      record(1, 7, "demonstrator", "observed", 5, 180, 1, 0, 0.0),
      record(1, 7, "mle", "rl", 5, std::nullopt, 0, 2, 4.0),
  };
  const ClosedLoopSummary summary = summarize_closed_loop(records);
  ASSERT_EQ(summary.models.size(), 1u);
  const ClosedLoopRow& mle = summary.models.front();
  EXPECT_EQ(mle.runs, 2);
  EXPECT_DOUBLE_EQ(mle.goals->mean, -0.5);       // (2 - 3 + 5 - 5) / 2
  EXPECT_DOUBLE_EQ(mle.collisions->mean, -0.5);  // (1 - 4 + 2 - 0) / 2
  EXPECT_DOUBLE_EQ(mle.first_goal->mean, 60.0);  // set 7 never reached a goal
  EXPECT_EQ(mle.first_goal->values, 1);
  EXPECT_EQ(mle.first_goal_missed, 1);
  EXPECT_DOUBLE_EQ(mle.distance_500->mean, 3.0);
  EXPECT_EQ(summary.observed.runs, 2);
  EXPECT_DOUBLE_EQ(summary.observed.goals->mean, 4.0);
}

ExperimentResults profile_experiment() {
  ExperimentResults experiment;
  experiment.ais = {1};
  RunRecord run;
  run.ai = 1;
  run.set = 1;
  run.sigma = 0.52;
  run.alpha = 0.7;
  run.steps = 2000;
  experiment.runs = {run};
  // A ridge: NLL = 1000 (alpha - (0.2 + sigma))^2 + 10 (sigma - 0.5)^2 on a 0.1 grid.
  for (int s = 1; s <= 9; ++s) {
    for (int a = 1; a <= 9; ++a) {
      const double sigma = 0.1 * s, alpha = 0.1 * a;
      experiment.profiles.push_back(
          {1, 1, sigma, alpha, 1000.0,
           1000.0 * std::pow(alpha - 0.2 - sigma, 2) + 10.0 * std::pow(sigma - 0.5, 2)});
      experiment.run_posteriors.push_back(
          {1, 1, "m", sigma, alpha, s == 5 && a == 7 ? 0.0 : -50.0});
    }
  }
  return experiment;
}

TEST(Identifiability, FindsTheLowestCellTheRegionAndTheRidgesDirection) {
  const std::vector<Identifiability> findings = identifiability_of(profile_experiment());
  ASSERT_EQ(findings.size(), 1u);
  const Identifiability& f = findings.front();
  EXPECT_NEAR(f.best_sigma, 0.5, 1e-12);
  EXPECT_NEAR(f.best_alpha, 0.7, 1e-12);
  EXPECT_NEAR(f.truth_cell_gap, 0.0, 1e-9);  // the truth (0.52, 0.7) is nearest the best cell
  // Within 3 nats: the seven cells of the diagonal alpha = sigma + 0.2 (at most 10 x 0.4^2 =
  // 1.6 nats), nothing off it (1000 x 0.1^2 = 10 nats at least).
  EXPECT_EQ(f.region.cells, 7);
  EXPECT_NEAR(f.region.sigma_low, 0.1, 1e-12);
  EXPECT_NEAR(f.region.alpha_high, 0.9, 1e-12);
  ASSERT_TRUE(f.ridge_correlation);
  EXPECT_GT(*f.ridge_correlation, 0.9);  // alpha rises with sigma along the ridge
  EXPECT_NEAR(f.ridge_alpha_at_low_sigma, 0.3, 1e-12);
  ASSERT_EQ(f.posteriors.size(), 1u);
  EXPECT_NEAR(f.posteriors.front().mode_sigma, 0.5, 1e-12);
  EXPECT_FALSE(f.posteriors.front().correlation);  // one cell holds all but e^-50 x 80
}

TEST(RunLength, SlopesOnLogAxesAndWhereTheCurveFlattens) {
  std::vector<ExperimentResults> experiments(3);
  const std::vector<int> ns{100, 400, 1600};
  const std::vector<double> errors{0.4, 0.2, 0.18};  // slope -0.5, then -0.076: flat from 400
  std::vector<RunLengthInput> inputs;
  for (std::size_t k = 0; k < 3; ++k) {
    experiments[k].methods = {"mle"};
    EstimateRecord estimate;
    estimate.method = "mle";
    estimate.subset = "all";
    estimate.true_sigma = 0.5;
    estimate.true_alpha = 0.5;
    estimate.sigma = 0.5 + errors[k];
    estimate.alpha = 0.5;
    experiments[k].estimates = {estimate};
    inputs.push_back({ns[k], &experiments[k], {}});
  }
  std::swap(inputs[0], inputs[2]);  // any order of N
  const std::vector<RunLengthCurve> curves = run_length_curves(inputs);
  ASSERT_EQ(curves.size(), 1u);
  ASSERT_EQ(curves.front().slopes.size(), 2u);
  EXPECT_NEAR(*curves.front().slopes[0], -0.5, 1e-12);
  EXPECT_NEAR(*curves.front().slopes[1], std::log(0.9) / std::log(4.0), 1e-12);
  EXPECT_EQ(curves.front().flattens_from, 400);
  EXPECT_NEAR(*curves.front().points[0].error, 0.4, 1e-12);
}

}  // namespace
}  // namespace abcirl
