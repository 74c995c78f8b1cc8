#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include <abcirl/core/format.h>

namespace abcirl {

std::string format_double(double value) {
  if (!std::isfinite(value)) {
    throw std::logic_error("format_double: non-finite value reached a result file");
  }
  if (value == 0.0) return "0";  // also maps -0 to 0 so files never differ by a sign bit
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc()) throw std::logic_error("format_double: to_chars failed");
  return std::string(buffer.data(), end);
}

std::string format_significant(double value, int digits) {
  if (!std::isfinite(value)) {
    throw std::logic_error("format_significant: non-finite value reached a result file");
  }
  if (value == 0.0) return "0";
  std::array<char, 48> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                          std::chars_format::general, digits);
  if (error != std::errc()) throw std::logic_error("format_significant: to_chars failed");
  return std::string(buffer.data(), end);
}

std::string format_or_na(double value) {
  return std::isfinite(value) ? format_double(value) : std::string("n/a");
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace abcirl
