#pragma once

// The run pipeline: one run from its trajectory to its folder of tables. Private to the
// experiments library.

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/experiments/batch.h>

namespace abcirl {

/// Produces the task's trajectory, runs every method and the pooled MLE on it, and writes the
/// run's tables and sidecar into `run_folder` (staged, renamed into place when complete).
/// Returns warnings naming the run: a pooled fit that failed numerically is written as n/a with
/// the reason in its note, and said here.
std::vector<std::string> compute_run(const BatchSpec& spec, const RunTask& task,
                                     const std::string& batch,
                                     const std::vector<std::string>& batch_runs,
                                     const std::filesystem::path& run_folder);

}  // namespace abcirl
