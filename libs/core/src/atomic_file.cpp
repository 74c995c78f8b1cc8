#include <cerrno>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

constexpr std::string_view kPartialMarker = ".partial-";

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  return path.string() + partial_suffix();
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_path(path_), ignored);
  }
}

void AtomicFile::stage() {
  if (committed_ || staged_) throw std::logic_error("AtomicFile staged twice: " + path_.string());
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  const std::filesystem::path temporary = temporary_path(path_);
  errno = 0;
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw_file_error("cannot open for writing", temporary.string());
  const std::string text = buffer_.str();
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) {
    const int reason = errno;
    out.close();
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    errno = reason;
    throw_file_error("cannot write", temporary.string());
  }
  staged_ = true;
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit called twice for " + path_.string());
  if (!staged_) stage();
  std::filesystem::rename(temporary_path(path_), path_);
  committed_ = true;
}

void commit_together(const std::vector<AtomicFile*>& files) {
  for (AtomicFile* file : files) file->stage();
  for (AtomicFile* file : files) file->commit();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file for reading");
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

bool is_partial_file(const std::filesystem::path& path) {
  return path.filename().string().find(kPartialMarker) != std::string::npos;
}

const std::string& host_name() {
  static const std::string name = [] {
    char buffer[256] = {};
    if (::gethostname(buffer, sizeof buffer - 1) != 0 || buffer[0] == '\0')
      return std::string("localhost");
    std::string text(buffer);
    // A file name must not hold a path separator.
    for (char& c : text) {
      if (c == '/') c = '_';
    }
    return text;
  }();
  return name;
}

std::string partial_suffix(std::string_view host, long long pid) {
  return std::string(kPartialMarker) + std::string(host) + "-" + std::to_string(pid);
}

std::string partial_suffix() { return partial_suffix(host_name(), ::getpid()); }

std::optional<PartialWriter> partial_writer(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::size_t marker = name.rfind(kPartialMarker);
  if (marker == std::string::npos) return std::nullopt;
  const std::string_view rest = std::string_view(name).substr(marker + kPartialMarker.size());
  const std::size_t dash = rest.rfind('-');
  PartialWriter writer;
  std::string_view pid_text = rest;
  if (dash != std::string_view::npos) {
    writer.host = std::string(rest.substr(0, dash));
    pid_text = rest.substr(dash + 1);
  }
  const auto [end, error] =
      std::from_chars(pid_text.data(), pid_text.data() + pid_text.size(), writer.pid);
  if (error != std::errc() || end != pid_text.data() + pid_text.size() || writer.pid <= 0) {
    return std::nullopt;
  }
  return writer;
}

}  // namespace abcirl
