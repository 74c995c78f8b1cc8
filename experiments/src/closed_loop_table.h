#pragma once

// The closed-loop check (docs/formats.md, closed_loop.csv): fitted controllers run forward on a
// run's own obstacles, their behaviour against the demonstrator's. Private to the experiments
// library.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <abcirl/closed_loop/closed_loop.h>
#include <abcirl/evaluation/tables.h>

namespace abcirl {

/// Seeds of every LMDP policy's closed-loop runs by default (docs/formats.md, closed_loop.csv).
inline constexpr int kClosedLoopSeeds = 20;

/// Names of the closed-loop tables: the in-sample check of each run (`abcirl infer`), and the
/// held-out check and its paths at the experiment level.
inline constexpr const char* kClosedLoopTable = "closed_loop";
inline constexpr const char* kHeldOutClosedLoopTable = "held_out_closed_loop";
inline constexpr const char* kClosedLoopPathsTable = "closed_loop_paths";

/// The header line of closed_loop.csv and held_out_closed_loop.csv.
std::string closed_loop_header();

/// A method's model of a run as a row names it.
struct ClosedLoopModel {
  std::string method;
  std::string train_sets;            ///< "own" for the in-sample check
  std::optional<FittedModel> model;  ///< empty: no estimate (`note` says why)
  std::string note;
};

/// The in-sample check of one run (`abcirl infer`): every model run forward on `trajectory`
/// (its RL controller, and, when it has betas and `seeds` > 0, its LMDP policy with `seeds`
/// seeds), after the demonstrator's own row. Rows in the order of `models`.
void write_closed_loop_rows(std::ostream& out, const RunLabel& label, const Trajectory& trajectory,
                            const std::vector<ClosedLoopModel>& models, const WorldOptions& world,
                            int seeds, FieldEvaluation field_evaluation);

/// The text of the two held-out closed-loop tables.
struct ClosedLoopTables {
  std::string checks;  ///< held_out_closed_loop.csv
  std::string paths;   ///< closed_loop_paths.csv
};

/// The held-out check of an experiment: for each AI (analysis/held_out.h's splits) every method
/// fitted on the training runs, and the truth, run forward on each test run; the text of
/// `held_out_closed_loop.csv`, and of `closed_loop_paths.csv` with the paths of the test runs
/// whose `mle` RL path strays from the observed one over its first 500 steps (100 for shorter
/// runs) the median distance (typical) and the most (worst). `out` is the results folder,
/// `config` the experiment's configuration (its secondary controller's takeover rule); `seeds`
/// those of each LMDP policy (0: RL controllers only). Test runs are computed on `threads`
/// threads; the bytes do not depend on it.
ClosedLoopTables held_out_closed_loop_tables(const std::filesystem::path& out,
                                             const std::vector<std::string>& runs,
                                             const nlohmann::json& config, int seeds,
                                             FieldEvaluation field_evaluation, int threads);

}  // namespace abcirl
