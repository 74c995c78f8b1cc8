#pragma once

// What a run's data pin down (docs/formats.md, profile.csv and run_posteriors.csv): the profile
// NLL over the grid of (sigma, alpha) and each method's run-level posterior on it. Private to the
// experiments library.

#include <optional>
#include <ostream>
#include <vector>

#include <abcirl/abc/prior.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/likelihood/profile_grid.h>

namespace abcirl {

/// profile.csv: one row per cell of `profile` (none when empty); a header line first when
/// `header`.
void write_profile_table(std::ostream& out, const RunLabel& label,
                         const std::optional<ProfileGrid>& profile, bool header);

/// run_posteriors.csv: every method's run-level posterior over all steps (the product of its
/// per-step posteriors, normalised: SubsetMetrics::pooled_log_posterior) on the cells of
/// `grid`, when `write` is true and the method has one.
void write_run_posteriors_table(std::ostream& out, const RunLabel& label, const GridPrior& grid,
                                const std::vector<MethodResults>& results, bool write, bool header);

}  // namespace abcirl
