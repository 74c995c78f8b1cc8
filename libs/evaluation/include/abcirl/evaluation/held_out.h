#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/controllers/boundary_fields.h>

namespace abcirl {

/// Name of the experiment-level held-out table (docs/formats.md, held_out.csv).
inline constexpr const char* kHeldOutTable = "held_out";

/// Writes `<out>/held_out.csv` from the run folders `<out>/runs/<id>/` of `runs` (in run
/// order): for each AI, the methods are fitted on the first half of its runs (in run order:
/// obstacle sets 1-5 of 10) and scored on the other half. The fit of a method on a subset of
/// steps is the componentwise median of its pooled estimates (estimates.csv: the grid cell of
/// an ABC or likelihood posterior, the pooled MLE) over the training runs; its predictive at a
/// test step is the RL heading of that fit, smoothed as every predictive (scores.csv,
/// kPredictiveFloor), and scored on every step of the subset after the first. The baselines
/// (uniform-prior, true-theta) need no fit and are copied from the test runs' scores.csv.
/// `mode` is the field evaluation of the experiment. An AI with fewer than two runs, or runs
/// without a stored trajectory (no truth: `abcirl infer`), get no rows. Throws InputError for
/// a malformed run table.
void write_held_out_table(const std::filesystem::path& out, const std::vector<std::string>& runs,
                          FieldEvaluation mode);

}  // namespace abcirl
