#include <sstream>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/ownership.h>

namespace abcirl {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kChecksumDigits = 16;  // fingerprint(): 16 hex digits

bool is_checksum(std::string_view text) {
  return text.size() == kChecksumDigits &&
         text.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

}  // namespace

std::optional<OwnershipRecord> OwnershipRecord::read(const fs::path& file) {
  std::error_code error;
  if (!fs::exists(fs::symlink_status(file, error))) return std::nullopt;
  const std::string text = read_file(file, std::uintmax_t{64} << 20);
  const auto refuse = [&](const std::string& why) -> InputError {
    return InputError(file.string() + ": " + why +
                      ": expected the record of the files abcirl wrote here (edited, damaged or "
                      "not written by abcirl); move the folder's files away or remove the record "
                      "if they are yours");
  };
  const std::size_t last = text.rfind("\nend ");
  if (last == std::string::npos || text.empty() || text.back() != '\n') {
    throw refuse("no end line");
  }
  const std::string body = text.substr(0, last + 1);
  const std::string recorded = text.substr(last + 5, text.size() - last - 6);
  if (!is_checksum(recorded) || fingerprint(body) != recorded) {
    throw refuse("its checksum does not match its lines");
  }
  OwnershipRecord record;
  std::istringstream in(body);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && line.rfind("# ", 0) == 0) {
      record.comment_ = line.substr(2);
      first = false;
      continue;
    }
    first = false;
    const std::size_t space = line.find(' ');
    if (space != kChecksumDigits || !is_checksum(line.substr(0, space)) ||
        space + 1 >= line.size()) {
      throw refuse("a malformed line '" + line.substr(0, 80) + "'");
    }
    record.files_[line.substr(space + 1)].insert(line.substr(0, space));
  }
  return record;
}

void OwnershipRecord::add(const std::string& path, std::string_view content) {
  files_[path].insert(fingerprint(content));
}

void OwnershipRecord::add_checksum(const std::string& path, const std::string& checksum) {
  files_[path].insert(checksum);
}

void OwnershipRecord::remove(const std::string& path) { files_.erase(path); }

bool OwnershipRecord::owns(const std::string& path, std::string_view content) const {
  const auto found = files_.find(path);
  return found != files_.end() && found->second.count(fingerprint(content)) > 0;
}

std::set<std::string> OwnershipRecord::paths() const {
  std::set<std::string> paths;
  for (const auto& [path, checksums] : files_) paths.insert(path);
  return paths;
}

std::string OwnershipRecord::text() const {
  std::string body = "# " + comment_ + "\n";
  for (const auto& [path, checksums] : files_) {
    for (const std::string& checksum : checksums) body += checksum + " " + path + "\n";
  }
  return body + "end " + fingerprint(body) + "\n";
}

void OwnershipRecord::write(const fs::path& file) const { write_file_atomically(file, text()); }

std::optional<std::string> foreign_file_problem(const fs::path& folder,
                                                const OwnershipRecord* record,
                                                const std::string& path) {
  const fs::path file = folder / path;
  std::error_code error;
  const fs::file_status status = fs::symlink_status(file, error);
  if (!fs::exists(status)) return std::nullopt;
  if (!fs::is_regular_file(status)) {
    return file.string() + ": exists and is not a file abcirl wrote (a folder, link or device)";
  }
  if (!record || !record->lists(path)) {
    return file.string() + ": exists, and abcirl did not write it (its record " +
           (record ? std::string("does not list it") : std::string("is missing")) + ")";
  }
  if (!record->owns(path, read_file(file))) {
    return file.string() +
           ": changed since abcirl wrote it (its checksum is not the one "
           "abcirl recorded): it may hold someone's edits";
  }
  return std::nullopt;
}

}  // namespace abcirl
