#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/world/simulation.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;
using testing::replace_first;

class Wander : public Policy {
 public:
  Decision decide(const DecisionContext& context) override {
    return {1 + (context.t * 37) % 360,
            context.t % 3 == 0 ? ControllerRole::kSecondary : ControllerRole::kPrimary};
  }
};

Trajectory small_run() {
  WorldOptions options;
  options.max_transitions = 12;
  options.obstacles.count = 5;
  Wander policy;
  return simulate(options, generate_obstacle_set(7, options.obstacles), policy);
}

TEST(TrajectoryIo, RoundTripsExactlyWithInitialObstacles) {
  testing::TemporaryFolder folder;
  const Trajectory run = small_run();
  const TrajectoryFiles files{folder.path() / "run.transitions.csv",
                              folder.path() / "run.obstacles.csv"};
  write_trajectory(run, files, "a comment\nover two lines");
  const Trajectory back = read_trajectory(files);
  ASSERT_EQ(back.size(), run.size());
  for (int k = 0; k < run.size(); ++k) {
    EXPECT_EQ(back.transitions[k].position, run.transitions[k].position);
    EXPECT_EQ(back.transitions[k].next_position, run.transitions[k].next_position);
    EXPECT_EQ(back.transitions[k].heading, run.transitions[k].heading);
    EXPECT_EQ(back.transitions[k].controller, run.transitions[k].controller);
    EXPECT_EQ(back.obstacles[k], run.obstacles[k]);
  }
}

// An initial state is expanded to obstacles x steps positions in memory; beyond the limit the
// file is refused with the counts, before anything is allocated.
TEST(TrajectoryIo, RefusesAnInitialStateWhoseExpansionExceedsTheLimit) {
  testing::TemporaryFolder folder;
  const Trajectory run = small_run();  // 5 obstacles, 12 steps: 60 positions
  const TrajectoryFiles files{folder.path() / "run.transitions.csv",
                              folder.path() / "run.obstacles.csv"};
  write_trajectory(run, files, "");
  TrajectoryChecks checks;
  checks.max_track_positions = 60;
  EXPECT_EQ(read_trajectory(files, {}, checks).obstacles.size(), 12u);
  checks.max_track_positions = 59;
  const std::string message = testing::input_error_of([&] { read_trajectory(files, {}, checks); });
  EXPECT_THAT(message, HasSubstr("run.obstacles.csv"));
  EXPECT_THAT(message, HasSubstr("5 obstacles over 12 steps are 60 positions"));
  EXPECT_THAT(message, HasSubstr("at most 59"));
  EXPECT_THAT(message, HasSubstr("--max-track-positions"));
}

TEST(TrajectoryIo, RoundTripsExactlyWithPerStepObstacles) {
  testing::TemporaryFolder folder;
  Trajectory run = small_run();
  run.initial_obstacles.reset();  // as recorded data would be
  const TrajectoryFiles files{folder.path() / "t.csv", folder.path() / "o.csv"};
  write_trajectory(run, files, "");
  const Trajectory back = read_trajectory(files);
  EXPECT_FALSE(back.initial_obstacles.has_value());
  for (int k = 0; k < run.size(); ++k) EXPECT_EQ(back.obstacles[k], run.obstacles[k]);
}

// Writes a valid trajectory, applies `edit` to the transitions text, and expects the reader to
// refuse it with a message containing every one of `expected`.
void expect_rejected(const std::function<std::string(std::string)>& edit,
                     const std::vector<std::string>& expected) {
  testing::TemporaryFolder folder;
  const TrajectoryFiles files{folder.path() / "t.csv", folder.path() / "o.csv"};
  write_trajectory(small_run(), files, "");
  write_file_atomically(files.transitions, edit(read_file(files.transitions)));
  const std::string message = testing::input_error_of([&] { read_trajectory(files); });
  for (const std::string& part : expected) EXPECT_THAT(message, HasSubstr(part));
}

// Replaces field `column` (0-based) of line `line` (1-based) of a CSV text.
std::string replace_field(std::string text, int line, int column, const std::string& value) {
  std::size_t start = 0;
  for (int k = 1; k < line; ++k) start = text.find('\n', start) + 1;
  for (int k = 0; k < column; ++k) start = text.find(',', start) + 1;
  const std::size_t end = text.find_first_of(",\n", start);
  return text.replace(start, end - start, value);
}

