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
/// obstacle sets 1-5 of 10) and their forecasts scored on every step of the other runs
/// (docs/model.md 5, "Held out"). The training runs fix every fitted quantity: theta, the
/// componentwise median of the method's pooled estimates (estimates.csv), and its temperature,
/// the median of the training runs' forecast temperatures (scores.csv; a fixed kernel keeps its
/// own gamma, the mle its fitted beta). A kernel method forecasts the RL heading of theta
/// through its kernel, the likelihood posterior and the mle the LMDP policy at theta and beta,
/// `oracle-plug-in` and `true-controller` the truth with the fitted beta or gamma;
/// `uniform-heading` and `prior-predictive` fit nothing and copy the test run's scores.csv.
/// Methods whose forecasts are identical by construction get one row, listing the others in
/// `identical_methods`. `mode` is the field evaluation of the experiment. An AI with fewer than
/// two runs, or runs without a stored trajectory (no truth: `abcirl infer`), get no rows.
/// Throws InputError for a malformed run table.
void write_held_out_table(const std::filesystem::path& out, const std::vector<std::string>& runs,
                          FieldEvaluation mode);

}  // namespace abcirl
