#include "assembly.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "closed_loop_table.h"
#include "folder_ownership.h"
#include "run_store.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/path_name.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/experiments/batch.h>

namespace abcirl {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// The seeds of the held-out closed-loop check when the experiment's config asks for it (key
// "closed_loop"; `abcirl infer` has its own in-sample check per run instead).
std::optional<int> held_out_closed_loop_seeds(const Json& first_run) {
  const Json& config = first_run.at("config");
  if (first_run.at("kind") == "infer" || !config.is_object() || !config.contains("closed_loop") ||
      !config.at("closed_loop").is_object()) {
    return std::nullopt;
  }
  return config.at("closed_loop").at("seeds").get<int>();
}

// The batch sidecar's text for `runs`. Every value is fixed by the runs' sidecars, which hold no
// wall-clock time, so it is the same bytes whatever the thread count.
std::string batch_sidecar(const fs::path& out, const Json& first_run,
                          const std::vector<std::string>& runs,
                          const std::map<std::string, std::string>& tables) {
  Json sidecar;
  sidecar["kind"] = first_run.at("kind");
  sidecar["experiment"] = first_run.at("experiment");
  sidecar["config"] = first_run.at("config");
  sidecar["methods"] = first_run.at("methods");
  sidecar["method_descriptions"] = first_run.at("method_descriptions");
  sidecar["output"] = first_run.at("output");
  sidecar["version"] = first_run.at("version");
  sidecar["source_fingerprint"] = first_run.at("source_fingerprint");
  sidecar["build"] = first_run.at("build");
  sidecar["batch_fingerprint"] = first_run.at("batch_fingerprint");
  sidecar["runs"] = runs;
  Json seeds = Json::array();
  Json run_sidecars = Json::object();
  for (const std::string& id : runs) {
    const std::string text = read_file(out / "runs" / id / kRunSidecar);
    seeds.push_back(Json::parse(text).at("seed"));
    run_sidecars[id] = fingerprint(text);
  }
  sidecar["seeds"] = seeds;
  // The tables of every run folder, which no experiment-level table repeats, and the tables
  // fitted on some runs and scored on others, which only the experiment level has.
  sidecar["run_tables"] = batch_tables();
  Json table_names = Json::array({kHeldOutTable});
  if (held_out_closed_loop_seeds(first_run)) {
    table_names.push_back(kHeldOutClosedLoopTable);
    table_names.push_back(kClosedLoopPathsTable);
  }
  sidecar["tables"] = table_names;
  // What a reader verifies before it trusts a table (the report refuses a table that differs:
  // a copy cut short, an edit, another batch's).
  Json checksums = Json::object();
  for (const auto& [name, text] : tables) {
    if (!is_wall_clock_table(name)) checksums[name] = fingerprint(text);
  }
  sidecar["files"] = checksums;
  sidecar["run_sidecars"] = run_sidecars;
  return sidecar.dump(2) + "\n";
}

}  // namespace

namespace {

// The field evaluation the batch's runs used (their config's "field_evaluation").
FieldEvaluation field_evaluation_of(const Json& first_run) {
  const Json& config = first_run.at("config");
  return parse_field_evaluation(config.is_object() && config.contains("field_evaluation")
                                    ? config.at("field_evaluation").get<std::string>()
                                    : std::string("fast"));
}

// The names of the files fitted on some runs and scored on the others: held_out.csv and, when
// the config asks for the closed-loop check, its two tables.
std::vector<std::string> fitted_file_names(const Json& first_run) {
  std::vector<std::string> names = {table_file_name(kHeldOutTable)};
  if (held_out_closed_loop_seeds(first_run)) {
    names.push_back(table_file_name(kHeldOutClosedLoopTable));
    names.push_back(table_file_name(kClosedLoopPathsTable));
  }
  return names;
}

// Those files' text, computed from the run folders (they need every run). The closed-loop
// check runs on `threads` threads; its bytes do not depend on it.
std::map<std::string, std::string> fitted_files(const fs::path& out, const Json& first_run,
                                                const std::vector<std::string>& runs, int threads) {
  std::map<std::string, std::string> files;
  const FieldEvaluation field_evaluation = field_evaluation_of(first_run);
  const auto store = [&files](const std::string& table, const std::string& text) {
    files[table_file_name(table)] = stored_bytes(table_file_name(table), text);
  };
  std::ostringstream held_out;
  write_held_out_table(held_out, out, runs, field_evaluation, threads);
  store(kHeldOutTable, held_out.str());
  if (const std::optional<int> seeds = held_out_closed_loop_seeds(first_run)) {
    const ClosedLoopTables tables = held_out_closed_loop_tables(out, runs, first_run.at("config"),
                                                                *seeds, field_evaluation, threads);
    store(kHeldOutClosedLoopTable, tables.checks);
    store(kClosedLoopPathsTable, tables.paths);
  }
  return files;
}

// Every top-level file of `runs` by name: the fitted files (`fitted`) and the sidecar, whose
// checksums cover them. The run folders' tables stay there: the experiment level repeats none
// (docs/formats.md, "Results folders").
std::map<std::string, std::string> assembled_files(
    const fs::path& out, const Json& first_run, const std::vector<std::string>& runs,
    const std::map<std::string, std::string>& fitted) {
  std::map<std::string, std::string> files = fitted;
  const std::string sidecar = batch_sidecar(out, first_run, runs, files);
  files[kBatchSidecar] = sidecar;
  return files;
}

// The record of `files` (core/ownership.h).
OwnershipRecord record_of(const std::map<std::string, std::string>& files) {
  OwnershipRecord record(
      "files abcirl wrote in this results folder, with their checksums "
      "(docs/formats.md); abcirl replaces only these");
  // Wall-clock times differ between reruns: the record, which must be the same bytes whatever
  // the thread count, leaves them out (timings.csv is abcirl's by name where a record exists).
  for (const auto& [name, text] : files) {
    if (!is_wall_clock_table(name)) record.add(name, text);
  }
  return record;
}

}  // namespace

