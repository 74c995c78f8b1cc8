#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>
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
};

/// Everything that determines a batch's results, apart from its tasks.
struct BatchSpec {
  std::string kind;                 ///< "experiment" or "infer"
  std::string name;                 ///< experiment name, the `experiment` column
  std::string config_json;          ///< canonical configuration, recorded in every sidecar
  std::vector<MethodSpec> methods;  ///< parsed once; schemes are built from them per run
  bool pooled_mle = true;
  FieldEvaluation evaluation = FieldEvaluation::kFast;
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
};

/// How a batch is executed; never changes its results.
struct ExecutionOptions {
  int threads = 1;
  Shard shard;
  bool progress = false;  ///< a progress line on stderr
  /// Write even when the results folder holds another batch (another kind, name or run list):
  /// its tables and sidecar are replaced and its run folders that the new batch does not have
  /// are removed, once the new results are complete. Without it, UsageError.
  bool replace = false;
};

struct BatchReport {
  int computed = 0;
  int reused = 0;
  int other_shards = 0;
  bool assembled = false;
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
/// the configuration or a run is missing.
void merge_results(const std::vector<std::filesystem::path>& sources,
                   const std::filesystem::path& out);

/// Names of the tables assembled at the top of a results folder.
const std::vector<std::string>& batch_tables();

}  // namespace abcirl
