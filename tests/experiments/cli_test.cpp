#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sys/wait.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/experiments/batch.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct CommandResult {
  int exit_code;
  std::string output;
};

CommandResult run_command(const std::string& arguments) {
  const std::string command = std::string(ABCIRL_EXECUTABLE) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class Cli : public ::testing::Test {
 protected:
  fs::path write_config(const std::string& text) {
    const fs::path path = folder_.path() / "config.json";
    write_file_atomically(path, text);
    return path;
  }
  fs::path out() const { return folder_.path() / "results"; }
  testing::TemporaryFolder folder_;
};

const char* const kConfig = R"({"name": "tiny", "ais": [{"sigma": 0.55, "alpha": 0.72}],
  "obstacle_sets": [1], "max_transitions": 30, "pooled_mle": false})";

TEST_F(Cli, ABadConfigExitsWithCodeThreeNamesTheKeyAndWritesNothing) {
  std::string bad = kConfig;
  bad.replace(bad.find("0.72"), 4, "1.72");
  const CommandResult result =
      run_command("run " + write_config(bad).string() + " --out " + out().string());
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output, HasSubstr("'ais[0].alpha' = 1.72"));
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(Cli, BadJsonAndAnUnknownKeyAreRefused) {
  CommandResult result =
      run_command("run " + write_config("{\"name\": ").string() + " --out " + out().string());
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output, HasSubstr("invalid JSON"));
  std::string unknown = kConfig;
  unknown.insert(1, "\"sigmas\": [1], ");
  result = run_command("run " + write_config(unknown).string() + " --out " + out().string());
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output, HasSubstr("unknown key 'sigmas'"));
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(Cli, BadFlagsExitWithCodeTwo) {
  const fs::path config = write_config(kConfig);
  EXPECT_EQ(run_command("run " + config.string() + " --threads 0").exit_code, 2);
  EXPECT_EQ(run_command("run /nonexistent/config.json").exit_code, 2);
  EXPECT_EQ(run_command("frobnicate").exit_code, 2);
  const CommandResult shard =
      run_command("run " + config.string() + " --shard 3/2 --out " + out().string());
  EXPECT_EQ(shard.exit_code, 2);  // a flag value, as --threads 0
  EXPECT_THAT(shard.output, HasSubstr("'3/2'"));
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(Cli, AGoodRunSucceedsAndInferRejectsABadTrajectoryWritingNothing) {
  const CommandResult ok =
      run_command("run " + write_config(kConfig).string() + " -q --out " + out().string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const fs::path run = out() / "tiny/runs/ai1-set01";
  std::string transitions = read_text(run / "trajectory.transitions.csv");
  transitions.replace(transitions.find(",primary\n"), 9, ",pilot\n");
  write_file_atomically(folder_.path() / "bad.transitions.csv", transitions);
  write_file_atomically(folder_.path() / "bad.obstacles.csv",
                        read_text(run / "trajectory.obstacles.csv"));
  const CommandResult bad =
      run_command("infer " + (folder_.path() / "bad.transitions.csv").string() + " --out " +
                  (folder_.path() / "inferred").string());
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.output, HasSubstr("bad.transitions.csv:"));
  EXPECT_THAT(bad.output, HasSubstr("'controller' = 'pilot'"));
  EXPECT_FALSE(fs::exists(folder_.path() / "inferred"));

  // The good run's trajectory, but more obstacle positions (120 x 30) than allowed.
  const std::string good = (run / "trajectory.transitions.csv").string();
  const CommandResult large = run_command("infer " + good + " --max-track-positions 3599 --out " +
                                          (folder_.path() / "inferred").string());
  EXPECT_EQ(large.exit_code, 3);
  EXPECT_THAT(large.output, HasSubstr("120 obstacles over 30 steps are 3600 positions"));
  EXPECT_FALSE(fs::exists(folder_.path() / "inferred"));
  EXPECT_EQ(run_command("infer " + good + " --max-track-positions 0 --out " +
                        (folder_.path() / "inferred").string())
                .exit_code,
            2);
}

// Every bad flag value has the one exit code of the README (2), whoever checks it.
TEST_F(Cli, EveryBadFlagValueExitsWithTwo) {
  const std::string config = write_config(kConfig).string() + " --out " + out().string();
  const std::string infer =
      "infer " + testing::data_path("fuzz/trajectory/valid-transitions.csv").string() +
      " --obstacles " + testing::data_path("fuzz/trajectory/valid-initial-obstacles.csv").string() +
      " --out " + out().string();
  for (const std::string& arguments :
       {"run " + config + " --shard 0/1", "run " + config + " --threads 0",
        "run " + config + " --per-step some", infer + " --name ..", infer + " --name a,b",
        infer + " --method grid/exponential:gamma=0", infer + " --field-evaluation slow",
        infer + " --method grid/exponential --method grid/exponential:gamma=10"}) {
    const CommandResult result = run_command(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.output;
  }
  EXPECT_FALSE(fs::exists(out() / "runs"));
  EXPECT_FALSE(fs::exists(out() / "tiny" / "runs"));
}

TEST_F(Cli, TwoConfigsWithOneNameAreRefusedNamingBothFiles) {
  const fs::path first = write_config(kConfig);
  const fs::path second = folder_.path() / "copy.json";
  fs::copy_file(first, second);
  const CommandResult result =
      run_command("run " + first.string() + " " + second.string() + " --out " + out().string());
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output,
              HasSubstr(second.string() + ": 'name' = \"tiny\", as in " + first.string()));
  EXPECT_FALSE(fs::exists(out()));
}

// Filesystem problems name the path and the system's reason, with exit 2, not "internal error".
TEST_F(Cli, FilesystemProblemsExitWithTwoNamingThePathAndTheReason) {
  const std::string config = write_config(kConfig).string();
  write_file_atomically(folder_.path() / "a-file", "x");
  CommandResult result =
      run_command("run " + config + " --out " + (folder_.path() / "a-file").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr((folder_.path() / "a-file").string()));
  EXPECT_THAT(result.output, HasSubstr("Not a directory"));
  EXPECT_THAT(result.output, ::testing::Not(HasSubstr("internal error")));

  const fs::path long_name = folder_.path() / std::string(300, 'n');
  result = run_command("run " + config + " --out " + long_name.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("File name too long"));

  std::string long_path = folder_.path().string();
  while (long_path.size() < 5000) long_path += "/" + std::string(200, 'p');
  result = run_command("run " + config + " --out " + long_path);
  EXPECT_EQ(result.exit_code, 2) << result.output.substr(0, 300);
  EXPECT_THAT(result.output, HasSubstr("File name too long"));
}

// A second process on a results folder that one is writing stops at once, exit 2, and
// leaves the folder alone.
TEST_F(Cli, ASecondProcessOnABusyResultsFolderExitsWithTwo) {
  fs::create_directories(out() / "tiny");
  const FolderLock first(out() / "tiny", FolderLock::Mode::kExclusive);
  const CommandResult result =
      run_command("run " + write_config(kConfig).string() + " --out " + out().string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("another abcirl process is writing"));
  EXPECT_TRUE(fs::is_empty(out() / "tiny"));
}

// `abcirl table` prints an experiment's table over its run folders, each verified, as plain CSV:
// one header, then every run's rows in run order; nothing when a part fails verification.
TEST_F(Cli, TablePrintsTheRunFoldersTableOnceVerified) {
  std::string config = kConfig;
  config.replace(config.find("[1]"), 3, "[1, 2]");
  ASSERT_EQ(
      run_command("run " + write_config(config).string() + " -q --out " + out().string()).exit_code,
      0);
  const fs::path tiny = out() / "tiny";
  const std::string first = read_text(tiny / "runs" / "ai1-set01" / "r2.csv.zst");
  const std::string second = read_text(tiny / "runs" / "ai1-set02" / "r2.csv.zst");
  const std::string header = first.substr(0, first.find('\n') + 1);
  ASSERT_EQ(second.substr(0, header.size()), header);
  const fs::path printed = folder_.path() / "printed.csv";
  const auto table = [&](const std::string& arguments) {
    // Standard output alone, in a file: the table, without the messages.
    const std::string command = std::string(ABCIRL_EXECUTABLE) + " table " + tiny.string() + " " +
                                arguments + " >" + printed.string() + " 2>/dev/null";
    const int status = std::system(command.c_str());
    return CommandResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(printed)};
  };
  CommandResult result = table("r2");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output, first + second.substr(header.size()));
  result = table("r2 --run ai1-set02");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output, second);
  EXPECT_EQ(table("held_out").output, read_text(tiny / "held_out.csv.zst"));

  EXPECT_EQ(table("../tiny/r2").exit_code, 2);
  EXPECT_EQ(table("r2 --run ..").exit_code, 2);
  result = run_command("table " + tiny.string() + " no_such_table");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output, HasSubstr((tiny / "no_such_table.csv").string() + ": not found"));
  const fs::path edited = tiny / "runs" / "ai1-set02" / "r2.csv.zst";
  write_text_atomically(edited, second + second.substr(header.size()));
  result = table("r2");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(result.output, "");
  EXPECT_THAT(run_command("table " + tiny.string() + " r2").output,
              HasSubstr(edited.string() + ": checksum"));
}

