// Who owns the files of a results folder (docs/formats.md, "What the runner refuses"): an
// abcirl-written record with checksums vouches for the files abcirl may replace or remove, so
// that a user's files, or an experiment.json that merely has the right name, never lose
// anything, with or without --replace.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/ownership.h>
#include <abcirl/experiments/commands.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

ExperimentConfig tiny_config(const std::string& extra = "") {
  return parse_experiment_config(R"({"name": "tiny", "ais": [{"sigma": 0.55, "alpha": 0.72}],
    "obstacle_sets": [1, 2], "max_transitions": 40, "pooled_mle": false,
    "methods": ["grid/exponential"])" +
                                     extra + "}",
                                 "tiny.json");
}

TrajectoryFiles trajectory_in(const fs::path& folder) {
  const TrajectoryFiles files{folder / "p1.transitions.csv", folder / "p1.obstacles.csv"};
  fs::create_directories(folder);
  fs::copy_file(testing::data_path("fuzz/trajectory/valid-transitions.csv"), files.transitions);
  fs::copy_file(testing::data_path("fuzz/trajectory/valid-initial-obstacles.csv"), files.obstacles);
  return files;
}

InferRequest one_method() {
  InferRequest request;
  request.methods = {"grid/gaussian"};
  request.pooled_mle = false;
  return request;
}

std::string usage_error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const UsageError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no UsageError";
  return "";
}

ExecutionOptions replacing() {
  ExecutionOptions options;
  options.replace = true;
  return options;
}

// Item: any experiment.json, even one that is not JSON, skipped the check, and held_out.csv
// was never protected.
TEST(Ownership, AnExperimentJsonAloneDoesNotMakeAUsersTablesAbcirls) {
  testing::TemporaryFolder folder;
  const TrajectoryFiles input = trajectory_in(folder.path() / "in");
  const fs::path u2 = folder.path() / "u2";
  write_file_atomically(u2 / "experiment.json", "{\"name\":\"user\"}\n");
  write_file_atomically(u2 / "r2.csv", "my,own\n");
  EXPECT_THAT(usage_error_of([&] { infer_trajectories({input}, one_method(), u2, {}, {}); }),
              HasSubstr("abcirl did not write it"));
  EXPECT_EQ(read_file(u2 / "r2.csv"), "my,own\n");
  EXPECT_EQ(read_file(u2 / "experiment.json"), "{\"name\":\"user\"}\n");

  const fs::path u5 = folder.path() / "u5";
  write_file_atomically(u5 / "held_out.csv", "USER DATA\n");
  EXPECT_THAT(usage_error_of([&] { infer_trajectories({input}, one_method(), u5, {}, {}); }),
              HasSubstr((u5 / "held_out.csv").string()));
  EXPECT_EQ(read_file(u5 / "held_out.csv"), "USER DATA\n");

  // The same for `run` and for `merge`.
  write_file_atomically(folder.path() / "runs-root" / "tiny" / "experiment.json", "not json");
  write_file_atomically(folder.path() / "runs-root" / "tiny" / "held_out.csv", "USER DATA\n");
  for (const ExecutionOptions& options : {ExecutionOptions{}, replacing()}) {
    EXPECT_THROW(run_experiment(tiny_config(), folder.path() / "runs-root", {}, options),
                 UsageError);
    EXPECT_EQ(read_file(folder.path() / "runs-root" / "tiny" / "held_out.csv"), "USER DATA\n");
  }
  run_experiment(tiny_config(), folder.path() / "good", {}, {});
  const fs::path merged = folder.path() / "merged";
  write_file_atomically(merged / "experiment.json", "{}");
  write_file_atomically(merged / "scores.csv", "mine\n");
  EXPECT_THROW(merge_results({folder.path() / "good" / "tiny"}, merged), UsageError);
  EXPECT_EQ(read_file(merged / "scores.csv"), "mine\n");
  EXPECT_FALSE(fs::exists(merged / "runs"));
}

