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

/// The splits of every AI of `runs` (for the closed-loop check, whose fits are the medians of the
/// pooled estimates) (run folders `<out>/runs/<id>/`, in run order) with at
/// least two runs with a stored trajectory, in the order the AIs first appear. Throws
/// InputError for a malformed run table.
std::vector<HeldOutSplit> held_out_splits(const std::filesystem::path& out,
                                          const std::vector<std::string>& runs);

/// Writes the text of held_out.csv to `out` from the run folders `<results>/runs/<id>/` of
/// `runs` (in run order): for each AI, the methods are fitted on the first half of its runs (in run
/// order: obstacle sets 1-5 of 10) and their forecasts scored on every step of the other runs
/// (docs/model.md 5, "Held out"). The training runs fix every fitted quantity: theta, the
/// componentwise median of the method's pooled estimates (estimates.csv), and its temperature,
/// the median of the training runs' forecast temperatures (scores.csv; a fixed kernel keeps its
/// own gamma, the mle its fitted beta). A kernel method forecasts the RL heading of theta
/// through its kernel, the likelihood posterior and the mle the LMDP policy at theta and beta,
/// `oracle-plug-in` and `true-controller` the truth with the fitted beta or gamma;
/// `uniform-heading` and `prior-predictive` fit nothing and copy the test run's scores.csv.
/// Methods whose forecasts are identical by construction get one row, listing the others in
/// `identical_methods`. `field_evaluation` is the field evaluation of the experiment. An AI with
/// fewer than two runs, or runs without a stored trajectory (no truth: `abcirl infer`), get no
/// rows. The test runs are scored on `threads` threads; the bytes do not depend on it. Throws
/// InputError for a malformed run table, Interrupted on SIGINT or SIGTERM.
void write_held_out_table(std::ostream& out, const std::filesystem::path& results,
                          const std::vector<std::string>& runs, FieldEvaluation field_evaluation,
                          int threads = 1);

}  // namespace abcirl
