#include "support/test_support.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>

namespace abcirl::testing {

std::filesystem::path data_path(const std::string& relative) {
  return std::filesystem::path(ABCIRL_TEST_DATA_DIR) / relative;
}

::testing::AssertionResult near(double actual, double expected, double absolute, double relative) {
  const double tolerance = absolute + relative * std::abs(expected);
  if (std::abs(actual - expected) <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream message;
  message.precision(17);
  message << actual << " differs from expected " << expected << " by "
          << std::abs(actual - expected) << " > tolerance " << tolerance;
  return ::testing::AssertionFailure() << message.str();
}

::testing::AssertionResult points_near(const Vec2& actual, const Vec2& expected, double absolute) {
  const double distance = (actual - expected).cwiseAbs().maxCoeff();
  if (distance <= absolute) return ::testing::AssertionSuccess();
  std::ostringstream message;
  message.precision(17);
  message << "(" << actual.x() << ", " << actual.y() << ") differs from (" << expected.x() << ", "
          << expected.y() << ") by " << distance << " > " << absolute;
  return ::testing::AssertionFailure() << message.str();
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::map<std::string, std::string> files_under(const std::filesystem::path& root,
                                               const std::string& skipped) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file() || entry.path().filename() == skipped) continue;
    files[std::filesystem::relative(entry.path(), root).string()] = read_file(entry.path());
  }
  return files;
}

Trajectory fixture_trajectory() {
  const CsvTable transitions = CsvTable::read(data_path("fixtures/ai1-exp1-set1-transitions.csv"));
  const CsvTable obstacles =
      CsvTable::read(data_path("fixtures/ai1-exp1-set1-obstacles-t180-199.csv"));
  std::map<int, std::vector<Vec2>> by_step;
  for (const CsvRow& row : obstacles.rows()) {
    by_step[static_cast<int>(row.integer(0))].emplace_back(row.number(2), row.number(3));
  }
  Trajectory trajectory;
  for (const auto& [t, positions] : by_step) {
    const CsvRow& row = transitions.rows()[static_cast<std::size_t>(t)];
    Transition step;
    step.t = t;
    step.position = Vec2(row.number(1), row.number(2));
    step.heading = static_cast<int>(row.integer(3));
    step.next_position = Vec2(row.number(4), row.number(5));
    step.goal = Vec2(row.number(6), row.number(7));
    trajectory.transitions.push_back(step);
    Points points(2, static_cast<Eigen::Index>(positions.size()));
    for (std::size_t j = 0; j < positions.size(); ++j) {
      points.col(static_cast<Eigen::Index>(j)) = positions[j];
    }
    trajectory.obstacles.push_back(points);
  }
  return trajectory;
}

}  // namespace abcirl::testing
