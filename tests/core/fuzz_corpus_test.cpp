// Replays the fuzzers' corpora (tests/data/fuzz/, read by tests/fuzz/*_fuzzer.cpp) through the
// readers in the ordinary test suite: each input must be read or refused with an InputError,
// never anything else. Files named valid-* must be read; regression-* are inputs that once
// crashed a reader or escaped as an internal error.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fuzz/run_sidecar_harness.h"
#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/path_name.h>
#include <abcirl/experiments/batch.h>
#include <abcirl/experiments/config.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<fs::path> corpus(const std::string& reader) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(testing::data_path("fuzz/" + reader))) {
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool starts_with(const fs::path& path, const std::string& prefix) {
  return path.filename().string().rfind(prefix, 0) == 0;
}

// How one reading ended: accepted, refused with InputError (its message), or a bug.
struct Outcome {
  bool accepted = false;
  std::string refusal;
};

template <typename Read>
Outcome attempt(const fs::path& input, const Read& read) {
  try {
    read();
    return {true, ""};
  } catch (const InputError& error) {
    return {false, error.what()};
  } catch (const std::exception& error) {
    ADD_FAILURE() << input << ": not an InputError: " << error.what();
    return {false, "(bug)"};
  }
}

// The fuzzer's reading of one input (tests/fuzz/trajectory_reader_fuzzer.cpp): split at the
// first NUL into a transitions and an obstacles file, or, without one, every reader on its own.
std::vector<Outcome> read_trajectory_input(const fs::path& input, const fs::path& scratch) {
  const std::string bytes = read_file(input);
  const fs::path transitions = scratch / "input.transitions.csv";
  const fs::path obstacles = scratch / "input.obstacles.csv";
  const std::size_t separator = bytes.find('\0');
  if (separator != std::string::npos) {
    write_file_atomically(transitions, bytes.substr(0, separator));
    write_file_atomically(obstacles, bytes.substr(separator + 1));
    return {attempt(input, [&] { read_trajectory({transitions, obstacles}); })};
  }
  write_file_atomically(transitions, bytes);
  attempt(input, [&] { CsvTable::parse(bytes, input.string()); });  // may refuse, not crash
  return {attempt(input, [&] { read_transitions(transitions); }),
          attempt(input, [&] { read_initial_obstacles(transitions); })};
}

bool any_accepted(const std::vector<Outcome>& outcomes) {
  return std::any_of(outcomes.begin(), outcomes.end(), [](const Outcome& o) { return o.accepted; });
}

TEST(FuzzCorpus, SeedsAreNamedForWhatTheyAre) {
  // libFuzzer names the inputs it adds by their hash; they belong in scripts/fuzz.sh's temporary
  // copy, never in the corpus kept in git.
  for (const std::string reader : {"trajectory", "config", "path_name", "run_sidecar"}) {
    for (const fs::path& input : corpus(reader)) {
      EXPECT_TRUE(starts_with(input, "valid-") || starts_with(input, "invalid-") ||
                  starts_with(input, "regression-"))
          << input << ": expected valid-*, invalid-* or regression-*";
    }
  }
}

TEST(FuzzCorpus, EveryTrajectoryInputIsReadOrRefusedWithAnInputError) {
  testing::TemporaryFolder scratch;
  const std::vector<fs::path> inputs = corpus("trajectory");
  ASSERT_GE(inputs.size(), 5u);
  for (const fs::path& input : inputs) {
    const bool accepted = any_accepted(read_trajectory_input(input, scratch.path()));
    if (starts_with(input, "valid-")) {
      EXPECT_TRUE(accepted) << input;
    }
    if (starts_with(input, "invalid-") || starts_with(input, "regression-")) {
      EXPECT_FALSE(accepted) << input;
    }
  }
}

TEST(FuzzCorpus, ANegativeObstacleStepIsRefusedNotWrittenOutOfBounds) {
  // Was: t = -1 in the first row passed as "the same step as before" and indexed element -1.
  testing::TemporaryFolder scratch;
  const std::vector<Outcome> outcomes = read_trajectory_input(
      testing::data_path("fuzz/trajectory/regression-negative-t.bin"), scratch.path());
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_THAT(outcomes[0].refusal,
              HasSubstr("input.obstacles.csv:2:1: 't' = '-1': expected t = 0"));
}

