// Output safety of the experiment runner: no input or earlier result is lost, and repeated or
// concurrent runs stay correct (docs/formats.md, "What the runner refuses").
#include <map>
#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/results/experiment_table.h>
#include <abcirl/results/verified_files.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::input_error_of;

// One AI, two sets, 40 steps, one method: a few milliseconds a run.
ExperimentConfig tiny_config(const std::string& name = "tiny") {
  return parse_experiment_config(R"({"name": ")" + name + R"(",
    "ais": [{"sigma": 0.55, "alpha": 0.72}], "obstacle_sets": [1, 2], "max_transitions": 40,
    "pooled_mle": false, "methods": ["grid/exponential"]})",
                                 name + ".json");
}

// The experiment-level table and sidecar of `out`.
std::map<std::string, std::string> top_files(const fs::path& out) {
  std::map<std::string, std::string> files;
  for (const char* name : {"held_out.csv.zst", "experiment.json"}) {
    files[name] = read_file(out / name);
  }
  return files;
}

// A three-step trajectory (tests/data/fuzz) copied as <folder>/<name>.{transitions,obstacles}.csv.
TrajectoryFiles trajectory_named(const fs::path& folder, const std::string& name) {
  const TrajectoryFiles files{folder / (name + ".transitions.csv"),
                              folder / (name + ".obstacles.csv")};
  fs::create_directories(folder);
  fs::copy_file(testing::data_path("fuzz/trajectory/valid-transitions.csv"), files.transitions);
  fs::copy_file(testing::data_path("fuzz/trajectory/valid-initial-obstacles.csv"), files.obstacles);
  return files;
}

InferRequest one_method() {
  InferRequest request;
  request.methods = {"grid/exponential"};
  request.pooled_mle = false;
  return request;
}

// Item: a trajectory file named "..transitions.csv" named the run ".", and the staging commit
// removed <out>/runs/. -- with --out . the whole working directory.
TEST(Safety, TrajectoryNamesThatAreNotPlainNamesAreRefusedAndNothingIsRemoved) {
  testing::TemporaryFolder folder;
  const fs::path out = folder.path() / "out";
  fs::create_directories(out);
  write_file_atomically(out / "keep.txt", "a user's file");
  for (const std::string name : {".", "..", "a,b", "with space"}) {
    const TrajectoryFiles files =
        trajectory_named(folder.path() / "in" / std::to_string(name.size()), name);
    const std::string message =
        input_error_of([&] { infer_trajectories({files}, one_method(), out, {}, {}); });
    EXPECT_THAT(message, HasSubstr("'trajectory name' = '" + name + "'")) << message;
  }
  EXPECT_EQ(read_file(out / "keep.txt"), "a user's file");
  EXPECT_FALSE(fs::exists(out / "runs"));
}

TEST(Safety, InferNameAndConfigNameGoThroughTheSameCheck) {
  testing::TemporaryFolder folder;
  InferRequest request = one_method();
  request.name = "..";
  const TrajectoryFiles files = trajectory_named(folder.path(), "p7");
  EXPECT_THROW(infer_trajectories({files}, request, folder.path() / "out", {}, {}), UsageError);
  for (const std::string name : {"..", ".hidden", "a/b", "a\\nb"}) {
    EXPECT_THROW(tiny_config(name), InputError) << name;
  }
  EXPECT_THROW(tiny_config(std::string(101, 'x')), InputError);
  EXPECT_NO_THROW(tiny_config("pilot.2-b_c"));
}

// Item: infer --out into an experiment's folder replaced its tables and orphaned its runs.
TEST(Safety, AnotherBatchIsRefusedInAResultsFolderUnlessReplaceIsAsked) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path experiment = folder.path() / "tiny";
  const auto before = testing::files_under(experiment);
  const TrajectoryFiles files = trajectory_named(folder.path() / "in", "p7");
  try {
    infer_trajectories({files}, one_method(), experiment, {}, {});
    ADD_FAILURE() << "no UsageError";
  } catch (const UsageError& error) {
    EXPECT_THAT(error.what(), HasSubstr("holds the results of experiment 'tiny' with 2 runs"));
    EXPECT_THAT(error.what(), HasSubstr("--replace"));
  }
  EXPECT_EQ(testing::files_under(experiment), before);

  // Another run list of the same experiment is another batch too (it would orphan runs).
  ExperimentConfig more = tiny_config();
  more.obstacle_sets = {1, 2, 3};
  EXPECT_THROW(run_experiment(more, folder.path(), {}, {}), UsageError);
  EXPECT_EQ(testing::files_under(experiment), before);

  ExecutionOptions replace;
  replace.replace = true;
  infer_trajectories({files}, one_method(), experiment, {}, replace);
  EXPECT_TRUE(fs::exists(experiment / "runs" / "p7" / "run.json"));
  EXPECT_FALSE(fs::exists(experiment / "runs" / "ai1-set01"));  // the replaced batch's runs
  EXPECT_THAT(read_file(experiment / "experiment.json"), HasSubstr("\"kind\": \"infer\""));
}

