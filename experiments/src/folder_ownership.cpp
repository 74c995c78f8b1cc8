#include "folder_ownership.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "closed_loop_table.h"
#include "run_store.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/experiments/batch.h>

namespace abcirl {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::vector<std::string> top_level_files() {
  std::vector<std::string> files;
  // Older versions repeated the run folders' tables at the top level, plain or compressed.
  for (const std::string& table : batch_tables()) {
    files.push_back(table + ".csv");
    files.push_back(table + ".csv" + std::string(kCompressedSuffix));
  }
  for (const std::string table : {kHeldOutTable, kHeldOutClosedLoopTable, kClosedLoopPathsTable}) {
    files.push_back(table_file_name(table));
    files.push_back(table + ".csv");  // stored plain by older versions
  }
  files.push_back(kBatchSidecar);
  return files;
}

namespace {

// The record an experiment.json written before records existed implies: itself, and the
// tables, when it is abcirl's sidecar and every checksum it records matches its table.
std::optional<OwnershipRecord> legacy_record(const fs::path& out) {
  const fs::path sidecar = out / kBatchSidecar;
  try {
    const std::string text = read_file(sidecar);
    const Json json = Json::parse(text);
    const Json& files = json.at("files");
    (void)json.at("kind").get<std::string>();
    (void)json.at("run_sidecars").at(json.at("runs").at(0).get<std::string>());
    if (!files.is_object() || files.empty()) return std::nullopt;
    OwnershipRecord record;
    record.add(kBatchSidecar, text);
    for (const auto& [name, checksum] : files.items()) {
      if (fingerprint(read_file(out / name)) != checksum.get<std::string>()) return std::nullopt;
      record.add_checksum(name, checksum.get<std::string>());
    }
    // Tables without a checksum (wall-clock timings, the held-out table) are the sidecar's by
    // name once every other table proves it is abcirl's.
    for (const std::string& name : top_level_files()) {
      if (!record.lists(name) && fs::is_regular_file(out / name)) {
        record.add(name, read_file(out / name));
      }
    }
    return record;
  } catch (const std::exception&) {
    return std::nullopt;  // not JSON, not abcirl's sidecar, or a table missing: proves nothing
  }
}

std::optional<FolderOwner> owner_of(const fs::path& sidecar, const char* runs_key) {
  try {
    const Json json = Json::parse(read_file(sidecar));
    return FolderOwner{json.at("kind").get<std::string>(), json.at("experiment").get<std::string>(),
                       json.at(runs_key).get<std::vector<std::string>>()};
  } catch (const std::exception&) {
    return std::nullopt;  // damaged: its owner cannot be told, so it does not block
  }
}

std::string describe(const FolderOwner& owner) {
  std::string runs;
  for (std::size_t k = 0; k < owner.runs.size() && k < 3; ++k) {
    runs += (k == 0 ? "" : ", ") + owner.runs[k];
  }
  if (owner.runs.size() > 3) runs += ", ...";
  return owner.kind + " '" + owner.name + "' with " + std::to_string(owner.runs.size()) +
         " runs (" + runs + ")";
}

// True for a relative path that abcirl writes in a run folder (docs/formats.md).
bool is_run_file_name(const std::string& relative) {
  static const std::set<std::string> names = [] {
    std::set<std::string> all = {kRunSidecar};
    // Each under its plain name too: older versions stored every table plain.
    for (const std::string name :
         {"switching.csv", "trajectory.transitions.csv", "trajectory.obstacles.csv"}) {
      all.insert(name);
      all.insert(name + std::string(kCompressedSuffix));
    }
    for (const std::string& table : batch_tables()) {
      all.insert(table + ".csv");
      all.insert(table_file_name(table));
    }
    return all;
  }();
  if (names.count(relative)) return true;
  for (const std::string folder : {"steps/", "posteriors/"}) {
    if (relative.rfind(folder, 0) == 0 &&
        (relative.ends_with(".csv") || relative.ends_with(".csv.zst")) &&
        relative.find('/', folder.size()) == std::string::npos) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::optional<OwnershipRecord> results_record(const fs::path& out) {
  if (std::optional<OwnershipRecord> record = OwnershipRecord::read(out / kResultsRecord)) {
    return record;
  }
  return legacy_record(out);
}

std::optional<FolderOwner> recorded_owner(const fs::path& out, const OwnershipRecord* record) {
  const fs::path sidecar = out / kBatchSidecar;
  if (fs::exists(sidecar) && record && record->owns(kBatchSidecar, read_file(sidecar))) {
    return owner_of(sidecar, "runs");
  }
  if (!fs::is_directory(out / "runs")) return std::nullopt;
  std::vector<fs::path> folders;
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "runs")) {
    if (!is_partial_file(entry.path()) && fs::exists(entry.path() / kRunSidecar) &&
        !run_folder_foreign_problem(entry.path())) {
      folders.push_back(entry.path());
    }
  }
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    if (std::optional<FolderOwner> owner = owner_of(folder / kRunSidecar, "batch_runs")) {
      return owner;
    }
  }
  return std::nullopt;
}

void check_folder_owner(const fs::path& out, const FolderOwner& owner, bool replace) {
  const std::optional<OwnershipRecord> record = results_record(out);
  const std::optional<FolderOwner> recorded = recorded_owner(out, record ? &*record : nullptr);
  if (!replace && recorded && !(*recorded == owner)) {
    throw UsageError(out.string() + ": holds the results of " + describe(*recorded) + "; writing " +
                     describe(owner) +
                     " there would replace them: nothing was written: choose another --out, or "
                     "pass --replace to replace them");
  }
  for (const std::string& name : top_level_files()) {
    // timings.csv (wall-clock, no checksum) is abcirl's by name in a folder with a record.
    if (is_wall_clock_table(name) && record) continue;
    if (const std::optional<std::string> problem =
            foreign_file_problem(out, record ? &*record : nullptr, name)) {
      // --replace replaces another batch of abcirl's, never someone's file.
      throw UsageError(*problem + ": nothing was written: move it away, or choose another --out");
    }
  }
}

std::optional<std::string> run_folder_foreign_problem(const fs::path& folder) {
  const fs::file_status status = fs::symlink_status(folder);
  if (!fs::is_directory(status)) {
    return folder.string() + ": exists and is not a folder that abcirl wrote (a file or a link)";
  }
  std::optional<Json> listed;
  try {
    const Json sidecar = Json::parse(read_file(folder / kRunSidecar));
    const std::string run = sidecar.at("run").get<std::string>();
    if (run != folder.filename().string()) {
      return folder.string() + ": its run.json is that of run '" + run +
             "' (a copy under another name is not a run folder that abcirl wrote)";
    }
    listed = sidecar.at("files");
  } catch (const std::exception&) {
    // No run.json, or a damaged one: the files are judged by their names alone.
  }
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(folder)) {
    if (fs::is_directory(entry.symlink_status())) continue;
    const std::string relative = fs::relative(entry.path(), folder).generic_string();
    const bool known = is_run_file_name(relative) && fs::is_regular_file(entry.symlink_status());
    const bool recorded = !listed || relative == kRunSidecar || is_wall_clock_table(relative) ||
                          (listed->is_object() && listed->contains(relative));
    if (!known || !recorded) {
      return entry.path().string() +
             ": a file that abcirl did not write in its run folder (abcirl replaces or removes "
             "a run folder only when it wrote every file in it)";
    }
  }
  return std::nullopt;
}

std::vector<std::string> remove_other_runs(const fs::path& out,
                                           const std::vector<std::string>& keep) {
  std::vector<std::string> warnings;
  const fs::path root = out / "runs";
  if (!fs::is_directory(root)) return warnings;
  const std::set<std::string> kept(keep.begin(), keep.end());
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (kept.count(name) || is_partial_file(entry.path()) ||
        !fs::is_directory(entry.symlink_status())) {
      continue;  // the new batch's, a live writer's temporary, or someone's file
    }
    if (const std::optional<std::string> problem = run_folder_foreign_problem(entry.path());
        problem || !fs::exists(entry.path() / kRunSidecar)) {
      warnings.push_back("left " + entry.path().string() + " in place: " +
                         (problem ? *problem : std::string("not a run folder (no run.json)")));
      continue;
    }
    fs::remove_all(entry.path());
  }
  return warnings;
}

}  // namespace abcirl
