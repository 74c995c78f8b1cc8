#pragma once

#include <vector>

namespace abcirl {

/// The study's parameter grid (docs/model.md 4), the one definition of it: sigma in {0.05, 0.15,
/// ..., 1.35} (14 values) and alpha in {0.05, 0.15, ..., 0.95} (10 values). The ABC grid prior
/// (GridPrior::study_grid) and the likelihood's default profile sigmas are built from it, and a
/// config's "grid" key replaces it for the ABC schemes.
std::vector<double> study_grid_sigmas();
std::vector<double> study_grid_alphas();

}  // namespace abcirl
