#include <algorithm>
#include <charconv>
#include <cmath>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.emplace_back(line.substr(start));
      return fields;
    }
    fields.emplace_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string shown_text(std::string_view text) {
  constexpr std::size_t kShown = 40;
  std::string shown(text.substr(0, kShown));
  if (text.size() > kShown) shown += "...";
  return "'" + shown + "'";
}

}  // namespace

CsvRow::CsvRow(const std::string* source, const std::vector<std::string>* header, std::size_t line,
               std::vector<std::string> fields)
    : source_(source), header_(header), line_(line), fields_(std::move(fields)) {}

std::string CsvRow::where(std::size_t column) const {
  return *source_ + ":" + std::to_string(line_) + ":" + std::to_string(column + 1);
}

void CsvRow::fail(std::size_t column, const std::string& expected) const {
  const std::string name = column < header_->size() ? (*header_)[column] : "?";
  throw InputError(
      describe_bad_value(where(column), name, shown_text(fields_.at(column)), expected));
}

double CsvRow::number(std::size_t column) const {
  const std::string& text = fields_.at(column);
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  if (text.empty() || error != std::errc() || end != last || !std::isfinite(value)) {
    fail(column, "a finite number");
  }
  return value;
}

long long CsvRow::integer(std::size_t column) const {
  const std::string& text = fields_.at(column);
  long long value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  // "+180" is how some tools write a positive number; from_chars refuses the sign.
  if (text.size() > 1 && *first == '+' && first[1] != '-') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  if (text.empty() || error != std::errc() || end != last) {
    fail(column, "an integer");
  }
  return value;
}

CsvTable CsvTable::read(const std::filesystem::path& path) {
  // The plain file or its compressed form, whichever is stored (docs/formats.md).
  const std::filesystem::path stored = stored_file(path);
  return parse(read_text(stored), stored.string());
}

CsvTable CsvTable::parse(std::string_view text, std::string source_name) {
  CsvTable table;
  table.source_ = std::make_shared<const std::string>(std::move(source_name));
  const std::string& source = *table.source_;
  // A UTF-8 byte order mark, which spreadsheet programs write at the start of a CSV file.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    text.remove_prefix(kByteOrderMark.size());
    // A second one (a file saved with a mark by two programs in turn) would become part of the
    // first header name or comment, and the message would be about field counts.
    if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
      throw InputError(source +
                       ":1: a second UTF-8 byte order mark (EF BB BF) after the first: "
                       "expected at most one at the start of the file (save it again as "
                       "plain UTF-8)");
    }
  }
  std::vector<std::string> header;
  bool have_header = false;
  std::size_t line_number = 0;
  std::size_t position = 0;
  while (position < text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find('\0') != std::string_view::npos) {
      throw InputError(source + ":" + std::to_string(line_number) +
                       ": binary data (a NUL byte): expected CSV text");
    }
    if (!have_header) {
      if (!line.empty() && line.front() == '#') {
        table.comments_.emplace_back(line.substr(1));
        continue;
      }
      if (line.empty()) {
        throw InputError(source + ":" + std::to_string(line_number) +
                         ": blank line: expected the CSV header");
      }
      header = split_fields(line);
      table.header_ = std::make_shared<const std::vector<std::string>>(header);
      have_header = true;
      continue;
    }
    if (line.empty()) {
      // Blank lines at the end of a file (editors and exports add them) end the table.
      if (text.find_first_not_of("\r\n", std::min(position, text.size())) ==
          std::string_view::npos) {
        break;
      }
      throw InputError(source + ":" + std::to_string(line_number) +
                       ": blank line: expected a row of " + std::to_string(header.size()) +
                       " fields");
    }
    std::vector<std::string> fields = split_fields(line);
    if (fields.size() != header.size()) {
      throw InputError(source + ":" + std::to_string(line_number) + ": " +
                       std::to_string(fields.size()) + " fields: expected " +
                       std::to_string(header.size()) + " (the header's count)" +
                       (position >= text.size() ? "; the file may be truncated" : ""));
    }
    table.rows_.emplace_back(table.source_.get(), table.header_.get(), line_number,
                             std::move(fields));
  }
  if (!have_header) throw InputError(source + ": empty file: expected a CSV header");
  return table;
}

CsvTable CsvTable::concatenate(std::vector<CsvTable> parts, std::string source_name) {
  CsvTable table;
  table.source_ = std::make_shared<const std::string>(std::move(source_name));
  table.header_ =
      parts.empty() ? std::make_shared<const std::vector<std::string>>() : parts.front().header_;
  std::size_t rows = 0;
  for (const CsvTable& part : parts) {
    if (*part.header_ != *table.header_) {
      throw InputError(*part.source_ + ":" + std::to_string(part.comments_.size() + 1) +
                       ": header differs from " + *parts.front().source_ +
                       "'s: expected one table in every run folder");
    }
    rows += part.rows_.size();
  }
  table.rows_.reserve(rows);
  for (CsvTable& part : parts) {
    table.rows_.insert(table.rows_.end(), std::make_move_iterator(part.rows_.begin()),
                       std::make_move_iterator(part.rows_.end()));
    table.part_sources_.push_back(std::move(part.source_));
    table.part_headers_.push_back(std::move(part.header_));
    table.part_sources_.insert(table.part_sources_.end(), part.part_sources_.begin(),
                               part.part_sources_.end());
    table.part_headers_.insert(table.part_headers_.end(), part.part_headers_.begin(),
                               part.part_headers_.end());
  }
  return table;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_->size(); ++i) {
    if ((*header_)[i] == name) return i;
  }
  throw InputError(*source_ + ": missing column '" + std::string(name) + "'");
}

void CsvTable::require_header(const std::vector<std::string>& expected) const {
  if (*header_ == expected) return;
  std::string want;
  for (const std::string& name : expected) want += (want.empty() ? "" : ",") + name;
  std::string got;
  for (const std::string& name : *header_) got += (got.empty() ? "" : ",") + name;
  const std::size_t header_line = comments_.size() + 1;
  throw InputError(*source_ + ":" + std::to_string(header_line) + ": header '" + got +
                   "': expected '" + want + "'");
}

}  // namespace abcirl
