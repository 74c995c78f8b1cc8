#include <map>

#include <gtest/gtest.h>

#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

ScoreRecord score_row(int ai, long long set, const std::string& method,
                      std::optional<double> log_score, std::optional<double> crps) {
  ScoreRecord row;
  row.ai = ai;
  row.set = set;
  row.method = method;
  row.subset = "all";
  row.n_steps = 10;
  row.log_score = log_score;
  row.crps = crps;
  return row;
}

TEST(MethodComparison, MetricByRunReadsItsColumnAndLeavesOutMissingValues) {
  ExperimentResults experiment;
  experiment.scores = {score_row(1, 1, "a", -1.0, 10.0), score_row(1, 2, "a", std::nullopt, 20.0),
                       score_row(2, 1, "a", -3.0, 30.0), score_row(1, 1, "b", -9.0, 90.0)};
  const auto log_scores = metric_by_run(experiment, 0, "a", "all", Metric::kLogScore);
  EXPECT_EQ(log_scores.size(), 2u);
  EXPECT_EQ(log_scores.at({2, 1}), -3.0);
  const auto errors = metric_by_run(experiment, 1, "a", "all", Metric::kCrps);
  EXPECT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors.at({1, 2}), 20.0);
  EXPECT_TRUE(metric_by_run(experiment, 0, "a", "primary", Metric::kLogScore).empty());
  EXPECT_EQ(scored_methods(experiment, Metric::kLogScore), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(higher_is_better(Metric::kLogScore));
  EXPECT_FALSE(higher_is_better(Metric::kHeldOutCrps));
}

TEST(MethodComparison, R2IsThePredictiveModePredictors) {
  ExperimentResults experiment;
  R2Record mode, map;
  mode.ai = map.ai = 1;
  mode.set = map.set = 1;
  mode.method = map.method = "a";
  mode.subset = map.subset = "primary";
  mode.predictor = kMainPredictor;
  mode.r2 = 0.4;
  map.predictor = "map";
  map.r2 = 0.9;
  experiment.r2 = {map, mode};
  const auto values = metric_by_run(experiment, 0, "a", "primary", Metric::kR2);
  ASSERT_EQ(values.size(), 1u);
  EXPECT_EQ(values.begin()->second, 0.4);
}

TEST(MethodComparison, PairsRunsOfTheSameExperimentAiAndSetOnly) {
  // Two experiments with the same runs: four pairs, not two; set 3 has only method a.
  ExperimentResults first, second;
  for (ExperimentResults* experiment : {&first, &second}) {
    experiment->scores = {
        score_row(1, 1, "a", 1.0, std::nullopt), score_row(1, 2, "a", 2.0, std::nullopt),
        score_row(1, 3, "a", 100.0, std::nullopt), score_row(1, 1, "b", 0.5, std::nullopt),
        score_row(1, 2, "b", 1.5, std::nullopt)};
  }
  const auto difference = compare_methods({&first, &second}, 0, "a", "b", "all", Metric::kLogScore);
  ASSERT_TRUE(difference.has_value());
  EXPECT_EQ(difference->pairs, 4);
  EXPECT_DOUBLE_EQ(difference->median_difference, 0.5);
  EXPECT_DOUBLE_EQ(difference->low, 0.5);
  EXPECT_DOUBLE_EQ(difference->high, 0.5);
  EXPECT_FALSE(compare_methods({&first}, 0, "a", "c", "all", Metric::kLogScore).has_value());
}

TEST(MethodComparison, PairedByKeyUsesTheCommonKeysInKeyOrder) {
  const std::map<int, double> a = {{1, 3.0}, {2, 5.0}, {4, 9.0}};
  const std::map<int, double> b = {{2, 1.0}, {3, 7.0}, {4, 2.0}};
  const auto set_of = [](int key) { return static_cast<long long>(key); };
  const auto difference = paired_by_key(a, b, set_of);
  ASSERT_TRUE(difference.has_value());
  EXPECT_EQ(difference->pairs, 2);
  EXPECT_DOUBLE_EQ(difference->median_a, 7.0);
  EXPECT_DOUBLE_EQ(difference->median_b, 1.5);
  EXPECT_DOUBLE_EQ(difference->median_difference, 5.5);
  EXPECT_FALSE(paired_by_key(a, std::map<int, double>{{7, 1.0}}, set_of).has_value());
}

