#include <algorithm>
#include <set>

#include <abcirl/analysis/grid_extent.h>

namespace abcirl {

GridValues grid_values(const ResultSet& results) {
  std::set<double> sigmas, alphas;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const SnapshotRecord& row : experiment.snapshots) {
      sigmas.insert(row.sigma);
      alphas.insert(row.alpha);
    }
  }
  return {{sigmas.begin(), sigmas.end()}, {alphas.begin(), alphas.end()}};
}

GridExtent grid_extent(const ResultSet& results) {
  const GridValues values = grid_values(results);
  GridExtent extent;
  if (values.sigmas.empty()) return extent;
  extent.known = true;
  extent.max_sigma = std::max(0.0, values.sigmas.back());
  extent.max_alpha = std::max(0.0, values.alphas.back());
  return extent;
}

std::vector<TruthAboveGrid> truths_above_grid(const ResultSet& results, const GridExtent& extent) {
  std::vector<TruthAboveGrid> above;
  if (!extent.known) return above;
  const auto add = [&](const TruthAboveGrid& truth) {
    const bool listed = std::any_of(above.begin(), above.end(), [&](const TruthAboveGrid& t) {
      return t.ai == truth.ai && t.experiment == truth.experiment && t.alpha == truth.alpha;
    });
    if (!listed) above.push_back(truth);
  };
  for (const ExperimentResults& experiment : results.experiments) {
    for (const RunRecord& run : experiment.runs) {
      if (run.alpha > extent.max_alpha + 1e-9) add({run.ai, "", run.alpha});
    }
    if (experiment.secondary_alpha && *experiment.secondary_alpha > extent.max_alpha) {
      add({0, experiment.name, *experiment.secondary_alpha});
    }
  }
  return above;
}

}  // namespace abcirl
