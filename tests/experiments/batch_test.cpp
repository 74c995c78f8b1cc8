#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/results/experiment_table.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;

ExperimentConfig small_config() {
  return parse_experiment_config(R"({
    "name": "small",
    "ais": [{"sigma": 0.55, "alpha": 0.72}, {"sigma": 1.0, "alpha": 0.75}],
    "obstacle_sets": [1, 2],
    "max_transitions": 120,
    "secondary": {"alpha": 1.0},
    "snapshot_steps": [5, 6]
  })",
                                 "small.json");
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  const auto left = testing::files_under(a, "timings.csv.zst");
  const auto right = testing::files_under(b, "timings.csv.zst");
  ASSERT_FALSE(left.empty());
  ASSERT_EQ(left.size(), right.size());
  for (const auto& [path, text] : left) {
    ASSERT_TRUE(right.count(path)) << path;
    EXPECT_TRUE(right.at(path) == text) << path << " differs";
  }
}

TEST(Batch, OutputIsByteIdenticalForOneAndTwoThreads) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = small_config();
  ExecutionOptions one;
  ExecutionOptions two;
  two.threads = 2;
  run_experiment(config, folder.path() / "one", {}, one);
  run_experiment(config, folder.path() / "two", {}, two);
  expect_same_files(folder.path() / "one" / "small", folder.path() / "two" / "small");
  // Each table once: in every run folder, never repeated at the experiment level.
  for (const std::string& table : batch_tables()) {
    EXPECT_TRUE(fs::exists(folder.path() / "one/small/runs/ai1-set01" / table_file_name(table)))
        << table;
    EXPECT_FALSE(fs::exists(folder.path() / "one" / "small" / table_file_name(table))) << table;
    EXPECT_FALSE(fs::exists(folder.path() / "one" / "small" / (table + ".csv"))) << table;
  }
  EXPECT_TRUE(fs::exists(folder.path() / "one" / "small" / "held_out.csv.zst"));
  EXPECT_TRUE(fs::exists(folder.path() / "one" / "small" / "experiment.json"));
  EXPECT_TRUE(fs::exists(folder.path() / "one/small/runs/ai1-set01/steps"));
  EXPECT_FALSE(fs::exists(folder.path() / "one/small/runs/ai1-set02/steps"));  // set 1 only
}

TEST(Batch, ThreeShardsMergedEqualOneUnshardedRun) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = small_config();
  run_experiment(config, folder.path() / "whole", {}, {});
  std::vector<fs::path> shards;
  for (int k = 1; k <= 3; ++k) {
    ExecutionOptions options;
    options.shard = {k, 3};
    const fs::path out = folder.path() / ("shard" + std::to_string(k));
    const BatchReport report = run_experiment(config, out, {}, options);
    EXPECT_FALSE(report.assembled);
    EXPECT_EQ(report.computed + report.other_shards, 4);
    shards.push_back(out / "small");
  }
  merge_results(shards, folder.path() / "merged");
  expect_same_files(folder.path() / "whole" / "small", folder.path() / "merged");
}

TEST(Batch, ARerunReusesFinishedRunsAndChangesNothing) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = small_config();
  run_experiment(config, folder.path(), {}, {});
  const auto before = testing::files_under(folder.path(), "timings.csv.zst");
  fs::remove_all(folder.path() / "small" / "runs" / "ai2-set01");  // as if never finished
  const BatchReport report = run_experiment(config, folder.path(), {}, {});
  EXPECT_EQ(report.reused, 3);
  EXPECT_EQ(report.computed, 1);
  EXPECT_EQ(testing::files_under(folder.path(), "timings.csv.zst"), before);
}

