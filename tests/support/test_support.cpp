#include "support/test_support.h"

#include <cmath>
#include <sstream>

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

}  // namespace abcirl::testing
