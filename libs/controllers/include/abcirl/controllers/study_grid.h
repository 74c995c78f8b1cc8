#pragma once

#include <vector>

namespace abcirl {

/// The study's parameter grid (docs/model.md 4), the one definition of it: sigma in {0.05, 0.15,
/// ..., 1.35} (14 values) and alpha in {0.05, 0.15, ..., 0.95} (10 values). The ABC grid prior
/// (GridPrior::study_grid) and the likelihood's default profile sigmas are built from it, and a
/// config's "grid" key replaces it for the ABC schemes.
std::vector<double> study_grid_sigmas();
std::vector<double> study_grid_alphas();

/// The sigma bounds of the study, each defined here only. The box the study grid's cells cover
/// (GridPrior::hull of the study grid, docs/model.md 4) runs from the first grid sigma, 0.05,
/// which is also the lower end of the likelihood's sigma search (docs/model.md 6), to half a
/// spacing above the last, 1.4: the default prior of a config's theta sample. The likelihood
/// searches sigma up to 1.5, beyond the grid (docs/model.md 6).
inline constexpr double kStudySigmaLow = 0.05;
inline constexpr double kStudySigmaHigh = 1.4;
inline constexpr double kSigmaSearchHigh = 1.5;

}  // namespace abcirl
