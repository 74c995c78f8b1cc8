#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <stdexcept>
#include <sys/stat.h>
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

namespace {

std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes a descriptor on every path out of read_file().
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever. It has no
  // effect on a regular file, the only kind read below.
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    throw InputError(path.string() + ": cannot open file for reading (" + std::strerror(errno) +
                     ")");
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    throw InputError(path.string() + ": " + file_kind(info.st_mode) + ": expected a regular file");
  }
  std::string content;
  if (static_cast<std::uintmax_t>(info.st_size) <= max_bytes) {
    content.reserve(static_cast<std::size_t>(info.st_size));
  }
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      throw InputError(path.string() + ": read error (" + std::strerror(errno) + ")");
    }
    if (got == 0) break;
    if (content.size() + static_cast<std::size_t>(got) > max_bytes) {
      throw InputError(path.string() + ": more than " + std::to_string(max_bytes) +
                       " bytes: expected at most " + std::to_string(max_bytes) + " bytes");
    }
    content.append(buffer, static_cast<std::size_t>(got));
  }
  return content;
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

bool is_stale_partial(const std::filesystem::path& path) {
  if (!is_partial_file(path)) return false;
  const std::optional<PartialWriter> writer = partial_writer(path);
  if (!writer) return true;  // no pid: no writer can own it
  if (!writer->host.empty() && writer->host != host_name()) return false;
  return ::kill(static_cast<pid_t>(writer->pid), 0) != 0 && errno == ESRCH;
}

void remove_stale_partials(const std::filesystem::path& folder) {
  std::error_code missing;
  for (const auto& entry : std::filesystem::directory_iterator(folder, missing)) {
    if (is_stale_partial(entry.path())) std::filesystem::remove_all(entry.path());
  }
}

}  // namespace abcirl