// A rerun with another configuration keeps the old sidecar and experiment-level tables until the
// new ones are complete: a rerun that stops early (here: a shard, which never assembles; an
// interrupt or a full disk would do the same) leaves a folder that readers refuse, naming the
// replaced run, rather than one that mixes two batches.
TEST(Batch, ARerunWithAnotherConfigKeepsTheOldSidecarUntilTheNewRunsAreComplete) {
  testing::TemporaryFolder folder;
  run_experiment(small_config(), folder.path(), {}, {});
  const fs::path out = folder.path() / "small";
  ASSERT_TRUE(fs::exists(out / "experiment.json"));
  const std::string old_held_out = read_file(out / "held_out.csv.zst");
  const std::string old_sidecar = read_file(out / "experiment.json");
  ExperimentConfig changed = small_config();
  changed.world.max_transitions = 100;
  ExecutionOptions first_half;
  first_half.shard = {1, 2};
  const BatchReport report = run_experiment(changed, folder.path(), {}, first_half);
  EXPECT_EQ(report.computed, 2);
  EXPECT_EQ(read_file(out / "experiment.json"), old_sidecar);
  EXPECT_EQ(read_file(out / "held_out.csv.zst"), old_held_out);
  const std::string refused = testing::input_error_of([&] { read_run_tables(out, "r2.csv"); });
  EXPECT_NE(refused.find("runs/ai1-set01/run.json: checksum"), std::string::npos) << refused;
  // The whole rerun completes the folder; the same configuration again keeps its tables.
  run_experiment(changed, folder.path(), {}, {});
  EXPECT_NE(read_file(out / "experiment.json"), old_sidecar);
  EXPECT_NO_THROW(read_run_tables(out, "r2.csv"));
  const auto before = testing::files_under(out, "timings.csv.zst");
  run_experiment(changed, folder.path(), {}, first_half);
  EXPECT_EQ(testing::files_under(out, "timings.csv.zst"), before);
}

// The ablations' rows of attribution.csv describe their own fits, which must outlive the rows
// until the table is written: the fixed rule's dwell summary is its 10 steps, on every run and
// whatever the thread count.
TEST(Batch, AblationRowsDescribeTheirOwnFits) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = parse_experiment_config(R"({
    "name": "ablations", "ais": [{"sigma": 0.55, "alpha": 0.72}], "obstacle_sets": [1, 2],
    "max_transitions": 300, "pooled_mle": false, "methods": ["grid/exponential"],
    "secondary": {"alpha": 1.0, "trigger_distance": 1.0, "engaged_steps": 10},
    "switching": {"models": ["fixed"], "ablations": true}})",
                                                          "ablations.json");
  ExecutionOptions two;
  two.threads = 2;
  run_experiment(config, folder.path() / "one", {}, {});
  run_experiment(config, folder.path() / "two", {}, two);
  const fs::path out = folder.path() / "one" / "ablations";
  EXPECT_EQ(experiment_table_text(out, "attribution"),
            experiment_table_text(folder.path() / "two" / "ablations", "attribution"));
  const CsvTable table = read_run_tables(out, "attribution.csv");
  int fixed_ablations = 0;
  for (const CsvRow& row : table.rows()) {
    if (row.text(table.column("role")) != "ablation" || row.text(table.column("rule")) != "fixed") {
      continue;
    }
    ++fixed_ablations;
    for (const char* column : {"dwell_mean", "dwell_q10", "dwell_q90"}) {
      EXPECT_EQ(row.number(table.column(column)), 10.0) << column << " " << row.where(0);
    }
    EXPECT_EQ(row.number(table.column("dwell_sd")), 0.0) << row.where(0);
  }
  EXPECT_EQ(fixed_ablations, 2 * 3);  // trigger 0.8, 1.2 and off, on each of the two runs
}

TEST(Batch, MergeRefusesMissingRuns) {
  testing::TemporaryFolder folder;
  ExecutionOptions options;
  options.shard = {1, 2};
  run_experiment(small_config(), folder.path(), {}, options);
  EXPECT_THROW(merge_results({folder.path() / "small"}, folder.path() / "merged"), InputError);
  EXPECT_FALSE(fs::exists(folder.path() / "merged" / "held_out.csv.zst"));
  EXPECT_FALSE(fs::exists(folder.path() / "merged" / "experiment.json"));
}

TEST(Batch, ShardFlagsAreValidated) {
  EXPECT_EQ(parse_shard("2/3").index, 2);
  EXPECT_THROW(parse_shard("0/3"), InputError);
  EXPECT_THROW(parse_shard("4/3"), InputError);
  EXPECT_THROW(parse_shard("1-3"), InputError);
  EXPECT_THROW(parse_shard("a/b"), InputError);
}

TEST(Batch, InferOnASimulatedTrajectoryMatchesTheExperimentsOwnResults) {
  testing::TemporaryFolder folder;
  ExperimentConfig config = small_config();
  run_experiment(config, folder.path() / "sim", {PerStepOutput::kAll, false}, {});
  const fs::path run = folder.path() / "sim/small/runs/ai1-set02";
  InferRequest request;
  request.methods = method_labels(config.methods);
  infer_trajectories({{run / "trajectory.transitions.csv", run / "trajectory.obstacles.csv"}},
                     request, folder.path() / "infer", {PerStepOutput::kAll, false}, {});
  // Same steps, same methods: identical per-step results.
  for (const auto& entry : fs::directory_iterator(run / "steps")) {
    EXPECT_EQ(read_file(entry.path()),
              read_file(folder.path() / "infer/runs/trajectory/steps" / entry.path().filename()))
        << entry.path();
  }
}

