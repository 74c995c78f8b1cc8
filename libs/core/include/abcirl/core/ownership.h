#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace abcirl {

/// The record of the files an abcirl program wrote into a folder, each with the checksum
/// (core fingerprint()) of the bytes it wrote: a file may be replaced or removed by abcirl only
/// when the record lists it with its present checksum, so a file that someone else wrote, or
/// edited since, is never lost. The record ends with the checksum of its own text, so a
/// hand-written or edited record (or a file that merely has its name) proves nothing.
///
/// The text is one "<checksum> <relative path>" line per file after a comment line, and a last
/// line "end <checksum of every line before it>". A path may be listed with several checksums:
/// while files are being replaced, the record lists the old and the new bytes of each, so that
/// a process killed between two renames leaves a folder whose every file is still accounted
/// for (docs/formats.md, "Who owns a file").
class OwnershipRecord {
 public:
  OwnershipRecord() = default;
  explicit OwnershipRecord(std::string comment) : comment_(std::move(comment)) {}

  /// The record in `file`; nullopt when it is missing. Throws InputError naming the file when it
  /// exists but is not a record abcirl wrote (a bad end line or checksum, a malformed line).
  static std::optional<OwnershipRecord> read(const std::filesystem::path& file);

  /// Lists `path` (relative, '/' separators) with the checksum of `content`.
  void add(const std::string& path, std::string_view content);
  /// Lists `path` with a checksum already computed.
  void add_checksum(const std::string& path, const std::string& checksum);
  /// Drops every checksum of `path`.
  void remove(const std::string& path);

  /// True when `path` is listed with the checksum of `content`.
  bool owns(const std::string& path, std::string_view content) const;
  bool lists(const std::string& path) const { return files_.count(path) > 0; }
  std::set<std::string> paths() const;

  /// The text written to the record's file.
  std::string text() const;
  /// Writes the record to `file` atomically (write_file_atomically).
  void write(const std::filesystem::path& file) const;

 private:
  std::string comment_ = "files an abcirl program wrote here, with their checksums";
  std::map<std::string, std::set<std::string>> files_;
};

/// Why abcirl may not replace or remove `folder / path`, or nullopt when it may: the file does
/// not exist, or `record` lists it with its present checksum. The reason names the file and
/// says whether abcirl never wrote it or it changed since.
std::optional<std::string> foreign_file_problem(const std::filesystem::path& folder,
                                                const OwnershipRecord* record,
                                                const std::string& path);

}  // namespace abcirl
