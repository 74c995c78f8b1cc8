#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include <abcirl/core/error.h>
#include <abcirl/core/temporary_folder.h>
#include <abcirl/world/geometry.h>
#include <abcirl/world/trajectory.h>

namespace abcirl::testing {

/// Path of a file under tests/data/.
std::filesystem::path data_path(const std::string& relative);

/// |actual - expected| <= absolute + relative * |expected|, with both values in the message.
::testing::AssertionResult near(double actual, double expected, double absolute,
                                double relative = 0.0);

/// Componentwise near() for points.
::testing::AssertionResult points_near(const Vec2& actual, const Vec2& expected, double absolute);

/// The message of the InputError that `action` throws; a test failure (and "") when it throws
/// nothing. Any other exception propagates and fails the test as GoogleTest reports it.
template <typename Action>
std::string input_error_of(const Action& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

/// `text` with its first `from` replaced by `to`; a test failure when `text` holds no `from`.
std::string replace_first(std::string text, const std::string& from, const std::string& to);

/// Every regular file under `root` by relative path, with its bytes; files named `skipped`
/// (e.g. the wall-clock "timings.csv.zst") left out.
std::map<std::string, std::string> files_under(const std::filesystem::path& root,
                                               const std::string& skipped = "");

/// Transitions 180-199 of the fixture run (AI 1, Experiment 1, obstacle set 1: tests/data/
/// fixtures/ai1-exp1-set1-*) with the obstacle positions recorded for them.
Trajectory fixture_trajectory();

/// A fresh empty folder under the system temporary folder ("abcirl-test-XXXXXX"), removed by
/// the destructor: core's TemporaryFolder with the tests' prefix.
class TemporaryFolder : public abcirl::TemporaryFolder {
 public:
  TemporaryFolder() : abcirl::TemporaryFolder("abcirl-test") {}
};

}  // namespace abcirl::testing
