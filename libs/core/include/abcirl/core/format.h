#pragma once

#include <string>
#include <string_view>

namespace abcirl {

/// Shortest decimal text that reads back to exactly `value` (std::to_chars), so result files
/// are byte-identical across runs and round-trip without loss. Non-finite values are an
/// error here: callers that may hold one write `format_or_na` instead (docs/model.md 5, n/a).
std::string format_double(double value);

/// `value` with `digits` significant digits (%.{digits}g), for compact tables.
std::string format_significant(double value, int digits);

/// `format_double(value)` when finite, otherwise "n/a".
std::string format_or_na(double value);

/// Quotes a CSV field when it holds a comma, quote or newline (RFC 4180).
std::string csv_field(std::string_view text);

}  // namespace abcirl
