// The batch executor: the thread pool over a shard's runs, progress, and the flag parsers.
#include <atomic>
#include <charconv>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "assembly.h"
#include "folder_ownership.h"
#include "run_pipeline.h"
#include "run_store.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/experiments/batch.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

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
      "runs",        "r2",        "epsilon",       "entropy",     "estimates",
      "scores",      "snapshots", "timings",       "calibration", "attribution",
      "closed_loop", "profile",   "run_posteriors"};
  return tables;
}

std::string table_file_name(const std::string& table) { return table + ".csv.zst"; }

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
    throw UsageError(describe_bad_value("--shard", "shard", "'" + std::string(text) + "'",
                                        "K/N with 1 <= K <= N, e.g. 2/3"));
  }
  return shard;
}

PerStepOutput parse_per_step(std::string_view text) {
  if (text == "none") return PerStepOutput::kNone;
  if (text == "first") return PerStepOutput::kFirst;
  if (text == "all") return PerStepOutput::kAll;
  throw UsageError(describe_bad_value("--per-step", "per-step", "'" + std::string(text) + "'",
                                      "none, first or all"));
}

namespace {

// The run folders of `owned` that will be computed must be abcirl's to replace: checked before
// any work, so that a folder holding someone's file stops the batch at once, not after hours.
void check_run_folders(const fs::path& out, const std::vector<RunTask>& tasks,
                       const std::vector<std::size_t>& owned, const std::string& batch) {
  for (const std::size_t r : owned) {
    const fs::path folder = out / "runs" / tasks[r].id;
    if (!fs::exists(fs::symlink_status(folder)) ||
        is_reusable_run(folder, run_fingerprint(batch, tasks[r]))) {
      continue;
    }
    if (const std::optional<std::string> problem = run_folder_foreign_problem(folder)) {
      throw UsageError(*problem +
                       ": nothing was written: move it away (the run folder is recomputed)");
    }
  }
}

// The runs of a batch computed by a pool of threads. A run whose computation fails numerically
// is recorded and the others go on; any other failure (an interrupt, a full disk, a bug) stops
// every thread at its next run.
class RunPool {
 public:
  RunPool(const BatchSpec& spec, const std::vector<RunTask>& tasks, const fs::path& out,
          std::vector<std::size_t> owned, Progress& progress)
      : spec_(spec), tasks_(tasks), out_(out), owned_(std::move(owned)), progress_(progress) {
    batch_ = batch_fingerprint(spec);
    for (const RunTask& task : tasks) run_ids_.push_back(task.id);
  }

  void run(int threads) {
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back([this] { work(); });
    work();
    for (std::thread& thread : pool) thread.join();
    if (failure_) std::rethrow_exception(failure_);
    if (!numerical_.empty()) {
      std::string runs;
      for (const std::string& message : numerical_) runs += "\n  " + message;
      throw NumericalError(std::to_string(numerical_.size()) + " of " +
                           std::to_string(owned_.size()) +
                           " runs failed (the others are complete and kept):" + runs);
    }
  }

  int computed() const { return computed_.load(); }
  int reused() const { return reused_.load(); }
  std::vector<std::string> warnings() const { return warnings_; }

 private:
  void work() {
    while (!failed_.load()) {
      const std::size_t k = next_.fetch_add(1);
      if (k >= owned_.size()) return;
      const RunTask& task = tasks_[owned_[k]];
      try {
        const fs::path folder = out_ / "runs" / task.id;
        if (is_reusable_run(folder, run_fingerprint(batch_, task))) {
          ++reused_;
          progress_.advance(true);
          continue;
        }
        throw_if_interrupted();
        const std::vector<std::string> warnings =
            compute_run(spec_, task, batch_, run_ids_, folder);
        ++computed_;
        progress_.advance(false);
        const std::lock_guard lock(mutex_);
        warnings_.insert(warnings_.end(), warnings.begin(), warnings.end());
      } catch (const NumericalError& error) {
        const std::lock_guard lock(mutex_);
        numerical_.push_back("run " + task.id + ": " + error.what());
      } catch (...) {
        const std::lock_guard lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
        failed_.store(true);
      }
    }
  }

  const BatchSpec& spec_;
  const std::vector<RunTask>& tasks_;
  fs::path out_;
  std::vector<std::size_t> owned_;
  Progress& progress_;
  std::string batch_;
  std::vector<std::string> run_ids_;
  std::atomic<std::size_t> next_{0};
  std::atomic<int> computed_{0};
  std::atomic<int> reused_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr failure_;
  std::vector<std::string> numerical_;
  std::vector<std::string> warnings_;
  std::mutex mutex_;
};

}  // namespace

BatchReport execute_batch(const BatchSpec& spec, const std::vector<RunTask>& tasks,
                          const fs::path& out, const ExecutionOptions& options) {
  std::vector<std::string> run_ids;
  for (const RunTask& task : tasks) run_ids.push_back(task.id);
  require_output_folder(out);
  if (!fs::is_directory(out)) fs::create_directories(out);
  // One process assembles a folder at a time; the shards of one batch share it.
  const FolderLock folder_lock(
      out, options.shard.is_whole() ? FolderLock::Mode::kExclusive : FolderLock::Mode::kShared);
  check_folder_owner(out, {spec.kind, spec.name, run_ids}, options.replace);
  if (!fs::is_directory(out / "runs")) fs::create_directories(out / "runs");
  // Temporaries of a process that was killed outright: run staging folders under runs/, and
  // experiment-level tables and sidecar (AtomicFile) that assemble() had not renamed yet.
  // The old experiment-level tables stay until the new ones replace them (assemble()).
  remove_stale_partials(out / "runs");
  remove_stale_partials(out);

  BatchReport report;
  std::vector<std::size_t> owned;
  for (std::size_t r = 0; r < tasks.size(); ++r) {
    if (options.shard.owns(r)) {
      owned.push_back(r);
    } else {
      ++report.other_shards;
    }
  }
  check_run_folders(out, tasks, owned, batch_fingerprint(spec));
  Progress progress(options.progress, spec.name, owned.size());
  RunPool pool(spec, tasks, out, owned, progress);
  pool.run(std::max(1, std::min<int>(options.threads, static_cast<int>(owned.size()))));
  report.computed = pool.computed();
  report.reused = pool.reused();
  report.warnings = pool.warnings();
  if (options.shard.is_whole() && !tasks.empty()) {
    const Json first_run = Json::parse(read_file(out / "runs" / tasks.front().id / kRunSidecar));
    if (report.computed > 0 || !assembly_is_current(out, first_run, run_ids)) {
      assemble(out, first_run, run_ids, options.threads);
    }
    if (options.replace) {
      const std::vector<std::string> left = remove_other_runs(out, run_ids);
      report.warnings.insert(report.warnings.end(), left.begin(), left.end());
    }
    report.assembled = true;
  }
  return report;
}

}  // namespace abcirl