void assemble(const fs::path& out, const Json& first_run, const std::vector<std::string>& runs,
              int threads) {
  const std::map<std::string, std::string> files =
      assembled_files(out, first_run, runs, fitted_files(out, first_run, runs, threads));
  // Every file is staged before any replaces its old version, so a failure (a full disk)
  // leaves the previous tables and sidecar exactly as they were.
  std::vector<std::unique_ptr<AtomicFile>> staged;
  for (const auto& [name, text] : files) {
    if (name == kBatchSidecar) continue;
    staged.push_back(std::make_unique<AtomicFile>(out / name));
    staged.back()->stream() << text;
  }
  // The sidecar is committed last: until then, the previous one says the tables are not its
  // own.
  staged.push_back(std::make_unique<AtomicFile>(out / kBatchSidecar));
  staged.back()->stream() << files.at(kBatchSidecar);
  std::vector<AtomicFile*> all;
  for (const auto& file : staged) all.push_back(file.get());
  for (AtomicFile* file : all) file->stage();
  // Written ahead: the record vouches for the old and the new bytes of every file while they
  // are renamed, so a process killed between two renames leaves every file accounted for.
  OwnershipRecord record = record_of(files);
  if (const std::optional<OwnershipRecord> previous = results_record(out)) {
    for (const std::string& name : top_level_files()) {
      if (fs::is_regular_file(out / name) && previous->owns(name, read_file(out / name))) {
        record.add(name, read_file(out / name));
      }
    }
  }
  record.write(out / kResultsRecord);
  for (AtomicFile* file : all) file->commit();
  // What older versions wrote at the top level and this one does not (the run folders' tables
  // repeated, a table stored plain that is now compressed): stale, removed when abcirl wrote it.
  for (const std::string& name : top_level_files()) {
    const fs::path stale = out / name;
    // An old timings.csv has no checksum: it is abcirl's by name in a folder with a record.
    if (!files.count(name) && fs::is_regular_file(stale) &&
        (is_wall_clock_table(name) || record.owns(name, read_file(stale)))) {
      fs::remove(stale);
    }
  }
  record_of(files).write(out / kResultsRecord);
}

bool assembly_is_current(const fs::path& out, const Json& first_run,
                         const std::vector<std::string>& runs) {
  try {
    // The fitted files are a function of the run folders, which the sidecar's checksums pin:
    // those on disk are current when the sidecar that records their checksums is.
    std::map<std::string, std::string> fitted;
    for (const std::string& name : fitted_file_names(first_run)) {
      fitted[name] = read_file(out / name);
    }
    const std::map<std::string, std::string> files = assembled_files(out, first_run, runs, fitted);
    for (const auto& [name, text] : files) {
      if (!fs::exists(out / name) || read_file(out / name) != text) return false;
    }
    return fs::exists(out / kResultsRecord) &&
           read_file(out / kResultsRecord) == record_of(files).text();
  } catch (const std::exception&) {
    return false;  // missing or damaged: assemble again, which names the problem
  }
}

