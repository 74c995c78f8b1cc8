#pragma once

#include <abcirl/world/geometry.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace abcirl::testing {

/// Path of a file under tests/data/.
std::filesystem::path data_path(const std::string& relative);

/// |actual - expected| <= absolute + relative * |expected|, with both values in the message.
::testing::AssertionResult near(double actual, double expected, double absolute,
                                double relative = 0.0);

/// Componentwise near() for points.
::testing::AssertionResult points_near(const Vec2& actual, const Vec2& expected,
                                       double absolute);

/// A fresh empty folder under the system temporary folder, removed by the destructor.
class TemporaryFolder {
 public:
  TemporaryFolder();
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace abcirl::testing
