#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <abcirl/core/format.h>

namespace abcirl {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

double parsed(const std::string& text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_TRUE(error == std::errc() && end == text.data() + text.size()) << text;
  return value;
}

// A non-finite value must never reach a result file as "nan" or "inf" text: the
// formatters refuse it, and callers that may hold one write n/a with a note instead.
TEST(Format, NonFiniteValuesAreRefusedNotWritten) {
  for (const double bad : {kNan, kInfinity, -kInfinity}) {
    EXPECT_THROW(format_double(bad), std::logic_error);
    EXPECT_THROW(format_significant(bad, 8), std::logic_error);
    EXPECT_EQ(format_or_na(bad), "n/a");
  }
}

TEST(Format, ShortestTextReadsBackToTheSameDouble) {
  for (const double value : {0.1, 1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -2.5, 0.55,
                             24.870000000000001, 123456789.125}) {
    const std::string text = format_double(value);
    EXPECT_EQ(parsed(text), value) << text;
    EXPECT_EQ(format_or_na(value), text);
  }
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(-0.0), "0");  // files never differ by the sign of a zero
  EXPECT_EQ(format_significant(-0.0, 8), "0");
}

TEST(Format, SignificantDigits) {
  EXPECT_EQ(format_significant(1.0 / 3.0, 8), "0.33333333");
  EXPECT_EQ(format_significant(123456789.0, 3), "1.23e+08");
}

TEST(Format, CsvFieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace abcirl
