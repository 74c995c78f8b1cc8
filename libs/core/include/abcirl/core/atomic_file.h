#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace abcirl {

/// An output file that appears under its final name only when complete: text goes to a
/// temporary sibling ("<name>" + partial_suffix()) and commit() renames it into place, which POSIX
/// makes atomic. If the object is destroyed without commit() (an exception, an interrupt) the
/// temporary is removed, so a reader never sees a half-written result.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return buffer_; }
  /// Writes the buffered text to the temporary and flushes it, without renaming it. Several
  /// files that must change together stage first and commit only when all staged: a full disk
  /// then fails a stage() and leaves every final file as it was (commit_together()).
  void stage();
  /// Stages (unless staged) and renames the temporary to the final path.
  /// Creates missing parent folders. Throws std::filesystem::filesystem_error (a
  /// std::runtime_error) naming the path and the reason on any I/O failure.
  void commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ostringstream buffer_;
  bool staged_ = false;
  bool committed_ = false;
};

/// Stages every file, then commits them all: each final file is either all new or (after a
/// failure while staging, such as a full disk) all old.
void commit_together(const std::vector<AtomicFile*>& files);

/// Writes `content` to `path` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Largest input that read_file() accepts by default: far above any table or trajectory abcirl
/// writes (a 2000-step run's largest file is a few MB), and a bound on what a mistaken input
/// (a huge or growing file) can cost in memory.
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 32;

/// Reads a whole regular file of at most `max_bytes` bytes; throws InputError naming it when it
/// cannot be read, is not a regular file (a device such as /dev/zero, a FIFO, a folder; a
/// symbolic link is followed), or holds more than `max_bytes` bytes. The limit is checked
/// while reading, so a file that grows as it is read is refused too, and a FIFO is refused
/// without waiting for a writer.
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxInputBytes);

/// True for the temporaries AtomicFile leaves only when a process is killed outright.
bool is_partial_file(const std::filesystem::path& path);

/// The suffix of this process's temporaries (AtomicFile, the experiments' staging folders):
/// ".partial-<host>-<pid>". The host name tells, in a results folder shared between machines
/// (a network file system, a cluster's shards), on which machine the writer runs, so that only
/// that machine judges whether it is still alive.
std::string partial_suffix();
/// The same for another writer (for tests and tools).
std::string partial_suffix(std::string_view host, long long pid);

/// This machine's host name as it appears in partial_suffix() (gethostname; "localhost" when
/// it cannot be read).
const std::string& host_name();

/// Who wrote a temporary: its host (empty for the older "<name>.partial-<pid>" form, which
/// means this machine) and pid.
struct PartialWriter {
  std::string host;
  long long pid = 0;
};

/// The writer named in `path`'s suffix; nullopt when `path` is not a temporary or the pid is
/// not a positive integer.
std::optional<PartialWriter> partial_writer(const std::filesystem::path& path);

/// True for a temporary whose writer no longer runs on this machine (killed outright: SIGKILL,
/// power loss, so it could not clean up). A live writer's temporaries, such as another shard's
/// computing into the same results folder, are not stale; neither are another machine's, whose
/// writer this one cannot see (a shared file system).
bool is_stale_partial(const std::filesystem::path& path);

/// Removes the stale temporaries (is_stale_partial()) directly in `folder`.
void remove_stale_partials(const std::filesystem::path& folder);

}  // namespace abcirl
