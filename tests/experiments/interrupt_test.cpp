// End-to-end interrupt test of `abcirl run` (README, "Exit codes"): the real executable,
// stopped part-way by SIGINT or SIGTERM, exits with 130, keeps every finished run folder
// complete, leaves no temporary behind, and a rerun computes only the missing runs, ending with
// results byte-identical to an uninterrupted run (timings.csv apart: it is wall-clock).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <optional>
#include <signal.h>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/child_process.h"
#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/experiments/batch.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using testing::Clock;
using ::testing::HasSubstr;
using testing::kKilledBySignal;

// Twelve runs of a few tenths of a second each (Release): long enough to interrupt part-way,
// short enough for the sanitizer suite. One method keeps it cheap; the runner's logic does not
// depend on which methods run.
const char* const kConfig = R"({"name": "interrupt", "ais": [{"sigma": 0.55, "alpha": 0.72}],
  "obstacle_sets": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12], "max_transitions": 2000,
  "pooled_mle": false, "methods": ["grid/exponential"]})";
constexpr int kRuns = 12;
constexpr auto kDeadline = std::chrono::seconds(240);  // the ctest timeout is 300 s

// The real `abcirl` executable as a child process, stdout and stderr captured in `log`.
class AbcirlProcess : public testing::ChildProcess {
 public:
  AbcirlProcess(const std::vector<std::string>& arguments, fs::path log)
      : ChildProcess(with_program(arguments), std::move(log)) {}

 private:
  static std::vector<std::string> with_program(const std::vector<std::string>& arguments) {
    std::vector<std::string> words = {ABCIRL_EXECUTABLE};
    words.insert(words.end(), arguments.begin(), arguments.end());
    return words;
  }
};

// Run folders that are complete by the runner's own definition: run.json exists.
int finished_runs(const fs::path& experiment) {
  int count = 0;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(experiment / "runs", error)) {
    if (!is_partial_file(entry.path()) && fs::exists(entry.path() / "run.json")) ++count;
  }
  return count;
}

std::vector<std::string> partial_files_under(const fs::path& root) {
  std::vector<std::string> partials;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (is_partial_file(entry.path())) partials.push_back(entry.path().string());
  }
  return partials;
}

// Exactly equal file sets and bytes; names the first differences.
::testing::AssertionResult same_results(const fs::path& actual, const fs::path& expected) {
  const auto left = testing::files_under(actual, "timings.csv.zst");
  const auto right = testing::files_under(expected, "timings.csv.zst");
  if (right.empty()) return ::testing::AssertionFailure() << expected << " holds no results";
  for (const auto& [path, text] : right) {
    if (!left.count(path)) return ::testing::AssertionFailure() << path << " missing";
    if (left.at(path) != text) return ::testing::AssertionFailure() << path << " differs";
  }
  for (const auto& [path, text] : left) {
    if (!right.count(path)) return ::testing::AssertionFailure() << path << " is extra";
  }
  return ::testing::AssertionSuccess();
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = folder_.path() / "interrupt.json";
    write_file_atomically(config_, kConfig);
    // The reference: the same command, never interrupted.
    AbcirlProcess clean(arguments(folder_.path() / "clean"), folder_.path() / "clean.log");
    ASSERT_EQ(clean.wait(Clock::now() + kDeadline), 0) << clean.log();
    ASSERT_EQ(finished_runs(clean_results()), kRuns);
  }

  std::vector<std::string> arguments(const fs::path& out) const {
    return {"run", config_.string(), "--out", out.string(), "--threads", "1"};
  }
  fs::path clean_results() const { return folder_.path() / "clean" / "interrupt"; }

  // Starts a run, sends `signal` once a run has finished, and checks what the signal left.
  void interrupt_and_resume(int signal) {
    const fs::path out = folder_.path() / "interrupted";
    const fs::path results = out / "interrupt";
    const Clock::time_point deadline = Clock::now() + kDeadline;
    {
      AbcirlProcess process(arguments(out), folder_.path() / "interrupted.log");
      while (process.running() && finished_runs(results) == 0 && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ASSERT_TRUE(process.running()) << "finished before it could be interrupted:\n"
                                     << process.log();
      process.send(signal);
      ASSERT_EQ(process.wait(deadline), 130) << process.log();
      EXPECT_THAT(process.log(), HasSubstr("interrupted"));
    }

    EXPECT_EQ(partial_files_under(out), std::vector<std::string>{});
    const int finished = finished_runs(results);
    EXPECT_GE(finished, 1);
    EXPECT_LT(finished, kRuns) << "the signal did not stop the batch";
    for (const auto& entry : fs::directory_iterator(results / "runs")) {
      // Only complete runs appear under their final name: sidecar last, every table whole and
      // byte-identical to the uninterrupted run's.
      const fs::path run = entry.path();
      ASSERT_TRUE(fs::exists(run / "run.json")) << run;
      for (const std::string& table : batch_tables()) {
        EXPECT_NO_THROW(CsvTable::read(run / table_file_name(table))) << run << " " << table;
      }
      EXPECT_TRUE(same_results(run, clean_results() / "runs" / run.filename())) << run;
    }
    // The experiment-level tables are written only once every run is done: absent here, and
    // never half-written.
    for (const std::string& table : batch_tables()) {
      EXPECT_FALSE(fs::exists(results / table_file_name(table))) << table;
    }
    EXPECT_FALSE(fs::exists(results / "experiment.json"));

    AbcirlProcess rerun(arguments(out), folder_.path() / "rerun.log");
    ASSERT_EQ(rerun.wait(Clock::now() + kDeadline), 0) << rerun.log();
    EXPECT_THAT(rerun.log(), HasSubstr("interrupt: " + std::to_string(kRuns - finished) +
                                       " runs computed, " + std::to_string(finished) + " reused"));
    EXPECT_EQ(partial_files_under(out), std::vector<std::string>{});
    EXPECT_TRUE(same_results(results, clean_results()));
  }

  testing::TemporaryFolder folder_;
  fs::path config_;
};

