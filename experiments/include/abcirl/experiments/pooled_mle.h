#pragma once

#include <memory>
#include <vector>

#include <abcirl/abc/scheme.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The pooled likelihood MLE (docs/model.md 6) of every subset of a run's steps (all, primary,
/// secondary; empty ones are skipped) as estimates.csv rows labelled "mle", appending a "fit"
/// timing row for each. When `schemes` holds the per-step likelihood scheme, its fit of all
/// steps is reused rather than computed again; otherwise the fit's profile follows the run's
/// prior, whose grid has `grid_sigmas` (docs/model.md 6).
std::vector<EstimateRow> pooled_mle_rows(const Trajectory& trajectory,
                                         const std::vector<std::unique_ptr<Scheme>>& schemes,
                                         const std::vector<double>& grid_sigmas,
                                         FieldEvaluation field_evaluation,
                                         std::vector<TimingRow>& timings);

}  // namespace abcirl