// held_out.csv: a method fitted on the first half of an AI's runs (set 1 of sets 1-2): theta is
// the componentwise median of its training estimates, its kernel keeps its gamma; its forecasts
// are scored on every step of the other half. The oracle and the true controller take their
// temperature from the training runs; the uniform and prior-predictive baselines copy the test
// run's scores.csv.
TEST(Batch, HeldOutFitsOnTheFirstHalfAndScoresTheRest) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = parse_experiment_config(R"({
    "name": "held",
    "ais": [{"sigma": 0.55, "alpha": 0.72}],
    "obstacle_sets": [1, 2],
    "max_transitions": 60,
    "methods": ["grid/exponential:gamma=10"],
    "pooled_mle": false
  })",
                                                          "held.json");
  run_experiment(config, folder.path(), {}, {});
  const fs::path root = folder.path() / "held";
  const CsvTable held = CsvTable::read(root / "held_out.csv");
  const CsvTable estimates = CsvTable::read(root / "runs" / "ai1-set01" / "estimates.csv");
  const CsvTable training = CsvTable::read(root / "runs" / "ai1-set01" / "scores.csv");
  const CsvTable scores = CsvTable::read(root / "runs" / "ai1-set02" / "scores.csv");
  ASSERT_FALSE(held.rows().empty());
  int method_rows = 0, fitted_baselines = 0, copied_baselines = 0;
  for (const CsvRow& row : held.rows()) {
    EXPECT_EQ(row.text(held.column("set")), "2") << "only the test half is scored";
    const std::string& method = row.text(held.column("method"));
    const std::string& subset = row.text(held.column("subset"));
    EXPECT_EQ(row.integer(held.column("n_steps")), 60);
    const double log_score = row.number(held.column("log_score"));
    EXPECT_LT(log_score, 0.0);
    EXPECT_GT(log_score, -std::log(360.0) - 10.0);
    if (method == "grid/exponential:gamma=10") {
      ++method_rows;
      EXPECT_EQ(row.text(held.column("train_sets")), "1");
      EXPECT_EQ(row.text(held.column("temperature")), "10");
      for (const CsvRow& estimate : estimates.rows()) {
        if (estimate.text(estimates.column("subset")) != subset) continue;
        EXPECT_EQ(row.text(held.column("sigma")), estimate.text(estimates.column("sigma")));
        EXPECT_EQ(row.text(held.column("alpha")), estimate.text(estimates.column("alpha")));
      }
    } else if (method == "oracle-plug-in" || method == "true-controller") {
      ++fitted_baselines;
      for (const CsvRow& score : training.rows()) {
        if (score.text(training.column("method")) == method &&
            score.text(training.column("subset")) == subset) {
          EXPECT_EQ(row.text(held.column("temperature")),
                    score.text(training.column("temperature")));
        }
      }
    } else {
      ++copied_baselines;
      EXPECT_EQ(row.text(held.column("train_sets")), "none");
      bool copied = false;
      for (const CsvRow& score : scores.rows()) {
        if (score.text(scores.column("method")) == method &&
            score.text(scores.column("subset")) == subset) {
          copied = score.text(scores.column("log_score")) == row.text(held.column("log_score"));
        }
      }
      EXPECT_TRUE(copied) << method << " " << subset;
    }
  }
  EXPECT_EQ(method_rows, 2);       // all and primary (no secondary controller)
  EXPECT_EQ(fitted_baselines, 4);  // oracle-plug-in and true-controller, all and primary
  EXPECT_EQ(copied_baselines, 4);  // uniform-heading and prior-predictive
}