TEST_F(Interrupt, SigintKeepsFinishedRunsAndARerunCompletesOnlyTheRest) {
  interrupt_and_resume(SIGINT);
}

TEST_F(Interrupt, SigtermKeepsFinishedRunsAndARerunCompletesOnlyTheRest) {
  interrupt_and_resume(SIGTERM);
}

// A process killed outright (SIGKILL, power loss) cannot remove its temporaries; the next run
// removes them, but never those of a writer that is still running (another shard computing
// into the same folder) or of one on another machine.
TEST_F(Interrupt, ARerunRemovesTemporariesOfKilledProcessesButNotOfLiveOnes) {
  const fs::path results = clean_results();
  const pid_t dead = [] {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
  }();
  const std::string dead_suffix = partial_suffix(host_name(), dead);
  const std::string live_suffix = partial_suffix();
  // Another machine's writer (a shared file system): whether it runs cannot be seen from here.
  const std::string remote_suffix = partial_suffix(host_name() + "-elsewhere", dead);
  write_file_atomically(results / ("r2.csv" + dead_suffix), "experiment,ai");  // half a table
  write_file_atomically(results / ("experiment.json" + dead_suffix), "{");
  write_file_atomically(results / "runs" / ("ai1-set05" + dead_suffix) / "runs.csv", "exp");
  write_file_atomically(
      results / "runs" / ("ai1-set04.partial-" + std::to_string(dead)) / "runs.csv",
      "exp");  // the older form, without a host: this machine's
  write_file_atomically(results / "runs" / ("ai1-set06" + live_suffix) / "runs.csv", "exp");
  write_file_atomically(results / "runs" / ("ai1-set07" + remote_suffix) / "runs.csv", "exp");

  AbcirlProcess rerun(arguments(folder_.path() / "clean"), folder_.path() / "rerun.log");
  ASSERT_EQ(rerun.wait(Clock::now() + kDeadline), 0) << rerun.log();
  EXPECT_THAT(rerun.log(), HasSubstr("0 runs computed, 12 reused"));
  std::vector<std::string> left = partial_files_under(results);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{
                      (results / "runs" / ("ai1-set06" + live_suffix)).string(),
                      (results / "runs" / ("ai1-set07" + remote_suffix)).string()}));
}

// A run.json damaged outside abcirl's control (a disk error, a copy cut short, an edit) is bad
// input: `merge` refuses it naming the file (exit 3) and writes nothing, and a rerun recomputes
// that run alone.
TEST(DamagedResults, ADamagedRunSidecarIsRefusedByMergeAndRecomputedByARerun) {
  testing::TemporaryFolder folder;
  const fs::path config = folder.path() / "small.json";
  write_file_atomically(config, R"({"name": "small", "ais": [{"sigma": 0.55, "alpha": 0.72}],
    "obstacle_sets": [1, 2], "max_transitions": 60, "pooled_mle": false,
    "methods": ["grid/exponential"]})");
  const std::vector<std::string> run = {"run", config.string(), "--out",
                                        (folder.path() / "results").string()};
  const auto deadline = [] { return Clock::now() + kDeadline; };
  AbcirlProcess first(run, folder.path() / "first.log");
  ASSERT_EQ(first.wait(deadline()), 0) << first.log();

  const fs::path results = folder.path() / "results" / "small";
  const fs::path sidecar = results / "runs" / "ai1-set02" / "run.json";
  const std::string text = read_file(sidecar);
  write_file_atomically(sidecar, text.substr(0, text.size() / 2));
  AbcirlProcess merge({"merge", results.string(), "--out", (folder.path() / "merged").string()},
                      folder.path() / "merge.log");
  EXPECT_EQ(merge.wait(deadline()), 3) << merge.log();
  EXPECT_THAT(merge.log(), HasSubstr(sidecar.string() + ": unreadable run sidecar"));
  EXPECT_FALSE(fs::exists(folder.path() / "merged"));

  AbcirlProcess rerun(run, folder.path() / "rerun.log");
  ASSERT_EQ(rerun.wait(deadline()), 0) << rerun.log();
  EXPECT_THAT(rerun.log(), HasSubstr("small: 1 runs computed, 1 reused"));
  EXPECT_EQ(read_file(sidecar), text);
}