TEST(FuzzCorpus, AStepOfInfiniteLengthIsAnInputError) {
  // Was: the message formatted the infinite length with format_double, which throws
  // std::logic_error, so `abcirl infer` exited with an internal error (1) instead of 3.
  testing::TemporaryFolder scratch;
  const std::vector<Outcome> outcomes = read_trajectory_input(
      testing::data_path("fuzz/trajectory/regression-infinite-step.csv"), scratch.path());
  ASSERT_EQ(outcomes.size(), 2u);
  // Now refused earlier still: no coordinate is that far from the plane's centre.
  EXPECT_THAT(outcomes[0].refusal, HasSubstr(":2:2: 'x' = '1e308': expected a coordinate within"));
}

TEST(FuzzCorpus, EveryConfigInputIsReadOrRefusedWithAnInputError) {
  const std::vector<fs::path> inputs = corpus("config");
  ASSERT_GE(inputs.size(), 5u);
  for (const fs::path& input : inputs) {
    const Outcome outcome =
        attempt(input, [&] { parse_experiment_config(read_file(input), input.string()); });
    if (starts_with(input, "valid-")) {
      EXPECT_TRUE(outcome.accepted) << input << outcome.refusal;
    }
    if (starts_with(input, "invalid-") || starts_with(input, "regression-")) {
      EXPECT_FALSE(outcome.accepted) << input;
    }
  }
}

TEST(FuzzCorpus, ANumberBeyondDoubleRangeIsAnInputError) {
  // Was: nlohmann's out_of_range (not a parse_error) escaped as an internal error.
  const fs::path input = testing::data_path("fuzz/config/regression-number-overflow.json");
  const Outcome outcome =
      attempt(input, [&] { parse_experiment_config(read_file(input), "overflow.json"); });
  EXPECT_THAT(outcome.refusal, HasSubstr("overflow.json: invalid JSON"));
  EXPECT_THAT(outcome.refusal, HasSubstr("1e400"));
}

TEST(FuzzCorpus, DeepNestingIsRefusedBeforeItCanExhaustTheStack) {
  // Was: the error message dumped the bad value recursively; 300000 levels overflowed the stack.
  const int depth = 300000;
  const std::string text =
      "{\"name\": " + std::string(depth, '[') + std::string(depth, ']') + ", \"ais\": []}";
  const Outcome outcome = attempt("deep.json", [&] { parse_experiment_config(text, "deep.json"); });
  EXPECT_THAT(outcome.refusal, HasSubstr("deep.json: invalid JSON: nested deeper than 64 levels"));
}

TEST(FuzzCorpus, EveryPathNameInputIsAcceptedOrRefusedAsNamed) {
  const std::vector<fs::path> inputs = corpus("path_name");
  ASSERT_GE(inputs.size(), 5u);
  for (const fs::path& input : inputs) {
    const Outcome outcome =
        attempt(input, [&] { require_path_name(read_file(input), "", "name"); });
    EXPECT_EQ(outcome.accepted, starts_with(input, "valid-")) << input << outcome.refusal;
  }
}

// The run-sidecar fuzzer's reading (tests/fuzz/run_sidecar_fuzzer.cpp): the input as the
// run.json of a fixed run folder, merged.
TEST(FuzzCorpus, EveryRunSidecarInputIsMergedOrRefusedWithAnInputError) {
  const std::vector<fs::path> inputs = corpus("run_sidecar");
  ASSERT_GE(inputs.size(), 5u);
  for (const fs::path& input : inputs) {
    testing::TemporaryFolder scratch;
    fuzz::write_run_folder(scratch.path() / "source", read_file(input));
    const Outcome outcome =
        attempt(input, [&] { merge_results({scratch.path() / "source"}, scratch.path() / "out"); });
    EXPECT_EQ(outcome.accepted, starts_with(input, "valid-")) << input << outcome.refusal;
    if (!outcome.accepted) {
      EXPECT_FALSE(fs::exists(scratch.path() / "out" / "r2.csv")) << input;
    }
  }
}

}  // namespace
}  // namespace abcirl
