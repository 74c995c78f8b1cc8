#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
#include <signal.h>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <abcirl/abc/inference.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/analysis/held_out.h>
#include <abcirl/analysis/run_analysis.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/version.h>
#include <abcirl/experiments/attribution.h>
#include <abcirl/experiments/batch.h>
#include <abcirl/experiments/calibration_rows.h>
#include <abcirl/experiments/pooled_mle.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const char* const kRunSidecar = "run.json";
const char* const kBatchSidecar = "experiment.json";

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

// Everything that makes two batches produce the same bytes, apart from which run it is.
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

// The string `key` of a JSON sidecar; nullopt when the file is missing, unreadable, damaged or
// lacks the key, all of which mean "not produced by this batch".
std::optional<std::string> sidecar_string(const fs::path& sidecar, const char* key) {
  if (!fs::exists(sidecar)) return std::nullopt;
  try {
    return Json::parse(read_file(sidecar)).at(key).get<std::string>();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// nullopt recomputes the run.
std::optional<std::string> recorded_fingerprint(const fs::path& run_folder) {
  return sidecar_string(run_folder / kRunSidecar, "fingerprint");
}

// A run's output folder, built under a temporary name and renamed into place when complete.
class StagingFolder {
 public:
  explicit StagingFolder(fs::path final_path)
      : final_(std::move(final_path)), staging_(final_.string() + partial_suffix()) {
    fs::remove_all(staging_);
    fs::create_directories(staging_);
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove_all(staging_, ignored);
    }
  }
  const fs::path& path() const { return staging_; }
  void commit() {
    fs::remove_all(final_);  // a stale run from another configuration
    fs::rename(staging_, final_);
    committed_ = true;
  }

 private:
  fs::path final_;
  fs::path staging_;
  bool committed_ = false;
};

// True for a temporary (AtomicFile's and StagingFolder's, core/atomic_file.h) whose writer no
// longer runs: killed outright (SIGKILL, power loss), it could not clean up. A live writer's
// temporaries, such as another shard's computing into the same results folder, are left alone;
// so are another machine's, whose writer this one cannot see (a shared file system).
bool is_stale_partial(const fs::path& path) {
  if (!is_partial_file(path)) return false;
  const std::optional<PartialWriter> writer = partial_writer(path);
  if (!writer) return true;  // no pid: no writer can own it
  if (!writer->host.empty() && writer->host != host_name()) return false;
  return ::kill(static_cast<pid_t>(writer->pid), 0) != 0 && errno == ESRCH;
}

void remove_stale_partials(const fs::path& folder) {
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (is_stale_partial(entry.path())) fs::remove_all(entry.path());
  }
}

// The experiment-level tables in `out` when they come from another batch (another config or
// source): they would contradict the run folders as soon as one run is recomputed, so they go
// before any is, and an interrupted rerun leaves only self-consistent run folders behind. The
// sidecar goes last, so a process killed in between finds the remaining tables again.
void remove_tables_of_other_batches(const fs::path& out, const std::string& batch) {
  const fs::path sidecar = out / kBatchSidecar;
  if (!fs::exists(sidecar) || sidecar_string(sidecar, "batch_fingerprint") == batch) return;
  for (const std::string& name : batch_tables()) fs::remove(out / (name + ".csv"));
  fs::remove(out / (std::string(kHeldOutTable) + ".csv"));
  fs::remove(sidecar);
}

