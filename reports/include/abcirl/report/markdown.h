#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/numerics/statistics.h>

namespace abcirl::report {

/// Column alignment of a Markdown table.
enum class Align { kLeft, kRight };

/// A GitHub-flavoured Markdown table built row by row; render() gives the same text for the
/// same cells, so REPORT.md is byte-identical between regenerations.
class MarkdownTable {
 public:
  struct Column {
    std::string title;
    Align align = Align::kLeft;
  };

  explicit MarkdownTable(std::vector<Column> columns);

  /// Appends a row; throws std::invalid_argument when it has a different number of cells.
  void add_row(std::vector<std::string> cells);

  std::size_t row_count() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }

  /// The table as Markdown lines, header and separator first; '|' in a cell is escaped and
  /// an empty cell is written as a single space so that every row has every column.
  std::string render() const;

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

/// Magnitudes from which format_fixed() switches to scientific notation, so that a cell stays
/// short (an R-squared of -1.7e+24 happens when a subset's steps are all alike).
inline constexpr double kScientificFrom = 1e10;

/// `value` with exactly `decimals` digits after the point (std::to_chars, so no locale), or
/// as "-1.70e+24" (3 significant digits) from kScientificFrom on (evaluation counts of up to
/// ten digits stay exact); a negative zero is printed
/// as zero. Throws std::logic_error for a non-finite value.
std::string format_fixed(double value, int decimals);

/// `value` with `decimals` digits, or "n/a" when there is none.
std::string format_fixed_or_na(const std::optional<double>& value, int decimals);
/// The same for a double: "n/a" when it is not finite.
std::string format_fixed_or_na(double value, int decimals);

/// "median [Q1, Q3]", each with `decimals` digits, or "n/a" for an empty sample.
std::string format_summary(const std::optional<Summary>& summary, int decimals);

/// "k/n", the count of values that satisfy a condition out of all values.
std::string format_ratio(int count, int total);

/// A share in [0, 1] as a percentage with `decimals` digits and a '%' sign.
std::string format_percent(double share, int decimals);

/// `items` in order with `separator` between them ("" for none).
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

/// `text` as a Markdown code span (`text`), as method labels and column names are printed.
std::string code_span(const std::string& text);

/// Every item as a code span, joined by ", ".
std::string code_span_list(const std::vector<std::string>& items);

}  // namespace abcirl::report
