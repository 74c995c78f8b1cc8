#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Width of the common fine grid's bins (docs/formats.md, calibration.csv).
inline constexpr double kFineGridWidth = 0.025;

/// Sigma spacing of the APF consistent set (apf_consistent_set): ten strips a fine bin.
inline constexpr int kApfStripsPerBin = 10;

/// LMDP draws (the first ones) whose reference posterior gets the Laplace check.
inline constexpr int kLaplaceCheckedDraws = 10;

/// What calibration_rows computes beside the methods' rows.
struct CalibrationOptions {
  bool reference = false;      ///< the exact LMDP posterior (row "reference")
  bool apf_exact = false;      ///< the APF data's exact posterior (row "apf-exact")
  bool laplace_check = false;  ///< check the reference's Laplace integral (with `reference`)
  /// The reference's prior of beta, log-uniform (the LMDP demonstrator's when it draws beta).
  double beta_min = 1e-2;
  double beta_max = 1e6;
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
};

/// The calibration rows of one single-controller run with a known truth (empty otherwise),
/// every method's run-level posterior on the fine grid over `box`:
/// * methods on the grid: the product pooling of their per-step posteriors over all steps
///   (SubsetMetrics::pooled_log_posterior), point estimate the pooled cell, and its truth level
///   tempered at every temperature(k);
/// * schemes with their own run posterior (smc): its weighted particles, estimate their mean;
/// * `mle` and `mle-robust`: the Wald approximation N(MLE, covariance) of the pooled fit with
///   the observed-information and the sandwich covariance (the likelihood scheme's fit's, when
///   it ran; else the standard errors without correlation), coverage by the Wald ellipse;
/// * with `reference`: the exact LMDP posterior (reference_posterior, libs/likelihood) as the
///   row "reference", with the Laplace check when asked;
/// * with `apf_exact`: the uniform posterior on the APF consistent set (apf_consistent_set,
///   libs/likelihood) as the row "apf-exact"; the other rows' distances are then measured
///   from it, else from "reference" (column `against`).
/// Appends the references' costs to `timings`.
std::vector<CalibrationRow> calibration_rows(
    const Trajectory& trajectory, const std::optional<RunTruth>& truth, const GridPrior& grid,
    const UniformPrior& box, const std::vector<MethodResults>& results,
    const std::vector<std::unique_ptr<Scheme>>& schemes, const std::vector<EstimateRow>& mle,
    const CalibrationOptions& options, std::vector<TimingRow>& timings);

}  // namespace abcirl
