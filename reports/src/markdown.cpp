#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include <abcirl/report/markdown.h>

namespace abcirl::report {

MarkdownTable::MarkdownTable(std::vector<Column> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("MarkdownTable: no columns");
}

void MarkdownTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) {
    throw std::invalid_argument("MarkdownTable: a row of " + std::to_string(cells.size()) +
                                " cells in a table of " + std::to_string(columns_.size()) +
                                " columns");
  }
  rows_.push_back(std::move(cells));
}

namespace {

std::string escape_cell(const std::string& text) {
  if (text.empty()) return " ";
  std::string escaped;
  for (const char c : text) {
    if (c == '|') escaped += '\\';
    escaped += (c == '\n') ? ' ' : c;
  }
  return escaped;
}

}  // namespace

std::string MarkdownTable::render() const {
  // Appends piece by piece: `" " + std::string` trips a false -Wrestrict in GCC 12.
  auto add_row_text = [](std::string& text, const std::vector<std::string>& cells) {
    text += '|';
    for (const std::string& cell : cells) {
      text += ' ';
      text += escape_cell(cell);
      text += " |";
    }
    text += '\n';
  };
  std::string text;
  std::vector<std::string> titles;
  for (const Column& column : columns_) titles.push_back(column.title);
  add_row_text(text, titles);
  text += '|';
  for (const Column& column : columns_)
    text += column.align == Align::kRight ? " ---: |" : " --- |";
  text += '\n';
  for (const std::vector<std::string>& row : rows_) add_row_text(text, row);
  return text;
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) throw std::logic_error("format_fixed: non-finite value");
  std::array<char, 64> buffer{};
  if (std::abs(value) >= kScientificFrom) {
    const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                            std::chars_format::scientific, 2);
    if (error != std::errc()) throw std::logic_error("format_fixed: to_chars failed");
    return std::string(buffer.data(), end);
  }
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                          std::chars_format::fixed, decimals);
  if (error != std::errc()) throw std::logic_error("format_fixed: to_chars failed");
  const std::string_view text(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
  // "-0.000" would make two equal numbers print differently.
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string_view::npos) {
    return std::string(text.substr(1));
  }
  return std::string(text);
}

std::string format_fixed_or_na(const std::optional<double>& value, int decimals) {
  return value ? format_fixed(*value, decimals) : std::string("n/a");
}

std::string format_fixed_or_na(double value, int decimals) {
  return std::isfinite(value) ? format_fixed(value, decimals) : std::string("n/a");
}

std::string format_summary(const std::optional<Summary>& summary, int decimals) {
  if (!summary) return "n/a";
  return format_fixed(summary->median, decimals) + " [" +
         format_fixed(summary->lower_quartile, decimals) + ", " +
         format_fixed(summary->upper_quartile, decimals) + "]";
}

std::string format_ratio(int count, int total) {
  return std::to_string(count) + "/" + std::to_string(total);
}

std::string format_percent(double share, int decimals) {
  return format_fixed(100.0 * share, decimals) + "%";
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (std::size_t k = 0; k < items.size(); ++k) text += (k ? separator : "") + items[k];
  return text;
}

std::string code_span(const std::string& text) { return "`" + text + "`"; }

std::string code_span_list(const std::vector<std::string>& items) {
  std::vector<std::string> quoted;
  for (const std::string& item : items) quoted.push_back(code_span(item));
  return join(quoted);
}

}  // namespace abcirl::report