void write_text(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void compute_run(const BatchSpec& spec, const RunTask& task, const std::string& batch,
                 const std::vector<std::string>& batch_runs, const fs::path& run_folder) {
  std::vector<TimingRow> timings;
  auto start = std::chrono::steady_clock::now();
  const Trajectory trajectory = task.produce();
  timings.push_back({"n/a", task.seed ? "simulate" : "read", seconds_since(start), 0});
  // The trajectory the methods' tables see: with inferred controllers, its labels are the
  // switching fit's (one extra evidence pass); attribution.csv scores the recorded ones.
  std::optional<Trajectory> relabelled;
  if (spec.inferred_controllers) {
    start = std::chrono::steady_clock::now();
    relabelled = relabelled_by_switching(trajectory, GridPrior(spec.grid_sigmas, spec.grid_alphas),
                                         spec.evaluation);
    timings.push_back({"switching", "relabel", seconds_since(start), 0});
  }
  const Trajectory& analysed = relabelled ? *relabelled : trajectory;

  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const MethodSpec& method : spec.methods) {
    schemes.push_back(SchemeRegistry::instance().create(method));
  }
  AnalysisOptions analysis_options;
  if (task.first_of_group) analysis_options.snapshot_steps = spec.snapshot_steps;
  analysis_options.keep_posteriors = spec.posteriors;
  if (task.truth) {
    analysis_options.true_primary = task.truth->primary;
    analysis_options.true_secondary = task.truth->secondary;
  }
  RunAnalysis analysis(analysed, method_labels(spec.methods), analysis_options);
  const GridPrior prior(spec.grid_sigmas, spec.grid_alphas);
  const UniformPrior box = spec.continuous_prior ? *spec.continuous_prior : prior.hull();
  // Who was in control, inferred without the labels (docs/switching.md).
  SwitchingAnalysis switching(trajectory, prior.support());
  const InferenceCost cost =
      run_inference(analysed, prior, schemes, spec.evaluation, analysis, &box, &switching);
  const SwitchingResult& attribution = switching.finish();
  const std::vector<MethodResults> results = analysis.finish();
  timings.push_back({"n/a", "evidence", cost.evidence_seconds, cost.field_terms});
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    timings.push_back({spec.methods[m].label(), "scheme", cost.scheme_seconds[m], 0});
  }
  std::vector<EstimateRow> mle;
  if (spec.pooled_mle) mle = pooled_mle_rows(analysed, schemes, spec.evaluation, timings);
  const std::vector<CalibrationRow> calibration =
      calibration_rows(analysed, task.truth, prior, box, results, schemes, mle,
                       spec.reference_posterior, spec.evaluation, timings);
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    if (const std::optional<RunPosterior> own = schemes[m]->run_posterior()) {
      mle.push_back(estimate_of(results[m].method, *own, analysed.size()));
    }
  }
  timings.push_back({"switching", "switching", switching.seconds(), attribution.lmdp_evaluations});

  StagingFolder staging(run_folder);
  const fs::path& folder = staging.path();
  const RunSummary summary = summarize(analysed, spec.world);
  const auto table = [&](const std::string& name, const auto& write) {
    std::ostringstream text;
    write(text);
    write_text(folder / (name + ".csv"), text.str());
  };
  table("runs",
        [&](std::ostream& out) { write_runs_table(out, task.label, task.truth, summary, true); });
  table("r2", [&](std::ostream& out) { write_r2_table(out, task.label, results, true); });
  table("epsilon", [&](std::ostream& out) { write_epsilon_table(out, task.label, results, true); });
  table("entropy", [&](std::ostream& out) { write_entropy_table(out, task.label, results, true); });
  table("estimates", [&](std::ostream& out) {
    write_estimates_table(out, task.label, task.truth, results, mle, true);
  });
  table("scores", [&](std::ostream& out) {
    write_scores_table(out, task.label, results, analysis.baselines(), true);
  });
  table("snapshots",
        [&](std::ostream& out) { write_snapshots_table(out, task.label, results, true); });
  table("timings", [&](std::ostream& out) { write_timings_table(out, task.label, timings, true); });
  table("calibration",
        [&](std::ostream& out) { write_calibration_table(out, task.label, calibration, true); });
  table("attribution", [&](std::ostream& out) {
    write_attribution_table(out, task.label, task.truth, trajectory, switching, attribution, mle,
                            true);
  });
  const bool per_step = spec.per_step == PerStepOutput::kAll ||
                        (spec.per_step == PerStepOutput::kFirst && task.first_of_group);
  if (per_step) {
    table("switching",
          [&](std::ostream& out) { write_switching_steps(out, trajectory, attribution); });
  }
  for (const MethodResults& method : results) {
    if (per_step) {
      std::ostringstream text;
      write_steps_table(text, method);
      write_text(folder / "steps" / (method_slug(method.method) + ".csv"), text.str());
    }
    if (spec.posteriors) {
      std::ostringstream text;
      write_posteriors_table(text, method);
      write_text(folder / "posteriors" / (method_slug(method.method) + ".csv"), text.str());
    }
  }
  if (task.seed) {
    // A simulated run stores its trajectory with the initial obstacle state (SPEC.md 1).
    write_trajectory(trajectory,
                     {folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"},
                     "abcirl trajectory of run " + task.id + " (" + spec.name + ")\nversion " +
                         std::string(version()));
  }
  Json sidecar;
  sidecar["kind"] = spec.kind;
  sidecar["experiment"] = spec.name;
  sidecar["run"] = task.id;
  sidecar["seed"] = task.seed ? Json(*task.seed) : Json(nullptr);
  sidecar["steps"] = trajectory.size();
  sidecar["methods"] = method_labels(spec.methods);
  sidecar["config"] = Json::parse(spec.config_json);
  sidecar["output"] = {{"per_step", to_string(spec.per_step)}, {"posteriors", spec.posteriors}};
  sidecar["version"] = std::string(version());
  sidecar["source_fingerprint"] = std::string(source_fingerprint());
  sidecar["build"] = std::string(build_configuration());
  sidecar["batch_fingerprint"] = batch;
  sidecar["fingerprint"] = run_fingerprint(batch, task);
  sidecar["batch_runs"] = batch_runs;
  write_text(folder / kRunSidecar, sidecar.dump(2) + "\n");  // last: marks the run complete
  staging.commit();
}