TEST(TrajectoryIo, RejectsATruncatedFile) {
  expect_rejected([](std::string text) { return text.substr(0, text.size() - 20); },
                  {"t.csv:13:", "fields: expected 9", "truncated"});
}

TEST(TrajectoryIo, RejectsANonNumber) {
  expect_rejected([](std::string text) { return replace_first(text, "\n1,", "\n1x,"); },
                  {"t.csv:3:1", "'t'", "'1x'", "integer"});
}

TEST(TrajectoryIo, RejectsAWrongColumnCount) {
  expect_rejected(
      [](std::string text) { return replace_first(text, ",primary\n", ",primary,9\n"); },
      {"10 fields: expected 9"});
}

TEST(TrajectoryIo, RejectsAHeadingOutsideTheRange) {
  // Row t = 0 has heading 1 (1 + 0 * 37).
  expect_rejected(
      [](std::string text) { return replace_first(text, "\n0,25,0,1,", "\n0,25,0,361,"); },
      {"t.csv:2:4", "'heading' = '361'", "1..360"});
}

TEST(TrajectoryIo, RejectsAStepThatIsNotOneMove) {
  expect_rejected([](std::string text) { return replace_field(text, 2, 4, "25.5"); },
                  {"t.csv:2:5", "step length", "expected 0.13"});
}

TEST(TrajectoryIo, RejectsAHeadingThatDoesNotMatchTheStep) {
  expect_rejected([](std::string text) { return replace_field(text, 2, 3, "2"); },
                  {"t.csv:2:4", "'heading' = 2", "does not point"});
}

TEST(TrajectoryIo, RejectsInconsistentTimeIndices) {
  expect_rejected([](std::string text) { return replace_first(text, "\n4,", "\n5,"); },
                  {"t.csv:6:1", "'5'", "t = 4"});
}

TEST(TrajectoryIo, RejectsAMissingFileAndAWrongHeader) {
  EXPECT_THROW(read_transitions("/nonexistent/t.csv"), InputError);
  expect_rejected([](std::string text) { return replace_first(text, "heading", "bearing"); },
                  {"t.csv:1", "expected 't,x,y,heading"});
}

// Recorded data need not say who was in control: no controller column, or "unknown" in every
// row (docs/formats.md); mixing "unknown" with roles is refused with the row.
TEST(TrajectoryIo, ControllerColumnIsOptional) {
  testing::TemporaryFolder folder;
  Trajectory run = small_run();
  const TrajectoryFiles files{folder.path() / "run.transitions.csv",
                              folder.path() / "run.obstacles.csv"};
  write_trajectory(run, files, "");
  const std::string text = read_file(files.transitions);
  // Drop the last column of every line.
  std::string without;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    const std::string line = text.substr(begin, end - begin);
    without += line.substr(0, line.rfind(',')) + "\n";
    begin = end + 1;
  }
  write_file_atomically(files.transitions, without);
  const Trajectory unlabelled = read_trajectory(files);
  EXPECT_FALSE(unlabelled.controllers_known);
  ASSERT_EQ(unlabelled.size(), run.size());
  for (const Transition& step : unlabelled.transitions) {
    EXPECT_EQ(step.controller, ControllerRole::kPrimary);
  }
  // Written back, the unknown labels stay unknown.
  write_trajectory(unlabelled, files, "");
  EXPECT_THAT(read_file(files.transitions), HasSubstr(",unknown\n"));
  EXPECT_FALSE(read_trajectory(files).controllers_known);

  write_trajectory(run, files, "");
  EXPECT_TRUE(read_trajectory(files).controllers_known);
  std::string mixed = read_file(files.transitions);
  const std::size_t first = mixed.find(",primary\n");
  ASSERT_NE(first, std::string::npos);
  mixed.replace(first, 9, ",unknown\n");
  write_file_atomically(files.transitions, mixed);
  const std::string message = testing::input_error_of([&] { read_trajectory(files); });
  EXPECT_THAT(message, HasSubstr("'unknown'"));
  EXPECT_THAT(message, HasSubstr("run.transitions.csv:"));
}

}  // namespace
}  // namespace abcirl
