#include "assembly.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>

#include "run_store.h"
#include <abcirl/core/atomic_file.h>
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

// The experiment-level tables of `runs`, by file name: each run's table under the first run's
// header.
std::map<std::string, std::string> assembled_tables(const fs::path& out,
                                                    const std::vector<std::string>& runs) {
  std::map<std::string, std::string> tables;
  for (const std::string& name : batch_tables()) {
    std::string header;
    std::string text;
    for (const std::string& id : runs) {
      const fs::path table = out / "runs" / id / (name + ".csv");
      const std::string run_text = read_file(table);
      const std::size_t end = run_text.find('\n');
      // Verified runs cannot fail this; it keeps an emptied table from silently dropping a run.
      if (end == std::string::npos || (!header.empty() && run_text.compare(0, end + 1, header))) {
        throw InputError(table.string() + ": " +
                         (end == std::string::npos ? std::string("no header line")
                                                   : "header differs from the first run's") +
                         ": expected the table abcirl writes; rerun to recompute this run");
      }
      if (header.empty()) {
        header = run_text.substr(0, end + 1);
        text = header;
      }
      text.append(run_text, end + 1);
    }
    tables[name + ".csv"] = text;
  }
  return tables;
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
  Json table_names = batch_tables();
  table_names.push_back(kHeldOutTable);
  sidecar["tables"] = table_names;
  Json checksums = Json::object();
  for (const auto& [name, text] : tables) {
    if (name != kWallClockTable) checksums[name] = fingerprint(text);
  }
  sidecar["files"] = checksums;
  sidecar["run_sidecars"] = run_sidecars;
  return sidecar.dump(2) + "\n";
}

}  // namespace

void assemble(const fs::path& out, const Json& first_run, const std::vector<std::string>& runs) {
  const std::map<std::string, std::string> tables = assembled_tables(out, runs);
  // Every table and the sidecar are staged before any replaces its old version, so a failure
  // (a full disk) leaves the previous tables and sidecar exactly as they were.
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (const auto& [name, text] : tables) {
    files.push_back(std::make_unique<AtomicFile>(out / name));
    files.back()->stream() << text;
  }
  AtomicFile sidecar(out / kBatchSidecar);
  sidecar.stream() << batch_sidecar(out, first_run, runs, tables);
  sidecar.stage();
  std::vector<AtomicFile*> all;
  for (const auto& staged : files) all.push_back(staged.get());
  commit_together(all);
  // Fit on some runs, score on the others: it needs every run, so it is computed here, from
  // the run folders (held_out.csv, written atomically by its own writer). The sidecar is
  // committed last: until then, the previous one says the tables are not its own.
  const Json& config = first_run.at("config");
  write_held_out_table(
      out, runs,
      parse_field_evaluation(config.is_object() && config.contains("field_evaluation")
                                 ? config.at("field_evaluation").get<std::string>()
                                 : std::string("fast")));
  sidecar.commit();
}

bool assembly_is_current(const fs::path& out, const Json& first_run,
                         const std::vector<std::string>& runs) {
  try {
    const std::map<std::string, std::string> tables = assembled_tables(out, runs);
    for (const auto& [name, text] : tables) {
      if (!fs::exists(out / name) || read_file(out / name) != text) return false;
    }
    return fs::exists(out / (std::string(kHeldOutTable) + ".csv")) &&
           fs::exists(out / kBatchSidecar) &&
           read_file(out / kBatchSidecar) == batch_sidecar(out, first_run, runs, tables);
  } catch (const std::exception&) {
    return false;  // missing or damaged: assemble again, which names the problem
  }
}

void merge_results(const std::vector<fs::path>& sources, const fs::path& out) {
  if (sources.empty()) throw InputError("merge: no results folders given");
  std::optional<Json> reference;
  std::vector<std::string> runs;
  std::map<std::string, fs::path> found;
  for (const fs::path& source : sources) {
    const fs::path run_root = source / "runs";
    if (!fs::is_directory(run_root)) {
      throw InputError(source.string() + ": not a results folder (no runs/ inside)");
    }
    std::vector<fs::path> folders;
    for (const auto& entry : fs::directory_iterator(run_root)) {
      if (entry.is_directory() && !is_partial_file(entry.path())) folders.push_back(entry.path());
    }
    std::sort(folders.begin(), folders.end());
    for (const fs::path& folder : folders) {
      if (!fs::exists(folder / kRunSidecar)) continue;  // incomplete: not a result
      // The folders come from the user: a damaged or foreign run.json is bad input (exit 3),
      // not an internal error. Every key assemble() reads is checked here, before any output.
      try {
        const Json run = Json::parse(read_file(folder / kRunSidecar));
        for (const char* key : {"config", "methods", "output", "seed"}) (void)run.at(key);
        for (const char* key : {"kind", "experiment", "version", "source_fingerprint", "build",
                                "batch_fingerprint", "run"}) {
          (void)run.at(key).get<std::string>();  // a type_error when not a string
        }
        // Run names become folder names under <out>/runs: the one check of every such name.
        const std::string where = (folder / kRunSidecar).string();
        require_path_name(run.at("run").get<std::string>(), where, "run");
        const auto batch_runs = run.at("batch_runs").get<std::vector<std::string>>();
        for (const std::string& id : batch_runs) require_path_name(id, where, "batch_runs");
        if (!reference) {
          reference = run;
          runs = batch_runs;
        } else if (run.at("batch_fingerprint") != reference->at("batch_fingerprint")) {
          throw InputError(folder.string() + ": batch fingerprint " +
                           run.at("batch_fingerprint").get<std::string>() + ": expected " +
                           reference->at("batch_fingerprint").get<std::string>() +
                           " (a different configuration, code version or output option)");
        }
        found.emplace(run.at("run").get<std::string>(), folder);
      } catch (const Json::exception& error) {
        throw InputError((folder / kRunSidecar).string() + ": unreadable run sidecar (" +
                         error.what() + "): expected the run.json that abcirl writes");
      }
      if (const std::optional<std::string> problem = run_folder_problem(folder)) {
        throw InputError(*problem +
                         ": expected the files its run.json records; recompute the "
                         "run (rerun its shard)");
      }
    }
  }
  if (!reference) throw InputError("merge: no complete runs in the given folders");
  std::string missing;
  for (const std::string& id : runs) {
    if (!found.count(id)) missing += (missing.empty() ? "" : ", ") + id;
  }
  if (!missing.empty()) throw InputError("merge: missing runs: " + missing);
  fs::create_directories(out / "runs");
  const FolderLock lock(out, FolderLock::Mode::kExclusive);
  check_folder_owner(out,
                     {reference->at("kind").get<std::string>(),
                      reference->at("experiment").get<std::string>(), runs},
                     false);
  for (const std::string& id : runs) {
    const fs::path target = out / "runs" / id;
    if (fs::exists(target) && fs::equivalent(target, found.at(id))) continue;
    StagingFolder staging(target);
    fs::copy(found.at(id), staging.path(), fs::copy_options::recursive);
    staging.commit();
  }
  assemble(out, *reference, runs);
}

}  // namespace abcirl
