#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;

// Data from the RL controller itself (the `rl` demonstrator): the model every method fits,
// without noise, so the truth run forward must retrace the observed path exactly.
ExperimentConfig rl_config() {
  return parse_experiment_config(R"({
    "name": "loop",
    "kind": "sensitivity",
    "ais": [{"sigma": 0.55, "alpha": 0.72}],
    "demonstrators": [{"kind": "rl"}],
    "obstacle_sets": [1, 2, 3, 4],
    "max_transitions": 150,
    "methods": ["grid/exponential"],
    "closed_loop": {"seeds": 3},
    "identifiability": true
  })",
                                 "loop.json");
}

// One run of the experiment on one thread and one on two, shared by the tests.
class ClosedLoopCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new testing::TemporaryFolder();
    ExecutionOptions two;
    two.threads = 2;
    run_experiment(rl_config(), folder_->path() / "one", {}, {});
    run_experiment(rl_config(), folder_->path() / "two", {}, two);
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static fs::path path() { return folder_->path(); }
  static testing::TemporaryFolder* folder_;
};

testing::TemporaryFolder* ClosedLoopCheck::folder_ = nullptr;

TEST_F(ClosedLoopCheck, TheTruthRetracesTheRlDemonstratorsPathOnEveryTestRun) {
  const fs::path root = path() / "one" / "loop";
  for (const char* table : {"held_out_closed_loop.csv", "closed_loop_paths.csv"}) {
    EXPECT_EQ(read_text(root / table), read_text(path() / "two" / "loop" / table)) << table;
  }
  const CsvTable table = CsvTable::read(root / "held_out_closed_loop.csv");
  const auto text = [&](const CsvRow& row, const char* column) {
    return row.text(table.column(column));
  };
  std::map<std::string, std::string> observed_goals, observed_first;
  std::set<std::string> sets, policies;
  int truths = 0;
  for (const CsvRow& row : table.rows()) {
    const std::string set = text(row, "set");
    sets.insert(set);
    const std::string method = text(row, "method"), policy = text(row, "policy");
    policies.insert(method + "/" + policy);
    if (method == "demonstrator") {
      observed_goals[set] = text(row, "goals_collected");
      observed_first[set] = text(row, "first_goal_steps");
    } else if (method == "true-theta" && policy == "rl") {
      ++truths;
      EXPECT_EQ(text(row, "distance_100"), "0") << "set " << set;
      EXPECT_EQ(text(row, "distance_500"), "n/a") << "set " << set;  // a 150-step run
      EXPECT_EQ(text(row, "goals_collected"), observed_goals.at(set));
      EXPECT_EQ(text(row, "first_goal_steps"), observed_first.at(set));
      EXPECT_EQ(text(row, "seeds"), "1");
    } else if (policy == "lmdp") {
      EXPECT_EQ(text(row, "seeds"), "3");
      EXPECT_NE(text(row, "beta"), "n/a");
    }
  }
  EXPECT_EQ(sets, (std::set<std::string>{"3", "4"}));  // fitted on sets 1-2, tested on 3-4
  EXPECT_EQ(truths, 2);
  for (const char* expected : {"demonstrator/observed", "true-theta/rl",
                               "grid/exponential:gamma=10/rl", "mle/rl", "mle/lmdp"}) {
    EXPECT_TRUE(policies.count(expected)) << expected;
  }
  EXPECT_FALSE(policies.count("true-theta/lmdp"));  // only a fit with a beta has an LMDP
  const CsvTable paths = CsvTable::read(root / "closed_loop_paths.csv");
  std::set<std::string> selections;
  for (const CsvRow& row : paths.rows()) selections.insert(row.text(paths.column("selection")));
  EXPECT_EQ(selections, (std::set<std::string>{"typical", "worst"}));
}

// Set 1 of the AI gets the profile NLL over the 140 cells and the run-level posterior of each
// method; the other runs get none.
TEST_F(ClosedLoopCheck, IdentifiabilityTablesCoverTheGridOfTheFirstRunOnly) {
  const fs::path root = path() / "one" / "loop";
  const CsvTable profile = read_run_tables(root, "profile.csv");
  ASSERT_EQ(profile.rows().size(), 140u);
  double lowest = INFINITY;
  double best_sigma = 0.0, best_alpha = 0.0;
  for (const CsvRow& row : profile.rows()) {
    EXPECT_EQ(row.text(profile.column("set")), "1");
    const double nll = row.number(profile.column("nll"));
    if (nll < lowest) {
      lowest = nll;
      best_sigma = row.number(profile.column("sigma"));
      best_alpha = row.number(profile.column("alpha"));
    }
  }
  // Noise-free RL data: the lowest cell is one of those next to the truth (0.55, 0.72).
  EXPECT_LE(std::abs(best_sigma - 0.55), 0.1 + 1e-9);
  EXPECT_LE(std::abs(best_alpha - 0.72), 0.1 + 1e-9);
  const CsvTable posteriors = read_run_tables(root, "run_posteriors.csv");
  ASSERT_EQ(posteriors.rows().size(), 140u);
  double total = 0.0;
  for (const CsvRow& row : posteriors.rows()) {
    total += std::exp(row.number(posteriors.column("log_posterior")));
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
}

// `abcirl infer` runs each method's own estimate forward on the trajectory (in sample), unless
// told not to.
TEST_F(ClosedLoopCheck, InferChecksEveryMethodsOwnEstimateUnlessToldNotTo) {
  testing::TemporaryFolder folder;
  const fs::path run = path() / "one/loop/runs/rl-ai1-set02";
  const TrajectoryFiles files{run / "trajectory.transitions.csv", run / "trajectory.obstacles.csv"};
  InferRequest request;
  request.methods = {"grid/exponential"};
  request.closed_loop_seeds = 2;
  infer_trajectories({files}, request, folder.path() / "infer", {}, {});
  const CsvTable table = read_run_tables(folder.path() / "infer", "closed_loop.csv");
  std::set<std::string> rows;
  for (const CsvRow& row : table.rows()) {
    const std::string method = row.text(table.column("method"));
    rows.insert(method + "/" + row.text(table.column("policy")) + "/" +
                row.text(table.column("seeds")));
    if (method != "demonstrator") {
      EXPECT_EQ(row.text(table.column("train_sets")), "own");
    }
  }
  EXPECT_EQ(rows,
            (std::set<std::string>{"demonstrator/observed/1", "grid/exponential:gamma=10/rl/1",
                                   "mle/rl/1", "mle/lmdp/2"}));
  request.closed_loop = false;
  infer_trajectories({files}, request, folder.path() / "quiet", {}, {});
  EXPECT_TRUE(read_run_tables(folder.path() / "quiet", "closed_loop.csv").rows().empty());
}

}  // namespace
}  // namespace abcirl