TEST(MethodComparison, DirectionsAndTheBestMethodOverRuns) {
  ExperimentResults experiment;
  // Per set: a beats u by 1, b ties with it (differences -1 and +1), c loses by 2; d has no run
  // in common with u.
  for (long long set = 1; set <= 4; ++set) {
    const double u = static_cast<double>(set);
    experiment.scores.push_back(score_row(1, set, "u", u, 10.0));
    experiment.scores.push_back(score_row(1, set, "a", u + 1.0, 5.0));
    experiment.scores.push_back(score_row(1, set, "b", u + (set % 2 == 0 ? 1.0 : -1.0), 1.0));
    experiment.scores.push_back(score_row(1, set, "c", u - 2.0, 20.0));
    experiment.scores.push_back(score_row(1, set + 10, "d", 100.0, 0.5));
  }
  const std::vector<const ExperimentResults*> experiments = {&experiment};
  const DirectionCounts counts =
      count_directions(experiments, {"a", "b", "c", "d"}, "u", "all", Metric::kLogScore);
  EXPECT_EQ(counts.higher, 1);
  EXPECT_EQ(counts.no_difference, 1);
  EXPECT_EQ(counts.lower, 1);
  // The highest median log score, and the lowest median CRPS.
  EXPECT_EQ(best_method(experiments, {"a", "b", "c"}, "all", Metric::kLogScore), "a");
  EXPECT_EQ(best_method(experiments, {"a", "b", "c", "d"}, "all", Metric::kCrps), "d");
  EXPECT_EQ(best_method(experiments, {"missing"}, "all", Metric::kLogScore), "");
}

// Noisy paired scores of methods a and b on 10 obstacle sets of AI 1, each run's trajectory
// named by `checksum_prefix` and its set.
ExperimentResults noisy_experiment(const std::string& checksum_prefix) {
  ExperimentResults experiment;
  for (long long set = 1; set <= 10; ++set) {
    const double noise = static_cast<double>((set * 7919) % 13) / 13.0 - 0.5;
    experiment.scores.push_back(score_row(1, set, "a", 1.0 + noise, std::nullopt));
    experiment.scores.push_back(score_row(1, set, "b", 0.8, std::nullopt));
    RunRecord run;
    run.ai = 1;
    run.set = set;
    run.trajectory_checksum = checksum_prefix.empty() ? "" : checksum_prefix + std::to_string(set);
    experiment.runs.push_back(run);
  }
  return experiment;
}

// A second experiment whose runs repeat the first's trajectories (AI 2's, whose secondary
// never engages) adds no evidence: the interval does not shrink. Without the trajectories'
// checksums the copies would count as new runs and it would.
TEST(MethodComparison, RepeatedTrajectoriesDoNotShrinkTheInterval) {
  const ExperimentResults first = noisy_experiment("trajectory-");
  const ExperimentResults copy = noisy_experiment("trajectory-");
  const auto alone = compare_methods({&first}, 0, "a", "b", "all", Metric::kLogScore);
  const auto both = compare_methods({&first, &copy}, 0, "a", "b", "all", Metric::kLogScore);
  ASSERT_TRUE(alone && both);
  EXPECT_EQ(both->pairs, alone->pairs);
  EXPECT_EQ(both->low, alone->low);
  EXPECT_EQ(both->high, alone->high);
  EXPECT_EQ(repeated_runs({&first, &copy}).size(), 10u);
  // Other trajectories on the same sets: still one cluster per set, so no narrower either.
  const ExperimentResults other = noisy_experiment("other-");
  const auto same_sets = compare_methods({&first, &other}, 0, "a", "b", "all", Metric::kLogScore);
  ASSERT_TRUE(same_sets);
  EXPECT_EQ(same_sets->pairs, 20);
  EXPECT_GE(same_sets->high - same_sets->low, alone->high - alone->low - 1e-12);
}

// The cluster bootstrap moves all pairs of a set together: four runs of one set that agree
// give the interval of one run per set, where resampling the runs as if independent would
// narrow it.
TEST(ClusteredMedianDifference, RunsOfOneSetMoveTogether) {
  std::vector<double> a, b, a4, b4;
  std::vector<long long> sets, sets4;
  for (long long set = 1; set <= 10; ++set) {
    const double value = static_cast<double>((set * 31) % 17);
    a.push_back(value);
    b.push_back(0.0);
    sets.push_back(set);
    for (int ai = 0; ai < 4; ++ai) {
      a4.push_back(value);
      b4.push_back(0.0);
      sets4.push_back(set);
    }
  }
  const PairedDifference one = clustered_median_difference(a, b, sets);
  const PairedDifference four = clustered_median_difference(a4, b4, sets4);
  EXPECT_EQ(four.low, one.low);
  EXPECT_EQ(four.high, one.high);
  EXPECT_EQ(one.low, paired_median_difference(a, b).low);  // one pair per cluster
  const PairedDifference naive = paired_median_difference(a4, b4);
  EXPECT_LT(naive.high - naive.low, four.high - four.low);
}

}  // namespace
}  // namespace abcirl
