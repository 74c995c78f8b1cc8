#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/evaluation/run_analysis.h>

namespace abcirl {

/// Name of the experiment-level held-out table (docs/formats.md, held_out.csv).
inline constexpr const char* kHeldOutTable = "held_out";

/// A run of a held-out split, as its runs.csv names it.
struct HeldOutRun {
  std::string id;  ///< folder name under runs/
  std::string experiment;
  std::string ai;
  std::string set;
};

/// A method's fit on one subset of steps of an AI's training runs.
struct HeldOutFit {
  std::string method;
  Subset subset = Subset::kAll;
  /// The componentwise median of the pooled estimates over the training runs; empty when no
  /// training run has one (`note` says so).
  std::optional<FieldParameters> theta;
  /// The median of their inverse temperatures, when every one has one (the `mle` fit).
  std::optional<double> beta;
  std::string train_sets;  ///< the training runs' obstacle sets, separated by ';'
  std::string note;
};

/// One AI's runs, split in run order into a training half (the first half, rounded down) and
/// the test runs, with every (method, subset) of estimates.csv fitted on the training half, in
/// table order.
struct HeldOutSplit {
  std::string ai;
  std::vector<HeldOutRun> train;
  std::vector<HeldOutRun> test;
  std::vector<HeldOutFit> fits;
};

/// The splits of every AI of `runs` (run folders `<out>/runs/<id>/`, in run order) with at
/// least two runs with a stored trajectory, in the order the AIs first appear. Throws
/// InputError for a malformed run table.
std::vector<HeldOutSplit> held_out_splits(const std::filesystem::path& out,
                                          const std::vector<std::string>& runs);

/// Writes the text of held_out.csv to `out` from the run folders `<results>/runs/<id>/` of `runs`
/// (in run order): for each AI, the methods are fitted on the first half of its runs (in run order:
/// obstacle sets 1-5 of 10) and scored on the other half. The fit of a method on a subset of
/// steps is the componentwise median of its pooled estimates (estimates.csv: the grid cell of
/// an ABC or likelihood posterior, the pooled MLE) over the training runs; its predictive at a
/// test step is the RL heading of that fit, smoothed as every predictive (scores.csv,
/// kPredictiveFloor), and scored on every step of the subset after the first. The baselines
/// (uniform-prior, true-theta) need no fit and are copied from the test runs' scores.csv.
/// `mode` is the field evaluation of the experiment. An AI with fewer than two runs, or runs
/// without a stored trajectory (no truth: `abcirl infer`), get no rows. Throws InputError for
/// a malformed run table, Interrupted on SIGINT or SIGTERM.
void write_held_out_table(std::ostream& out, const std::filesystem::path& results,
                          const std::vector<std::string>& runs, FieldEvaluation mode);

}  // namespace abcirl