TEST(Safety, TablesThatAbcirlDidNotWriteAreNotOverwritten) {
  testing::TemporaryFolder folder;
  write_file_atomically(folder.path() / "tiny" / "r2.csv", "my own table\n");
  EXPECT_THROW(run_experiment(tiny_config(), folder.path(), {}, {}), UsageError);
  EXPECT_EQ(read_file(folder.path() / "tiny" / "r2.csv"), "my own table\n");
}

// Item: a rerun with other output options deleted the old tables and sidecar before the new
// run was complete. The sidecar and experiment-level tables now stay until the new ones replace
// them; each run folder is replaced once its new run is in place.
TEST(Safety, OldTablesStayUntilTheNewOnesAreComplete) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {PerStepOutput::kNone, false}, {});
  const fs::path out = folder.path() / "tiny";
  const auto before = top_files(out);
  ExecutionOptions first_half;
  first_half.shard = {1, 2};
  const BatchReport report =
      run_experiment(tiny_config(), folder.path(), {PerStepOutput::kAll, false}, first_half);
  EXPECT_EQ(report.computed, 1);
  EXPECT_EQ(top_files(out), before);  // the old sidecar and held-out table
  // and a folder that readers refuse, naming the replaced run, rather than mix two batches
  EXPECT_THAT(input_error_of([&] { read_run_tables(out, "r2.csv"); }),
              HasSubstr("ai1-set01/run.json: checksum"));
  run_experiment(tiny_config(), folder.path(), {PerStepOutput::kAll, false}, {});
  EXPECT_NE(top_files(out).at("experiment.json"), before.at("experiment.json"));
  EXPECT_THAT(top_files(out).at("experiment.json"), HasSubstr("\"per_step\": \"all\""));
}

// Item: two configs with one seed twice ran the same run twice into one folder.
TEST(Safety, DuplicatesAreRefusedByValueAfterCanonicalisation) {
  const auto config = [](const std::string& fields) {
    return input_error_of([&] {
      parse_experiment_config(R"({"name": "d", "ais": [{"sigma": 0.55, "alpha": 0.72}],
        "max_transitions": 40, )" +
                                  fields + "}",
                              "d.json");
    });
  };
  EXPECT_THAT(config(R"("obstacle_sets": [1, 1, 2])"),
              HasSubstr("'obstacle_sets[1]' = 1: expected a seed not listed before"));
  EXPECT_THAT(config(R"("obstacle_sets": [1], "methods": ["grid/exponential",
                        "grid/exponential:gamma=10"])"),
              HasSubstr("'methods[1]'"));
  EXPECT_THAT(config(R"("obstacle_sets": [1], "methods": ["grid/exponential:gamma=10:gamma=20"])"),
              HasSubstr("each key once"));
  EXPECT_THAT(config(R"("obstacle_sets": [1], "max_transitions": 50)"),
              HasSubstr("key 'max_transitions' appears twice"));
  EXPECT_THAT(config(R"("obstacle_sets": [1], "secondary": {"alpha": 1, "alpha": 0.9})"),
              HasSubstr("key 'alpha' appears twice"));

  testing::TemporaryFolder folder;
  InferRequest request = one_method();
  request.methods = {"grid/exponential", "grid/exponential:gamma=10"};
  EXPECT_THROW(infer_trajectories({trajectory_named(folder.path(), "p7")}, request,
                                  folder.path() / "out", {}, {}),
               UsageError);
}