// Concatenates the runs' tables under one header, and writes the batch sidecar.
void assemble(const fs::path& out, const Json& first_run, const std::vector<std::string>& runs) {
  for (const std::string& name : batch_tables()) {
    AtomicFile file(out / (name + ".csv"));
    bool header = true;
    for (const std::string& id : runs) {
      const std::string text = read_file(out / "runs" / id / (name + ".csv"));
      const std::size_t body = text.find('\n') + 1;
      file.stream() << (header ? std::string_view(text) : std::string_view(text).substr(body));
      header = false;
    }
    file.commit();
  }
  // Fit on some runs, score on the others: needs every run, so it is computed here.
  const Json& config = first_run.at("config");
  write_held_out_table(
      out, runs,
      parse_field_evaluation(config.is_object() && config.contains("field_evaluation")
                                 ? config.at("field_evaluation").get<std::string>()
                                 : std::string("fast")));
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
  for (const std::string& id : runs) {
    seeds.push_back(Json::parse(read_file(out / "runs" / id / kRunSidecar)).at("seed"));
  }
  sidecar["seeds"] = seeds;
  Json tables = batch_tables();
  tables.push_back(kHeldOutTable);
  sidecar["tables"] = tables;
  write_file_atomically(out / kBatchSidecar, sidecar.dump(2) + "\n");
}

class Progress {
 public:
  Progress(bool enabled, std::string name, std::size_t total)
      : enabled_(enabled), name_(std::move(name)), total_(total) {}
  void advance(bool reused) {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    ++done_;
    if (reused) ++reused_;
    std::fprintf(stderr, "\r%s: %zu/%zu runs (%zu reused)", name_.c_str(), done_, total_, reused_);
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::string name_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t reused_ = 0;
  std::mutex mutex_;
};

}  // namespace

const std::vector<std::string>& batch_tables() {
  static const std::vector<std::string> tables = {
      "runs",      "r2",     "epsilon",   "entropy", "estimates",
      "scores",    "snapshots", "timings", "calibration", "attribution"};
  return tables;
}

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  Shard shard;
  const auto parse = [&](std::string_view part, int& value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    return !part.empty() && error == std::errc() && end == part.data() + part.size();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), shard.index) ||
      !parse(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count) {
    throw InputError(describe_bad_value("--shard", "shard", "'" + std::string(text) + "'",
                                        "K/N with 1 <= K <= N, e.g. 2/3"));
  }
  return shard;
}

PerStepOutput parse_per_step(std::string_view text) {
  if (text == "none") return PerStepOutput::kNone;
  if (text == "first") return PerStepOutput::kFirst;
  if (text == "all") return PerStepOutput::kAll;
  throw InputError(describe_bad_value("--per-step", "per-step", "'" + std::string(text) + "'",
                                      "none, first or all"));
}

BatchReport execute_batch(const BatchSpec& spec, const std::vector<RunTask>& tasks,
                          const fs::path& out, const ExecutionOptions& options) {
  const std::string batch = batch_fingerprint(spec);
  std::vector<std::string> run_ids;
  for (const RunTask& task : tasks) run_ids.push_back(task.id);
  fs::create_directories(out / "runs");
  // Temporaries of a process that was killed outright: run staging folders under runs/, and
  // experiment-level tables and sidecar (AtomicFile) that assemble() had not renamed yet.
  remove_stale_partials(out / "runs");
  remove_stale_partials(out);
  remove_tables_of_other_batches(out, batch);

  BatchReport report;
  std::vector<std::size_t> owned;
  for (std::size_t r = 0; r < tasks.size(); ++r) {
    if (options.shard.owns(r)) {
      owned.push_back(r);
    } else {
      ++report.other_shards;
    }
  }
  Progress progress(options.progress, spec.name, owned.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> computed{0};
  std::atomic<int> reused{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto worker = [&] {
    while (!failed.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= owned.size()) return;
      const RunTask& task = tasks[owned[k]];
      try {
        const fs::path folder = out / "runs" / task.id;
        if (recorded_fingerprint(folder) == run_fingerprint(batch, task)) {
          ++reused;
          progress.advance(true);
          continue;
        }
        throw_if_interrupted();
        compute_run(spec, task, batch, run_ids, folder);
        ++computed;
        progress.advance(false);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(owned.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  report.computed = computed.load();
  report.reused = reused.load();
  if (options.shard.is_whole() && !tasks.empty()) {
    assemble(out, Json::parse(read_file(out / "runs" / tasks.front().id / kRunSidecar)), run_ids);
    report.assembled = true;
  }
  return report;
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
        for (const char* key : {"kind", "experiment", "config", "methods", "output", "version",
                                "source_fingerprint", "build", "seed"}) {
          (void)run.at(key);
        }
        if (!reference) {
          reference = run;
          runs = run.at("batch_runs").get<std::vector<std::string>>();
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
    }
  }
  if (!reference) throw InputError("merge: no complete runs in the given folders");
  std::string missing;
  for (const std::string& id : runs) {
    if (!found.count(id)) missing += (missing.empty() ? "" : ", ") + id;
  }
  if (!missing.empty()) throw InputError("merge: missing runs: " + missing);
  fs::create_directories(out / "runs");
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
