#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/experiments/batch.h>
#include <abcirl/experiments/config.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {

/// Output options shared by `run` and `infer`.
struct OutputRequest {
  PerStepOutput per_step = PerStepOutput::kFirst;
  bool posteriors = false;
};

/// The tasks of an experiment: every AI on every obstacle set, AI-major (docs/formats.md).
std::vector<RunTask> experiment_tasks(const ExperimentConfig& config);

/// `abcirl run`: runs one experiment into out/<config.name>/.
BatchReport run_experiment(const ExperimentConfig& config, const std::filesystem::path& out,
                           const OutputRequest& output, const ExecutionOptions& execution);

/// What `abcirl infer` needs besides the trajectories.
struct InferRequest {
  std::string name = "infer";
  std::vector<std::string> methods;  ///< empty: every registered method
  bool pooled_mle = true;
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
  TrajectoryChecks checks;  ///< how the input trajectories are validated (--max-track-positions)
  /// Per-controller tables on the switching fit's labels instead of the recorded ones
  /// (--inferred-controllers; docs/switching.md).
  bool inferred_controllers = false;
  /// The closed-loop check of closed_loop.csv (--no-closed-loop skips it): every method's
  /// estimate run forward on the trajectory's obstacles, the LMDP policy with
  /// `closed_loop_seeds` seeds.
  bool closed_loop = true;
  int closed_loop_seeds = 20;
};

/// `abcirl infer`: reads and validates every trajectory first (nothing is written if any is
/// bad), then runs the methods on them into `out` exactly as an experiment's runs.
BatchReport infer_trajectories(const std::vector<TrajectoryFiles>& inputs,
                               const InferRequest& request, const std::filesystem::path& out,
                               const OutputRequest& output, const ExecutionOptions& execution);

/// The obstacles file beside "<name>.transitions.csv": "<name>.obstacles.csv".
std::filesystem::path obstacles_beside(const std::filesystem::path& transitions);

}  // namespace abcirl