TEST(Safety, LimitsAreNamedAndInputSizesBounded) {
  EXPECT_THAT(input_error_of([] {
                parse_experiment_config(R"({"name": "d", "ais": [{"sigma": 0.55, "alpha": 0.72}],
                  "obstacle_sets": [1], "max_transitions": 10000001})",
                                        "d.json");
              }),
              HasSubstr("an integer N in [1, 10000000]"));
  // Item: a legal config with max_transitions 10^7 and alpha 1 (no goal ever reached) grew to
  // 4.9 GB; what a run must keep per step is bounded by a documented limit.
  EXPECT_THAT(input_error_of([] {
                parse_experiment_config(R"({"name": "d", "ais": [{"sigma": 0.55, "alpha": 1.0}],
                  "obstacle_sets": [1], "max_transitions": 10000000})",
                                        "d.json");
              }),
              HasSubstr("'max_transitions' = 10000000: expected at most 2"));
  EXPECT_NO_THROW(parse_experiment_config(R"({"name": "d", "ais": [{"sigma": 0.55, "alpha": 1.0}],
                  "obstacle_sets": [1], "max_transitions": 200000})",
                                          "d.json"));
  const std::string description(5000, 'x');
  EXPECT_THAT(input_error_of([&] {
                parse_experiment_config(R"({"name": "d", "description": ")" + description +
                                            R"(", "ais": [{"sigma": 0.55, "alpha": 0.72}],
                  "obstacle_sets": [1], "max_transitions": 40})",
                                        "d.json");
              }),
              HasSubstr("'description' = 5000 bytes: expected at most 4096 bytes"));
  testing::TemporaryFolder folder;
  // Item: the 1 MiB limit was checked on the file's size, not while reading: a link to
  // /dev/zero was read forever, a FIFO waited for a writer.
  fs::create_symlink("/dev/zero", folder.path() / "zero.json");
  EXPECT_THAT(input_error_of([&] { read_experiment_config(folder.path() / "zero.json"); }),
              HasSubstr("a character device: expected a regular file"));
  ASSERT_EQ(::mkfifo((folder.path() / "fifo.json").c_str(), 0600), 0);
  EXPECT_THAT(input_error_of([&] { read_experiment_config(folder.path() / "fifo.json"); }),
              HasSubstr("a FIFO (named pipe): expected a regular file"));
  write_file_atomically(folder.path() / "big.json", std::string(2 << 20, ' '));
  EXPECT_THAT(input_error_of([&] { read_experiment_config(folder.path() / "big.json"); }),
              HasSubstr("expected at most 1048576 bytes"));
}

// Item: reuse trusted run.json alone, so a truncated table was reused and spliced into the
// experiment tables, and an emptied one silently dropped its run.
TEST(Safety, ReuseVerifiesEveryFileAndRecomputesADamagedRun) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path out = folder.path() / "tiny";
  const std::string r2 = experiment_table_text(out, "r2");
  const fs::path truncated = out / "runs" / "ai1-set02" / "r2.csv.zst";
  const std::string text = read_file(truncated);
  write_file_atomically(truncated, text.substr(0, text.size() - 20));
  write_file_atomically(out / "runs" / "ai1-set01" / "epsilon.csv.zst", "");
  const BatchReport report = run_experiment(tiny_config(), folder.path(), {}, {});
  EXPECT_EQ(report.computed, 2);
  EXPECT_EQ(report.reused, 0);
  EXPECT_EQ(read_file(truncated), text);
  EXPECT_EQ(experiment_table_text(out, "r2"), r2);

  // merge refuses a damaged run, naming the file.
  write_file_atomically(truncated, text.substr(0, text.size() - 20));
  EXPECT_THAT(input_error_of([&] { merge_results({out}, folder.path() / "merged"); }),
              HasSubstr(truncated.string() + ": checksum"));
  EXPECT_FALSE(fs::exists(folder.path() / "merged" / "experiment.json"));
}

// Item: two processes on one results folder: the second failed renaming into place, or both.
TEST(Safety, AResultsFolderThatAnotherProcessIsWritingIsRefused) {
  testing::TemporaryFolder folder;
  fs::create_directories(folder.path() / "tiny");
  {
    const FolderLock other(folder.path() / "tiny", FolderLock::Mode::kExclusive);
    try {
      run_experiment(tiny_config(), folder.path(), {}, {});
      ADD_FAILURE() << "no UsageError";
    } catch (const UsageError& error) {
      EXPECT_THAT(error.what(), HasSubstr("another abcirl process is writing"));
    }
    EXPECT_FALSE(fs::exists(folder.path() / "tiny" / "runs"));
  }
  // Shards of one batch share the folder; an unsharded run waits for none of them.
  ExecutionOptions shard;
  shard.shard = {1, 2};
  {
    const FolderLock other(folder.path() / "tiny", FolderLock::Mode::kShared);
    EXPECT_NO_THROW(run_experiment(tiny_config(), folder.path(), {}, shard));
    EXPECT_THROW(run_experiment(tiny_config(), folder.path(), {}, {}), UsageError);
  }
  EXPECT_NO_THROW(run_experiment(tiny_config(), folder.path(), {}, {}));
}

// Item: a rerun of a complete, unchanged result rewrote every table (and needed write access).
TEST(Safety, ARerunOfACompleteResultWritesNothing) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path sidecar = folder.path() / "tiny" / "experiment.json";
  const auto inode = [](const fs::path& path) {
    struct stat info {};
    ::stat(path.c_str(), &info);
    return info.st_ino;
  };
  const auto before = inode(sidecar);
  const auto table = inode(folder.path() / "tiny" / "held_out.csv.zst");
  const BatchReport report = run_experiment(tiny_config(), folder.path(), {}, {});
  EXPECT_EQ(report.reused, 2);
  EXPECT_EQ(inode(sidecar), before);  // not replaced by a rename
  EXPECT_EQ(inode(folder.path() / "tiny" / "held_out.csv.zst"), table);
}

