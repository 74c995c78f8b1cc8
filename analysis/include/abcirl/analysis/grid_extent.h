#pragma once

#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// The sigma and alpha values of the prior grid's cells (docs/model.md 4), each increasing,
/// from the stored posteriors (snapshots.csv); both empty without any.
struct GridValues {
  std::vector<double> sigmas, alphas;
};
GridValues grid_values(const ResultSet& results);

/// The largest sigma and alpha of the prior grid (docs/model.md 4), from the stored posteriors
/// (snapshots.csv); `known` is false without any.
struct GridExtent {
  bool known = false;
  double max_sigma = 0.0;
  double max_alpha = 0.0;
};
GridExtent grid_extent(const ResultSet& results);

/// A true alpha that no grid cell holds: an AI's (`experiment` empty) or the secondary
/// controller's of `experiment` (`ai` 0).
struct TruthAboveGrid {
  int ai = 0;
  std::string experiment;
  double alpha = 0.0;
};

/// The true alphas above the grid's largest alpha, each once, in the order the experiments and
/// their runs list them (an AI's alpha more than 1e-9 above it, a secondary's any amount).
/// Empty when the extent is not known.
std::vector<TruthAboveGrid> truths_above_grid(const ResultSet& results, const GridExtent& extent);

}  // namespace abcirl
