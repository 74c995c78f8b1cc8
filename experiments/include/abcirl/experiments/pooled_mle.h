#pragma once

#include <abcirl/analysis/tables.h>
#include <abcirl/world/trajectory.h>

#include <vector>

namespace abcirl {

/// The pooled likelihood MLE (SPEC.md 6) of every non-empty subset of a run's steps (all,
/// primary, secondary) as estimates.csv rows labelled "mle"; appends a "fit" timing row each.
std::vector<EstimateRow> pooled_mle_rows(const Trajectory& trajectory,
                                         std::vector<TimingRow>& timings);

}  // namespace abcirl