// A table that abcirl wrote but someone edited since is theirs now.
TEST(Ownership, ATableEditedSinceAbcirlWroteItIsNotOverwritten) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path out = folder.path() / "tiny";
  write_file_atomically(out / "held_out.csv.zst",
                        read_file(out / "held_out.csv.zst") + "my note\n");
  const std::string edited = read_file(out / "held_out.csv.zst");
  EXPECT_THAT(usage_error_of([&] {
                run_experiment(tiny_config(R"(, "snapshot_steps": [3])"), folder.path(), {}, {});
              }),
              HasSubstr((out / "held_out.csv.zst").string() + ": changed since abcirl wrote it"));
  EXPECT_EQ(read_file(out / "held_out.csv.zst"), edited);
  // --replace replaces another batch of abcirl's, never someone's file.
  EXPECT_THROW(
      run_experiment(tiny_config(R"(, "snapshot_steps": [3])"), folder.path(), {}, replacing()),
      UsageError);
  EXPECT_EQ(read_file(out / "held_out.csv.zst"), edited);
}

// Item: a user's runs/<run>/NOTES.txt was deleted when the run was recomputed.
TEST(Ownership, AUsersFileInARunFolderKeepsTheFolder) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path notes = folder.path() / "tiny" / "runs" / "ai1-set01" / "NOTES.txt";
  write_file_atomically(notes, "my notes\n");
  for (const ExecutionOptions& options : {ExecutionOptions{}, replacing()}) {
    EXPECT_THAT(usage_error_of([&] {
                  run_experiment(tiny_config(R"(, "snapshot_steps": [3])"), folder.path(), {},
                                 options);
                }),
                HasSubstr(notes.string() + ": a file that abcirl did not write"));
    EXPECT_EQ(read_file(notes), "my notes\n");
  }
}

// Item: --replace deleted runs/backup-ai1, a user's copy of a run folder.
TEST(Ownership, ReplaceRemovesOnlyRunFoldersThatAbcirlWrote) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path out = folder.path() / "tiny";
  fs::copy(out / "runs" / "ai1-set01", out / "runs" / "backup-ai1", fs::copy_options::recursive);
  write_file_atomically(out / "runs" / "notes.txt", "mine\n");
  const BatchReport report =
      infer_trajectories({trajectory_in(folder.path() / "in")}, one_method(), out, {}, replacing());
  EXPECT_FALSE(fs::exists(out / "runs" / "ai1-set01"));  // the replaced batch's
  EXPECT_FALSE(fs::exists(out / "runs" / "ai1-set02"));
  EXPECT_TRUE(fs::exists(out / "runs" / "backup-ai1" / "run.json"));
  EXPECT_EQ(read_file(out / "runs" / "notes.txt"), "mine\n");
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings.front(), HasSubstr("backup-ai1"));
}

// The record is abcirl's own: a hand-edited one proves nothing and is named.
TEST(Ownership, AnEditedRecordIsRefusedNamingIt) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path record = folder.path() / "tiny" / ".abcirl-owned";
  const std::string text = read_file(record);
  EXPECT_NE(text.find(" held_out.csv.zst\n"), std::string::npos) << text;
  write_file_atomically(record, testing::replace_first(text, " held_out.csv.zst\n", " notes.md\n"));
  EXPECT_THAT(testing::input_error_of([&] {
                run_experiment(tiny_config(R"(, "snapshot_steps": [3])"), folder.path(), {}, {});
              }),
              HasSubstr(record.string() + ": its checksum does not match"));
}

// A process killed while the tables are renamed leaves some new, some old: the record,
// written ahead, vouches for both, so the rerun completes without --replace.
TEST(Ownership, TheRecordVouchesForOldAndNewTablesWhileTheyAreReplaced) {
  testing::TemporaryFolder folder;
  run_experiment(tiny_config(), folder.path(), {}, {});
  const fs::path out = folder.path() / "tiny";
  const std::string old_table = read_file(out / "held_out.csv.zst");
  std::optional<OwnershipRecord> record = OwnershipRecord::read(out / ".abcirl-owned");
  ASSERT_TRUE(record.has_value());
  EXPECT_TRUE(record->owns("held_out.csv.zst", old_table));
  EXPECT_FALSE(record->owns("held_out.csv.zst", old_table + "x"));
  record->add("held_out.csv.zst",
              old_table + "x");  // as if a new table had been renamed into place
  record->write(out / ".abcirl-owned");
  write_file_atomically(out / "held_out.csv.zst", old_table + "x");
  EXPECT_NO_THROW(run_experiment(tiny_config(R"(, "snapshot_steps": [3])"), folder.path(), {}, {}));
  EXPECT_EQ(read_file(out / "held_out.csv.zst"),
            old_table);  // snapshot steps change no held-out score
}

}  // namespace
}  // namespace abcirl
