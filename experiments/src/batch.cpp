// The batch executor: the thread pool over a shard's runs, progress, and the flag parsers.
#include <atomic>
#include <charconv>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "assembly.h"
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

BatchReport execute_batch(const BatchSpec& spec, const std::vector<RunTask>& tasks,
                          const fs::path& out, const ExecutionOptions& options) {
  const std::string batch = batch_fingerprint(spec);
  std::vector<std::string> run_ids;
  for (const RunTask& task : tasks) run_ids.push_back(task.id);
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw UsageError(out.string() + ": exists and is not a folder: expected a results folder");
  }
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
        if (is_reusable_run(folder, run_fingerprint(batch, task))) {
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
    const Json first_run = Json::parse(read_file(out / "runs" / tasks.front().id / kRunSidecar));
    if (report.computed > 0 || !assembly_is_current(out, first_run, run_ids)) {
      assemble(out, first_run, run_ids, options.threads);
    }
    if (options.replace) remove_other_runs(out, run_ids);
    report.assembled = true;
  }
  return report;
}

}  // namespace abcirl