// Recorded data without labels (docs/formats.md): the switching fit is the same as on the
// labelled run (it never reads them), attribution.csv has no scores, and with inferred
// controllers the per-controller tables count the inferred labels.
TEST(Batch, InferWithoutLabelsUsesTheSwitchingFit) {
  testing::TemporaryFolder folder;
  ExperimentConfig config = small_config();
  run_experiment(config, folder.path() / "sim", {PerStepOutput::kAll, false}, {});
  const fs::path run = folder.path() / "sim/small/runs/ai1-set02";
  // The transitions without their last column (controller).
  std::string unlabelled;
  {
    const std::string text = read_text(run / "trajectory.transitions.csv");
    std::size_t begin = 0;
    while (begin < text.size()) {
      const std::size_t end = text.find('\n', begin);
      const std::string line = text.substr(begin, end - begin);
      unlabelled += (line.starts_with("#") ? line : line.substr(0, line.rfind(','))) + "\n";
      begin = end + 1;
    }
  }
  write_file_atomically(folder.path() / "human.transitions.csv", unlabelled);
  write_file_atomically(folder.path() / "human.obstacles.csv",
                        read_text(run / "trajectory.obstacles.csv"));
  InferRequest request;
  request.methods = method_labels(config.methods);
  request.pooled_mle = false;
  request.inferred_controllers = true;
  infer_trajectories(
      {{folder.path() / "human.transitions.csv", folder.path() / "human.obstacles.csv"}}, request,
      folder.path() / "infer", {PerStepOutput::kAll, false}, {});
  const std::string attribution = experiment_table_text(folder.path() / "infer", "attribution");
  EXPECT_NE(attribution.find("no recorded labels"), std::string::npos) << attribution;
  const CsvTable labelled = CsvTable::read(run / "switching.csv");
  const CsvTable inferred = CsvTable::read(folder.path() / "infer/runs/human/switching.csv");
  ASSERT_EQ(labelled.rows().size(), inferred.rows().size());
  long long inferred_primary = 0;
  for (std::size_t k = 0; k < inferred.rows().size(); ++k) {
    EXPECT_EQ(inferred.rows()[k].text(1), "unknown");
    EXPECT_EQ(inferred.rows()[k].text(2), labelled.rows()[k].text(2)) << "step " << k;
    EXPECT_EQ(inferred.rows()[k].text(3), labelled.rows()[k].text(3)) << "step " << k;
    inferred_primary += inferred.rows()[k].text(3) == "primary" ? 1 : 0;
  }
  const CsvTable r2 = read_run_tables(folder.path() / "infer", "r2.csv");
  bool found = false;
  for (const CsvRow& row : r2.rows()) {
    if (row.text(r2.column("subset")) != "primary") continue;
    if (row.text(r2.column("predictor")) != "map") continue;
    EXPECT_EQ(row.integer(r2.column("n_steps")), inferred_primary);
    found = true;
  }
  EXPECT_TRUE(found);
}

// Item: AI (1.0, 0.75) and AI (0.55, 0.72) on sets [2, 1], 120 steps, grid/gaussian: the pooled
// MLE polish of run ai2-set01 stopped "roundoff-limited", and that one fit made the whole batch
// exit 4 naming no run. NLopt's point is now kept with its status once checked against the
// scan, and a fit that does fail is written n/a with the run named (a warning), the batch
// complete.
TEST(Batch, OneFitDoesNotAbortTheBatch) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = parse_experiment_config(R"({"name": "fits",
    "ais": [{"sigma": 1.0, "alpha": 0.75}, {"sigma": 0.55, "alpha": 0.72}],
    "obstacle_sets": [2, 1], "max_transitions": 120, "methods": ["grid/gaussian"]})",
                                                          "fits.json");
  const BatchReport report = run_experiment(config, folder.path(), {}, {});
  EXPECT_EQ(report.computed, 4);
  const CsvTable estimates = read_run_tables(folder.path() / "fits", "estimates.csv");
  int fits = 0;
  for (const CsvRow& row : estimates.rows()) {
    if (row.text(estimates.column("method")) != "mle") continue;
    ++fits;
    const std::string status = row.text(estimates.column("status"));
    if (status == "failed") {
      EXPECT_EQ(row.text(estimates.column("sigma")), "n/a");
      EXPECT_FALSE(row.text(estimates.column("note")).empty());
      continue;
    }
    // The optimum beats every scanned sigma, whichever basin won and however it stopped.
    EXPECT_LE(row.number(estimates.column("profile_gap")), 1e-9) << status;
    // The 95% profile interval, where the fit has one, holds the optimum.
    if (row.text(estimates.column("profile_lower_sigma")) != "n/a") {
      EXPECT_LE(row.number(estimates.column("profile_lower_sigma")),
                row.number(estimates.column("sigma")));
      EXPECT_GE(row.number(estimates.column("profile_upper_sigma")),
                row.number(estimates.column("sigma")));
    }
  }
  EXPECT_EQ(fits, 8);  // all and primary of each run
  // Since the scan runs in single precision and certifies its near-optimal points exactly,
  // this config's polish no longer stops roundoff-limited, so no note is expected here.
}

}  // namespace
}  // namespace abcirl