namespace {

// The complete runs that merge found in its sources: the first run's sidecar (which every other
// must match) and the folder of each run by name.
struct SourceRuns {
  std::optional<Json> reference;
  std::vector<std::string> runs;  ///< the batch's runs, in run order
  std::map<std::string, fs::path> found;
};

// Checks one source run folder's sidecar and adds it to `sources`. The folders come from the
// user: a damaged or foreign run.json is bad input (exit 3), not an internal error. Every key
// assemble() reads is checked here, before any output.
void add_source_run(const fs::path& folder, SourceRuns& sources) {
  try {
    const Json run = Json::parse(read_file(folder / kRunSidecar));
    for (const char* key : {"config", "methods", "method_descriptions", "output", "seed"}) {
      (void)run.at(key);
    }
    for (const char* key : {"kind", "experiment", "version", "source_fingerprint", "build",
                            "batch_fingerprint", "run"}) {
      (void)run.at(key).get<std::string>();  // a type_error when not a string
    }
    // Run names become folder names under <out>/runs: the one check of every such name.
    const std::string where = (folder / kRunSidecar).string();
    const std::string id = run.at("run").get<std::string>();
    require_path_name(id, where, "run");
    // A run folder copied under another name (a user's backup) is not a run of the batch.
    if (id != folder.filename().string()) return;
    const auto batch_runs = run.at("batch_runs").get<std::vector<std::string>>();
    for (const std::string& name : batch_runs) require_path_name(name, where, "batch_runs");
    if (!sources.reference) {
      sources.reference = run;
      sources.runs = batch_runs;
    } else if (run.at("batch_fingerprint") != sources.reference->at("batch_fingerprint")) {
      throw InputError(folder.string() + ": batch fingerprint " +
                       run.at("batch_fingerprint").get<std::string>() + ": expected " +
                       sources.reference->at("batch_fingerprint").get<std::string>() +
                       " (a different configuration, code version or output option)");
    }
    sources.found.emplace(id, folder);
  } catch (const Json::exception& error) {
    throw InputError((folder / kRunSidecar).string() + ": unreadable run sidecar (" + error.what() +
                     "): expected the run.json that abcirl writes");
  }
  if (const std::optional<std::string> problem = run_folder_problem(folder)) {
    throw InputError(*problem +
                     ": expected the files its run.json records; recompute the "
                     "run (rerun its shard)");
  }
}

SourceRuns source_runs(const std::vector<fs::path>& sources) {
  SourceRuns found;
  for (const fs::path& source : sources) {
    const fs::path run_root = source / "runs";
    if (!fs::is_directory(run_root)) {
      throw InputError(source.string() + ": not a results folder (no runs/ inside)");
    }
    std::vector<fs::path> folders;
    for (const auto& entry : fs::directory_iterator(run_root)) {
      if (entry.is_directory() && !is_partial_file(entry.path()) &&
          fs::exists(entry.path() / kRunSidecar)) {  // without it, incomplete: not a result
        folders.push_back(entry.path());
      }
    }
    std::sort(folders.begin(), folders.end());
    for (const fs::path& folder : folders) add_source_run(folder, found);
  }
  if (!found.reference) throw InputError("merge: no complete runs in the given folders");
  std::string missing;
  for (const std::string& id : found.runs) {
    if (!found.found.count(id)) missing += (missing.empty() ? "" : ", ") + id;
  }
  if (!missing.empty()) throw InputError("merge: missing runs: " + missing);
  return found;
}

}  // namespace

std::vector<std::string> merge_results(const std::vector<fs::path>& sources, const fs::path& out,
                                       bool replace) {
  if (sources.empty()) throw InputError("merge: no results folders given");
  require_output_folder(out);
  const SourceRuns found = source_runs(sources);
  const Json& reference = *found.reference;
  // Nothing is created before the lock is held and the folder's owner checked, so a refused
  // merge leaves nothing behind.
  if (!fs::is_directory(out)) fs::create_directories(out);
  const FolderLock lock(out, FolderLock::Mode::kExclusive);
  check_folder_owner(out,
                     {reference.at("kind").get<std::string>(),
                      reference.at("experiment").get<std::string>(), found.runs},
                     replace);
  fs::create_directories(out / "runs");
  // The temporaries of a merge or run killed outright.
  remove_stale_partials(out / "runs");
  remove_stale_partials(out);
  for (const std::string& id : found.runs) {
    const fs::path target = out / "runs" / id;
    if (fs::exists(target) && fs::equivalent(target, found.found.at(id))) continue;
    StagingFolder staging(target);
    fs::copy(found.found.at(id), staging.path(), fs::copy_options::recursive);
    staging.commit();
  }
  assemble(out, reference, found.runs);
  return replace ? remove_other_runs(out, found.runs) : std::vector<std::string>{};
}

}  // namespace abcirl
