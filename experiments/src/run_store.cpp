#include "run_store.h"

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "folder_ownership.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/path_name.h>
#include <abcirl/core/version.h>

namespace abcirl {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string_view to_string(PerStepOutput output) {
  switch (output) {
    case PerStepOutput::kNone:
      return "none";
    case PerStepOutput::kFirst:
      return "first";
    case PerStepOutput::kAll:
      return "all";
  }
  return "?";
}

std::string batch_fingerprint(const BatchSpec& spec) {
  Fingerprint hash;
  hash.add(spec.kind);
  hash.add("\n");
  hash.add(spec.config_json);
  hash.add("\n");
  hash.add(source_fingerprint());
  hash.add("\n");
  hash.add(build_configuration());  // results' last bits depend on it (docs/performance.md)
  hash.add("\nper_step=");
  hash.add(to_string(spec.per_step));
  hash.add(spec.posteriors ? "\nposteriors" : "\nno-posteriors");
  return hash.hex();
}

std::string run_fingerprint(const std::string& batch, const RunTask& task) {
  return fingerprint(batch + "\n" + task.id + "\n" + task.input_fingerprint);
}

std::optional<std::string> sidecar_string(const fs::path& sidecar, const char* key) {
  if (!fs::exists(sidecar)) return std::nullopt;
  try {
    return Json::parse(read_file(sidecar)).at(key).get<std::string>();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> recorded_fingerprint(const fs::path& run_folder) {
  return sidecar_string(run_folder / kRunSidecar, "fingerprint");
}

std::map<std::string, std::string> folder_checksums(const fs::path& folder) {
  std::map<std::string, std::string> checksums;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), folder).generic_string();
    if (relative == kRunSidecar || is_wall_clock_table(relative)) continue;
    checksums[relative] = fingerprint(read_file(entry.path()));
  }
  return checksums;
}

std::size_t table_rows(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
}

std::optional<std::string> run_folder_problem(const fs::path& run_folder) {
  const fs::path sidecar = run_folder / kRunSidecar;
  if (!fs::exists(sidecar)) return sidecar.string() + ": missing (the run did not finish)";
  Json recorded;
  std::size_t timing_rows = 0;
  try {
    const Json json = Json::parse(read_file(sidecar));
    recorded = json.at("files");
    timing_rows = json.at("timing_rows").get<std::size_t>();
    if (!recorded.is_object()) throw std::runtime_error("not an object");
  } catch (const std::exception&) {
    return sidecar.string() + ": no \"files\" checksums (damaged, or written by an older version)";
  }
  const std::map<std::string, std::string> found = folder_checksums(run_folder);
  for (const auto& [name, checksum] : recorded.items()) {
    const auto file = found.find(name);
    if (file == found.end()) return (run_folder / name).string() + ": missing";
    if (!checksum.is_string() || file->second != checksum.get<std::string>()) {
      return (run_folder / name).string() + ": checksum " + file->second + ", run.json records " +
             checksum.dump() + " (a truncated, emptied or edited file)";
    }
  }
  for (const auto& [name, checksum] : found) {
    if (!recorded.contains(name)) {
      return (run_folder / name).string() + ": not listed in run.json (not written by this run)";
    }
  }
  // Wall-clock times differ between reruns, so run.json records the row count, not a checksum.
  const fs::path timings = stored_file(run_folder / "timings.csv");
  try {
    const std::string text = read_text(timings);
    if (CsvTable::parse(text, timings.string()).rows().size() != timing_rows || text.empty() ||
        text.back() != '\n') {
      return timings.string() + ": not the " + std::to_string(timing_rows) +
             " rows run.json records (a truncated or edited file)";
    }
  } catch (const InputError& error) {
    return error.what();
  }
  return std::nullopt;
}

bool is_reusable_run(const fs::path& run_folder, const std::string& fingerprint) {
  return recorded_fingerprint(run_folder) == fingerprint && !run_folder_problem(run_folder);
}

StagingFolder::StagingFolder(fs::path final_path)
    : final_(std::move(final_path)), staging_(final_.string() + partial_suffix()) {
  // Defence in depth behind path_name_problem() at every input: this class only ever writes
  // and replaces <results>/runs/<name>.
  const std::string name = final_.filename().string();
  if (path_name_problem(name) || final_.parent_path().filename() != "runs") {
    throw std::logic_error(final_.string() + ": not a run folder path <results>/runs/<name>");
  }
  fs::remove_all(staging_);  // this process's own name: only ever its own temporary
  fs::create_directories(staging_);
}

StagingFolder::~StagingFolder() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void StagingFolder::commit() {
  if (fs::exists(fs::symlink_status(final_))) {
    // A stale run (another configuration, or damaged). It moves aside under a temporary name
    // first, so the new run is in place before the old one is removed; only a folder whose
    // every file abcirl wrote (folder_ownership.h) is ever replaced.
    if (const std::optional<std::string> problem = run_folder_foreign_problem(final_)) {
      throw UsageError(*problem + ": nothing of it was replaced: move it away");
    }
    const fs::path old = final_.string() + ".old" + partial_suffix();
    fs::rename(final_, old);
    fs::rename(staging_, final_);
    committed_ = true;
    fs::remove_all(old);
    return;
  }
  fs::rename(staging_, final_);
  committed_ = true;
}

void require_output_folder(const fs::path& out) {
  if (out.empty()) {
    throw UsageError("--out = '': an empty path: expected a results folder");
  }
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw UsageError(out.string() + ": exists and is not a folder: expected a results folder");
  }
}

void write_text(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  if (!out) throw_file_error("cannot open for writing", path.string());
  out << text;
  out.flush();
  if (!out) throw_file_error("cannot write", path.string());
}

}  // namespace abcirl