// Item: smc with many particles ran for minutes and SIGTERM and SIGINT were caught but not
// acted on; a long simulation did not stop within 7 s of SIGINT. Every long loop now polls:
// a stop request ends the command within a second, with exit 130 and no temporary left.
class StopRequest : public ::testing::Test {
 protected:
  // Starts `arguments`, sends `signal` after `delay`, and checks how and how fast it ended.
  void expect_prompt_stop(const std::vector<std::string>& arguments, int signal,
                          std::chrono::milliseconds delay) {
    AbcirlProcess process(arguments, folder_.path() / "stop.log");
    std::this_thread::sleep_for(delay);
    ASSERT_TRUE(process.running()) << "finished before it could be stopped:\n" << process.log();
    const Clock::time_point sent = Clock::now();
    process.send(signal);
    const int code = process.wait(sent + std::chrono::seconds(30));
    const auto took = std::chrono::duration<double>(Clock::now() - sent).count();
    EXPECT_EQ(code, 130) << process.log();
    EXPECT_LT(took, 1.0) << "seconds from the signal to the exit\n" << process.log();
    EXPECT_EQ(partial_files_under(folder_.path()), std::vector<std::string>{});
  }

  fs::path config(const std::string& name, const std::string& text) {
    write_file_atomically(folder_.path() / (name + ".json"), text);
    return folder_.path() / (name + ".json");
  }

  testing::TemporaryFolder folder_;
};

TEST_F(StopRequest, AnSmcSamplerWithTheLargestPopulationStopsAtOnce) {
  // 20,000 particles (the most either sampler takes) on a 2000-step run: tens of seconds of
  // sampling after a fraction of a second of simulation.
  for (const char* method :
       {"smc:particles=20000/exponential", "smc-subsample:particles=20000/exponential"}) {
    const fs::path sampled = config("sampled", std::string(R"({"name": "sampled",
      "ais": [{"sigma": 0.55, "alpha": 0.72}], "obstacle_sets": [1], "max_transitions": 2000,
      "pooled_mle": false, "methods": [")") + method +
                                                   R"("]})");
    expect_prompt_stop({"run", sampled.string(), "--out", (folder_.path() / "s").string()}, SIGTERM,
                       std::chrono::milliseconds(1500));
  }
}

TEST_F(StopRequest, ARunThatNeverReachesAGoalStopsWhileSimulating) {
  // alpha 1: repulsion only, no goal is ever reached; the run lasts max_transitions steps.
  const fs::path endless = config("endless", R"({"name": "endless",
    "ais": [{"sigma": 0.55, "alpha": 1.0}], "obstacle_sets": [1], "max_transitions": 200000,
    "pooled_mle": false, "methods": ["grid/exponential"]})");
  expect_prompt_stop({"run", endless.string(), "--out", (folder_.path() / "r").string()}, SIGINT,
                     std::chrono::milliseconds(500));
}

TEST_F(StopRequest, AFitStopsBetweenTwoWeightSolves) {
  // The likelihood scheme fits the run (every subset and the prefixes) before its first step.
  const fs::path fit = config("fit", R"({"name": "fit",
    "ais": [{"sigma": 0.55, "alpha": 1.0}], "obstacle_sets": [1], "max_transitions": 20000,
    "methods": ["likelihood"]})");
  for (const int delay : {400, 1200}) {
    expect_prompt_stop({"run", fit.string(), "--out", (folder_.path() / "f").string()}, SIGINT,
                       std::chrono::milliseconds(delay));
  }
}

// Item: a killed merge left runs/<run>.partial-<host>-<pid>, which only `run` removed.
TEST(DamagedResults, AMergeRemovesTheTemporariesOfAKilledMerge) {
  testing::TemporaryFolder folder;
  const fs::path config = folder.path() / "small.json";
  write_file_atomically(config, R"({"name": "small", "ais": [{"sigma": 0.55, "alpha": 0.72}],
    "obstacle_sets": [1, 2], "max_transitions": 60, "pooled_mle": false,
    "methods": ["grid/exponential"]})");
  AbcirlProcess first({"run", config.string(), "--out", (folder.path() / "results").string()},
                      folder.path() / "first.log");
  ASSERT_EQ(first.wait(Clock::now() + kDeadline), 0) << first.log();
  const pid_t dead = [] {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
  }();
  const fs::path merged = folder.path() / "merged";
  const fs::path left = merged / "runs" / ("ai1-set01" + partial_suffix(host_name(), dead));
  write_file_atomically(left / "runs.csv", "exp");
  write_file_atomically(merged / ("r2.csv" + partial_suffix(host_name(), dead)), "exp");
  AbcirlProcess merge(
      {"merge", (folder.path() / "results" / "small").string(), "--out", merged.string()},
      folder.path() / "merge.log");
  ASSERT_EQ(merge.wait(Clock::now() + kDeadline), 0) << merge.log();
  EXPECT_EQ(partial_files_under(merged), std::vector<std::string>{});
  EXPECT_TRUE(fs::exists(merged / "runs" / "ai1-set01" / "run.json"));
}

}  // namespace
}  // namespace abcirl
