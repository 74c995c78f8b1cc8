#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/experiments/config.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// Slice K of N of a batch's runs (`--shard K/N`, 1-based K): runs r with r mod N = K - 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool is_whole() const { return count == 1; }
  bool owns(std::size_t run) const { return static_cast<int>(run % count) == index - 1; }
};

/// Parses "K/N" (1 <= K <= N); InputError naming the flag and value otherwise.
Shard parse_shard(std::string_view text);

/// Which runs get per-step tables (docs/formats.md, steps/).
enum class PerStepOutput { kNone, kFirst, kAll };
PerStepOutput parse_per_step(std::string_view text);

/// One run of a batch: a simulation to perform or a trajectory already read.
struct RunTask {
  std::string id;  ///< folder name under runs/, e.g. "ai1-set01"
  RunLabel label;
  std::optional<RunTruth> truth;
  std::optional<std::uint64_t> seed;  ///< obstacle-set seed of a simulated run
  bool first_of_group = false;        ///< set 1 of its AI: gets per-step files and snapshots
  std::function<Trajectory()> produce;
  std::string input_fingerprint;  ///< hash of the inputs that are not in the config
  /// Of a theta sample's run: who demonstrated it ("apf", "lmdp"), which draw (from 1), and
  /// the prior of beta that an LMDP demonstrator drew its beta from (calibration_rows).
  std::string demonstrator;
  int draw = 0;
  std::optional<std::pair<double, double>> beta_prior;
};

/// Everything that determines a batch's results, apart from its tasks.
struct BatchSpec {
  std::string kind;                 ///< "experiment" or "infer"
  std::string name;                 ///< experiment name, the `experiment` column
  std::string config_json;          ///< canonical configuration, recorded in every sidecar
  std::vector<MethodSpec> methods;  ///< parsed once; schemes are built from them per run
  bool pooled_mle = true;
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
  std::set<int> snapshot_steps;
  WorldOptions world;
  PerStepOutput per_step = PerStepOutput::kFirst;
  bool posteriors = false;
  /// The grid prior's axes (docs/model.md 4 by default) and the continuous prior of sampling
  /// schemes and of the calibration metrics (the grid's hull by default).
  std::vector<double> grid_sigmas = GridPrior::study_grid().sigmas();
  std::vector<double> grid_alphas = GridPrior::study_grid().alphas();
  std::optional<UniformPrior> continuous_prior;
  bool reference_posterior = false;  ///< calibration.csv compares with the exact posterior
  /// Per-controller tables (and the pooled MLE's subsets) on the labels the switching fit
  /// infers, not the recorded ones (docs/switching.md); attribution.csv still scores against
  /// the recorded labels.
  bool inferred_controllers = false;
  /// The switching fit's takeover rules and whether to score the ablations (docs/switching.md).
  SwitchingConfig switching;
  /// The in-sample closed-loop check of every run (closed_loop.csv) with this many seeds for
  /// each LMDP policy; empty: none (docs/formats.md).
  std::optional<int> closed_loop_seeds;
  /// The profile NLL over the grid and each method's run-level posterior, for set 1 of each
  /// AI (profile.csv, run_posteriors.csv).
  bool identifiability = false;
};

/// How a batch is executed; never changes its results.
struct ExecutionOptions {
  int threads = 1;
  Shard shard;
  bool progress = false;  ///< a progress line on stderr
  /// Write even when the results folder holds another batch (another kind, name or run list):
  /// its tables are replaced, and its run folders that abcirl wrote are removed, once the new
  /// results are complete (a folder holding any file abcirl did not write is left, with a
  /// warning). Without it, UsageError. A file that abcirl did not write is never overwritten.
  bool replace = false;
};

struct BatchReport {
  int computed = 0;
  int reused = 0;
  int other_shards = 0;
  bool assembled = false;
  /// What the command prints as warnings: a pooled fit that failed on a run (written n/a), a
  /// folder under runs/ that --replace left because abcirl did not write it.
  std::vector<std::string> warnings;
};

/// Runs the tasks of `shard` in parallel, each into out/runs/<id>/ (written to a temporary
/// folder and renamed into place when complete), reusing any run folder whose fingerprint
/// matches. Unsharded, it then assembles the experiment-level tables. Output bytes do not
/// depend on the thread count. Throws Interrupted on SIGINT/SIGTERM with every finished run
/// intact and no partial files left.
BatchReport execute_batch(const BatchSpec& spec, const std::vector<RunTask>& tasks,
                          const std::filesystem::path& out, const ExecutionOptions& options);

/// Combines the run folders of `sources` (results folders of shards) into `out` and assembles
/// its tables: exactly what one unsharded process writes. InputError when sources disagree on
/// the configuration or a run is missing; UsageError, with nothing written, when `out` is not
/// a usable folder or holds another batch's results or files abcirl did not write (unless
/// `replace`: ExecutionOptions::replace). Returns warnings as BatchReport::warnings.
std::vector<std::string> merge_results(const std::vector<std::filesystem::path>& sources,
                                       const std::filesystem::path& out, bool replace = false);

/// Names of the tables every run folder holds. The top of a results folder repeats none of them
/// (readers concatenate the run folders': results/verified_files.h read_run_tables()).
const std::vector<std::string>& batch_tables();

/// The file name `table` is stored under, in a run folder and at the top of a results folder:
/// "<table>.csv.zst", zstd-compressed (docs/formats.md, "Compressed tables").
std::string table_file_name(const std::string& table);

}  // namespace abcirl
