#include <algorithm>
#include <map>

#include <abcirl/analysis/grid_sensitivity.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

bool contains(const std::vector<long long>& sets, long long set) {
  return std::find(sets.begin(), sets.end(), set) != sets.end();
}

// Median R-squared of `method`'s rows for AI `ai` and `subset`, over `sets`.
std::optional<double> median_r2(const std::vector<R2Record>& rows, int ai,
                                const std::string& method, const std::string& subset,
                                const std::vector<long long>& sets) {
  std::vector<double> values;
  for (const R2Record& row : rows) {
    if (row.ai != ai || row.method != method || row.subset != subset ||
        row.predictor != kMainPredictor || !row.r2 || !contains(sets, row.set)) {
      continue;
    }
    values.push_back(*row.r2);
  }
  return median_or_none(values);
}

bool ai2_lowest(const std::map<int, double>& medians) {
  return std::all_of(medians.begin(), medians.end(),
                     [&](const auto& entry) { return medians.at(2) <= entry.second; });
}

}  // namespace

GridSensitivity compare_grids(const ExperimentResults& study, const std::vector<R2Record>& fine_r2,
                              const std::vector<EstimateRecord>& fine_estimates) {
  GridSensitivity result;
  result.subset = study.has_secondary() ? "secondary" : "primary";
  for (const R2Record& row : fine_r2) {
    if (!contains(result.sets, row.set)) result.sets.push_back(row.set);
    if (std::find(result.methods.begin(), result.methods.end(), row.method) ==
        result.methods.end()) {
      result.methods.push_back(row.method);
    }
  }
  std::vector<double> all_study, all_fine;
  for (const std::string& method : result.methods) {
    std::map<int, double> study_medians, fine_medians;
    for (const int ai : study.ais) {
      const auto on_study = median_r2(study.r2, ai, method, result.subset, result.sets);
      const auto on_fine = median_r2(fine_r2, ai, method, result.subset, result.sets);
      result.medians.push_back({method, ai, on_study, on_fine});
      if (on_study) study_medians[ai] = *on_study;
      if (on_fine) fine_medians[ai] = *on_fine;
    }
    for (const auto& [ai, value] : study_medians) all_study.push_back(value);
    for (const auto& [ai, value] : fine_medians) all_fine.push_back(value);
    if (!study_medians.count(2) || !fine_medians.count(2) || study_medians.size() < 2) continue;
    ++result.compared;
    result.ai2_lowest_study += ai2_lowest(study_medians) ? 1 : 0;
    result.ai2_lowest_fine += ai2_lowest(fine_medians) ? 1 : 0;
  }
  if (!all_study.empty() && !all_fine.empty()) {
    result.median_study = median(all_study);
    result.median_fine = median(all_fine);
  }
  // AI 2's alpha lies beyond the study's grid, whose end caps the estimate (docs/model.md 4).
  std::vector<double> study_alpha, fine_alpha;
  for (const EstimateRecord& row : study.estimates) {
    if (row.ai == 2 && row.subset == "all" && row.alpha && study.describe(row.method) &&
        study.describe(row.method)->scheme == "grid" && contains(result.sets, row.set)) {
      study_alpha.push_back(*row.alpha);
    }
  }
  for (const EstimateRecord& row : fine_estimates) {
    if (row.ai == 2 && row.subset == "all" && row.alpha) fine_alpha.push_back(*row.alpha);
  }
  result.ai2_alpha_study = median_or_none(study_alpha);
  result.ai2_alpha_fine = median_or_none(fine_alpha);
  return result;
}

}  // namespace abcirl