// A rerun with other output options on a full disk (a 1 KiB file-size limit stands in for
// it) fails with exit 2 and leaves the previous tables and sidecar exactly as they were.
TEST_F(Cli, AFailedRerunLeavesThePreviousTablesAsTheyWere) {
  const std::string run = "run " + write_config(kConfig).string() + " -q --out " + out().string();
  ASSERT_EQ(run_command(run + " --per-step none").exit_code, 0);
  std::map<std::string, std::string> before;
  for (const auto& entry : fs::directory_iterator(out() / "tiny")) {
    if (entry.is_regular_file()) before[entry.path().filename()] = read_file(entry.path());
  }
  // held_out.csv.zst, experiment.json and the record of what abcirl wrote: the run folders'
  // tables are not repeated here
  ASSERT_EQ(before.size(), 3u);
  const std::string limited = "ulimit -S -f 1; trap '' XFSZ; exec " +
                              std::string(ABCIRL_EXECUTABLE) + " " + run + " --per-step all";
  const std::string command = "bash -c \"" + limited + "\" 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << output;
  EXPECT_THAT(output, HasSubstr("File too large"));
  std::map<std::string, std::string> after;
  for (const auto& entry : fs::directory_iterator(out() / "tiny")) {
    if (entry.is_regular_file()) after[entry.path().filename()] = read_file(entry.path());
  }
  EXPECT_EQ(after, before);
}

TEST_F(Cli, MethodsListsEveryRegisteredSchemeAndKernel) {
  const CommandResult result = run_command("methods");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.output, HasSubstr("grid/exponential"));
  EXPECT_THAT(result.output, HasSubstr("gaussian-variance"));
  EXPECT_THAT(result.output, HasSubstr("windowed"));
}

}  // namespace
}  // namespace abcirl