// Item: messages that named the wrong problem or none, and values accepted silently.
TEST(Safety, NamesAndValuesAreRefusedWithTheirOwnProblem) {
  testing::TemporaryFolder folder;
  // A file named ".transitions.csv" has an empty name, not a wrong suffix.
  const fs::path bare = folder.path() / ".transitions.csv";
  EXPECT_THAT(input_error_of([&] { obstacles_beside(bare); }),
              HasSubstr("'trajectory name' = '': an empty name"));
  EXPECT_THAT(input_error_of([&] { obstacles_beside(folder.path() / "p1.csv"); }),
              HasSubstr("expected a name ending in '.transitions.csv'"));
  // A default given explicitly is the same method, refused as a duplicate.
  const auto config = [](const std::string& fields) {
    return input_error_of([&] {
      parse_experiment_config(R"({"name": "d", "ais": [{"sigma": 0.55, "alpha": 0.72}],
        "obstacle_sets": [1], "max_transitions": 40, )" +
                                  fields + "}",
                              "d.json");
    });
  };
  EXPECT_THAT(config(R"("methods": ["grid/gaussian", "grid/gaussian:bandwidth=1"])"),
              HasSubstr("'methods[1]' = \"grid/gaussian:bandwidth=1\": expected a method not "
                        "listed before: it is grid/gaussian"));
  InferRequest request = one_method();
  request.methods = {"grid/gaussian-variance", "grid/gaussian-variance:bandwidth=1.0"};
  EXPECT_THROW(infer_trajectories({trajectory_named(folder.path() / "in", "p7")}, request,
                                  folder.path() / "out", {}, {}),
               UsageError);
  EXPECT_FALSE(fs::exists(folder.path() / "out"));
  // A snapshot past the last step would silently snapshot nothing.
  EXPECT_THAT(config(R"("snapshot_steps": [39, 40])"),
              HasSubstr("'snapshot_steps[1]' = 40: expected a step index in [0, "
                        "max_transitions - 1 = 39]"));
  // A goal at 1e300 overflows every field.
  const TrajectoryFiles far = trajectory_named(folder.path() / "far", "p8");
  write_file_atomically(far.transitions,
                        testing::replace_first(read_file(far.transitions), ",0,0,primary\n1,",
                                               ",1e300,0,primary\n1,"));
  EXPECT_THAT(input_error_of([&] { read_trajectory(far); }),
              HasSubstr("'goal_x' = '1e300': expected a coordinate within 1e+06"));
}

// Item: `--out ''` printed "error:: cannot create directories" without a path, and merge left
// a runs/ folder in the working directory.
TEST(Safety, AnEmptyOutputPathIsNamedAndNothingIsCreated) {
  testing::TemporaryFolder folder;
  const fs::path here = fs::current_path();
  fs::current_path(folder.path());
  const TrajectoryFiles files = trajectory_named(folder.path() / "in", "p7");
  EXPECT_THAT(input_error_of([&] { infer_trajectories({files}, one_method(), "", {}, {}); }),
              HasSubstr("--out = '': an empty path"));
  run_experiment(tiny_config(), folder.path() / "results", {}, {});
  EXPECT_THAT(input_error_of([&] { merge_results({folder.path() / "results" / "tiny"}, ""); }),
              HasSubstr("--out = '': an empty path"));
  fs::current_path(here);
  EXPECT_FALSE(fs::exists(folder.path() / "runs"));
}

// Item: a merge refusal said "pass --replace", which merge did not accept.
TEST(Safety, MergeAcceptsReplaceAsItsRefusalSays) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path() / "a", {}, {});
  run_experiment(tiny_config("other"), folder.path() / "b", {}, {});
  const fs::path out = folder.path() / "b" / "other";
  const std::string message =
      input_error_of([&] { merge_results({folder.path() / "a" / "tiny"}, out); });
  EXPECT_THAT(message, HasSubstr("pass --replace"));
  merge_results({folder.path() / "a" / "tiny"}, out, /*replace=*/true);
  EXPECT_THAT(read_file(out / "experiment.json"), HasSubstr("\"experiment\": \"tiny\""));
  EXPECT_THAT(read_file(out / "runs" / "ai1-set01" / "run.json"),
              HasSubstr("\"experiment\": \"tiny\""));
}

}  // namespace
}  // namespace abcirl
