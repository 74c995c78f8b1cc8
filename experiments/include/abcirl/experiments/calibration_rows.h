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

/// The calibration rows of one single-controller run with a known truth (empty otherwise),
/// every method's run-level posterior on the fine grid over `box`:
/// * methods on the grid: the product pooling of their per-step posteriors over all steps
///   (SubsetMetrics::pooled_log_posterior), point estimate the pooled cell;
/// * schemes with their own run posterior (smc): its weighted particles, estimate their mean;
/// * `mle` and `mle-robust`: the Wald approximation N(MLE, covariance) of the pooled fit with
///   the observed-information and the sandwich covariance (the likelihood scheme's fit's, when
///   it ran; else the standard errors without correlation), coverage by the Wald ellipse;
/// * with `reference`: the exact LMDP posterior (reference_posterior, libs/likelihood) as the
///   row "reference", and every other row's distances from it.
/// Appends the reference's cost to `timings` ("reference", "posterior").
std::vector<CalibrationRow> calibration_rows(
    const Trajectory& trajectory, const std::optional<RunTruth>& truth, const GridPrior& grid,
    const UniformPrior& box, const std::vector<MethodResults>& results,
    const std::vector<std::unique_ptr<Scheme>>& schemes, const std::vector<EstimateRow>& mle,
    bool reference, FieldEvaluation evaluation, std::vector<TimingRow>& timings);

}  // namespace abcirl
