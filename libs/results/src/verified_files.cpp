// Reading a results folder's files only once they match the checksums its sidecars record
// (docs/formats.md, "The report folder"): the report never mixes two batches, nor reads a
// table cut short or edited.
#include <nlohmann/json.hpp>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/path_name.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

constexpr const char* kBatchSidecar = "experiment.json";
constexpr const char* kRunSidecar = "run.json";
// The wall-clock table, stored compressed or, by older versions, plain.
bool is_wall_clock_table(const std::string& name) {
  return name == "timings.csv" || name == "timings.csv.zst";
}
constexpr const char* kRerun =
    ": expected the bytes abcirl wrote for this batch (a copy cut short, an edit, or a rerun "
    "that did not finish): rerun `abcirl run` (or `abcirl merge`) to complete the folder";

// Where `file` sits in its results folder: the folder, the run (empty for a table at the top)
// and the path relative to the run folder or the results folder.
struct Place {
  fs::path folder;
  std::string run;
  std::string relative;
};

Place place_of(const fs::path& file) {
  if (fs::exists(file.parent_path() / kBatchSidecar)) {
    return {file.parent_path(), "", file.filename().string()};
  }
  for (fs::path run = file.parent_path(); run.has_relative_path() && run != run.parent_path();
       run = run.parent_path()) {
    const fs::path runs = run.parent_path();
    if (runs.filename() == "runs" && fs::exists(runs.parent_path() / kBatchSidecar)) {
      return {runs.parent_path(), run.filename().string(),
              fs::relative(file, run).generic_string()};
    }
  }
  throw InputError(file.string() + ": not in a results folder (no experiment.json beside it or " +
                   "above its run folder)");
}

Json parsed_sidecar(const fs::path& path, const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& error) {
    throw InputError(path.string() + ": invalid JSON: " + error.what());
  }
}

// The checksum `sidecar` records for `name` under `key`; InputError when there is none.
std::string recorded_checksum(const Json& sidecar, const fs::path& path, const char* key,
                              const std::string& name) {
  if (!sidecar.is_object() || !sidecar.contains(key) || !sidecar[key].is_object()) {
    throw InputError(path.string() + ": no \"" + key +
                     "\" checksums (written by an older abcirl, or not by abcirl): expected the "
                     "sidecar abcirl writes; rerun `abcirl run` to rewrite the folder");
  }
  const Json& checksums = sidecar[key];
  if (!checksums.contains(name) || !checksums[name].is_string()) {
    throw InputError(path.string() + ": records no checksum for '" + name +
                     "': expected one for every file the report reads");
  }
  return checksums[name].get<std::string>();
}

void require_checksum(const fs::path& file, const std::string& found, const std::string& recorded,
                      const fs::path& sidecar) {
  if (found != recorded) {
    throw InputError(file.string() + ": checksum " + found + ", " + sidecar.string() + " records " +
                     recorded + kRerun);
  }
}

// The run.json of `run` in `folder`, verified against experiment.json.
std::string verified_run_sidecar(const fs::path& folder, const Json& batch,
                                 const std::string& run) {
  const fs::path path = folder / "runs" / run / kRunSidecar;
  if (!fs::exists(path)) {
    throw InputError(path.string() + ": missing: expected the run folder experiment.json lists" +
                     kRerun);
  }
  const std::string text = read_file(path);
  require_checksum(path, fingerprint(text),
                   recorded_checksum(batch, folder / kBatchSidecar, "run_sidecars", run),
                   folder / kBatchSidecar);
  return text;
}

}  // namespace

void verify_checksum(const fs::path& file, const std::string& checksum) {
  const Place place = place_of(file);
  const fs::path batch_path = place.folder / kBatchSidecar;
  const Json batch = parsed_sidecar(batch_path, read_file(batch_path));
  if (place.run.empty()) {
    if (!is_wall_clock_table(place.relative)) {
      require_checksum(file, checksum,
                       recorded_checksum(batch, batch_path, "files", place.relative), batch_path);
    }
    return;
  }
  const fs::path run_path = place.folder / "runs" / place.run / kRunSidecar;
  const Json run = parsed_sidecar(run_path, verified_run_sidecar(place.folder, batch, place.run));
  if (!is_wall_clock_table(place.relative)) {
    require_checksum(file, checksum, recorded_checksum(run, run_path, "files", place.relative),
                     run_path);
  }
}

std::string read_verified(const fs::path& file) {
  // The checksums are of the stored bytes: of the compressed form of a compressed table.
  const fs::path stored = stored_file(file);
  std::string bytes = read_file(stored);
  verify_checksum(stored, fingerprint(bytes));
  return is_compressed(stored) ? decompress(bytes, stored.string()) : bytes;
}

CsvTable read_verified_table(const fs::path& file) {
  return CsvTable::parse(read_verified(file), stored_file(file).string());
}

namespace {

// The run names `folder`'s experiment.json lists, each a plain name, with the parsed sidecar.
std::pair<Json, std::vector<std::string>> runs_named_by(const fs::path& folder) {
  const fs::path batch_path = folder / kBatchSidecar;
  Json batch = parsed_sidecar(batch_path, read_file(batch_path));
  if (!batch.is_object() || !batch.contains("runs") || !batch["runs"].is_array()) {
    throw InputError(batch_path.string() + ": no list of runs: expected the sidecar abcirl writes");
  }
  std::vector<std::string> runs;
  for (const Json& run : batch["runs"]) {
    if (!run.is_string()) {
      throw InputError(batch_path.string() + ": 'runs' holds " + run.dump() +
                       ": expected run names");
    }
    if (const std::optional<std::string> problem = path_name_problem(run.get<std::string>())) {
      throw InputError(batch_path.string() + ": run '" + run.get<std::string>() + "': " + *problem);
    }
    runs.push_back(run.get<std::string>());
  }
  return {std::move(batch), std::move(runs)};
}

}  // namespace

std::vector<std::string> listed_runs(const fs::path& folder) {
  const auto [batch, runs] = runs_named_by(folder);
  for (const std::string& run : runs) verified_run_sidecar(folder, batch, run);
  return runs;
}

void verify_run_folders(const fs::path& folder) { listed_runs(folder); }

CsvTable read_run_tables(const fs::path& folder, const std::string& name) {
  std::vector<CsvTable> parts;
  for (const std::string& run : listed_runs(folder)) {
    parts.push_back(read_verified_table(folder / "runs" / run / name));
  }
  return CsvTable::concatenate(std::move(parts), (folder / "runs" / "*" / name).string());
}

bool stores_run_tables(const fs::path& folder, const std::string& name) {
  // A probe: the tables' reader verifies the run folders.
  const std::vector<std::string> runs = runs_named_by(folder).second;
  return !runs.empty() && fs::exists(stored_file(folder / "runs" / runs.front() / name));
}

}  // namespace abcirl
