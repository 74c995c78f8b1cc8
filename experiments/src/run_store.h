#pragma once

// The run store: where a batch's results live on disk and how a finished run is recognised.
// Fingerprints of batches and runs, the run sidecar, staging folders renamed into place when
// complete, and the temporaries of killed writers. Private to the experiments library.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <abcirl/experiments/batch.h>

namespace abcirl {

inline constexpr const char* kRunSidecar = "run.json";
inline constexpr const char* kBatchSidecar = "experiment.json";
/// The one table of wall-clock times, which differs between reruns: checksums leave it out
/// (run.json records its row count instead), so that sidecars are the same bytes every time.
/// Stored compressed, as every table is (docs/formats.md).
inline constexpr const char* kWallClockTable = "timings.csv.zst";
/// True for the wall-clock table's name, compressed or, as older versions stored it, plain.
inline bool is_wall_clock_table(std::string_view name) {
  return name == kWallClockTable || name == "timings.csv";
}

std::string_view to_string(PerStepOutput output);

/// Everything that makes two batches produce the same bytes, apart from which run it is.
std::string batch_fingerprint(const BatchSpec& spec);

/// The fingerprint a run folder records when it was computed by `batch` for `task`.
std::string run_fingerprint(const std::string& batch, const RunTask& task);

/// The string `key` of a JSON sidecar; nullopt when the file is missing, unreadable, damaged or
/// lacks the key, all of which mean "not produced by this batch".
std::optional<std::string> sidecar_string(const std::filesystem::path& sidecar, const char* key);

/// The fingerprint recorded in a run folder's sidecar; nullopt recomputes the run.
std::optional<std::string> recorded_fingerprint(const std::filesystem::path& run_folder);

/// Checksums (core fingerprint()) of every file under `folder` but the run sidecar and
/// timings.csv, by path relative to it with '/' separators: what run.json records under
/// "files".
std::map<std::string, std::string> folder_checksums(const std::filesystem::path& folder);

/// The number of data rows of a table as abcirl writes it (one header line, '\n' endings):
/// what run.json records for timings.csv ("timing_rows").
std::size_t table_rows(const std::string& text);

/// Why the run folder does not hold the complete, undamaged output its run.json describes
/// (a missing, truncated or changed file, or a sidecar without checksums), or nullopt when it
/// does. Reuse recomputes such a run; merge refuses it.
std::optional<std::string> run_folder_problem(const std::filesystem::path& run_folder);

/// True when `run_folder` holds the complete output of `fingerprint`, every file verified.
bool is_reusable_run(const std::filesystem::path& run_folder, const std::string& fingerprint);

/// A run's output folder, built under a temporary name and renamed into place when complete.
/// Its final path must be <results>/runs/<valid path name>: commit() replaces only a folder
/// there, and only one whose every file abcirl wrote, or an empty one (UsageError otherwise).
class StagingFolder {
 public:
  explicit StagingFolder(std::filesystem::path final_path);
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder();
  const std::filesystem::path& path() const { return staging_; }
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

/// Throws UsageError naming the problem when `out` cannot be a results folder: an empty path,
/// or one that exists and is not a folder.
void require_output_folder(const std::filesystem::path& out);

/// Writes `text` to `path`, creating its parent folders; throws on a write failure.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace abcirl
