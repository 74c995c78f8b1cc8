#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace abcirl {

/// One data row of a CSV table, with the file and line it came from so that every error can
/// name them.
class CsvRow {
 public:
  CsvRow(const std::string* source, const std::vector<std::string>* header, std::size_t line,
         std::vector<std::string> fields);

  std::size_t line() const { return line_; }
  std::size_t size() const { return fields_.size(); }
  const std::string& text(std::size_t column) const { return fields_.at(column); }

  /// The field of `column` (0-based) as a finite double; throws InputError naming
  /// file:line:column, the column's name and the text otherwise.
  double number(std::size_t column) const;
  /// The field as an integer (an optional '+', no fraction, no exponent); throws InputError
  /// otherwise.
  long long integer(std::size_t column) const;
  /// "file:line:column" of a field (column 0-based here, printed 1-based).
  std::string where(std::size_t column) const;
  /// Throws InputError "file:line:column: 'name' = text: expected ...".
  [[noreturn]] void fail(std::size_t column, const std::string& expected) const;

 private:
  const std::string* source_;
  const std::vector<std::string>* header_;
  std::size_t line_;
  std::vector<std::string> fields_;
};

/// A whole CSV file read into memory: a UTF-8 byte order mark at the start is skipped, leading
/// lines starting with '#' are comments, the first other line is the header, every further
/// line must have as many fields as the header, and blank lines at the end are ignored.
/// Fields are split on ',' (no quoting: abcirl's numeric tables never need it).
class CsvTable {
 public:
  /// Reads `path`, or its compressed form `path`.zst when only that exists (compressed_file.h:
  /// stored_file(), read_text()); throws InputError for a missing or unreadable file, corrupt
  /// compressed data, an empty file, a row whose field count differs from the header's (this is
  /// how a truncated file shows), or a blank line between rows.
  static CsvTable read(const std::filesystem::path& path);
  /// Parses `text` as if read from a file named `source_name`.
  static CsvTable parse(std::string_view text, std::string source_name);
  /// The rows of `parts`, in order, as one table named `source_name` (a results folder's
  /// table over its run folders: docs/formats.md, "Results folders"). Each row still names the
  /// file and line it came from. Throws InputError naming the first part whose header differs
  /// from the first part's. With no parts: no header and no rows.
  static CsvTable concatenate(std::vector<CsvTable> parts, std::string source_name);

  const std::string& source() const { return *source_; }
  const std::vector<std::string>& header() const { return *header_; }
  const std::vector<std::string>& comments() const { return comments_; }
  const std::vector<CsvRow>& rows() const { return rows_; }
  /// Index of the named column; throws InputError naming the file when it is missing.
  std::size_t column(std::string_view name) const;
  /// Throws InputError unless the header is exactly `expected`, in order.
  void require_header(const std::vector<std::string>& expected) const;

 private:
  // Shared so that rows keep valid pointers when the table is moved.
  std::shared_ptr<const std::string> source_;
  std::shared_ptr<const std::vector<std::string>> header_;
  std::vector<std::string> comments_;
  std::vector<CsvRow> rows_;
  // The files and headers of a concatenation's parts, which its rows point to.
  std::vector<std::shared_ptr<const std::string>> part_sources_;
  std::vector<std::shared_ptr<const std::vector<std::string>>> part_headers_;
};

}  // namespace abcirl
