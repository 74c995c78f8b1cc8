#include <algorithm>
#include <cmath>

#include <abcirl/analysis/run_length.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

RunLengthPoint point_of(const RunLengthInput& input, const std::string& method) {
  RunLengthPoint point;
  point.n = input.n;
  const ExperimentResults& experiment = *input.experiment;
  std::vector<double> errors, widths_sigma, widths_alpha, scores, held_out;
  for (const EstimateRecord& estimate : experiment.estimates) {
    if (estimate.method != method || estimate.subset != "all") continue;
    ++point.runs;
    if (!estimate.sigma || !estimate.alpha || !estimate.true_sigma || !estimate.true_alpha ||
        !estimate.sigma_identified) {
      continue;
    }
    errors.push_back(
        std::hypot(*estimate.sigma - *estimate.true_sigma, *estimate.alpha - *estimate.true_alpha));
  }
  for (const IntervalWidths& widths : input.widths) {
    if (widths.method != method) continue;
    if (widths.sigma) widths_sigma.push_back(*widths.sigma);
    if (widths.alpha) widths_alpha.push_back(*widths.alpha);
  }
  for (const ScoreRecord& score : experiment.scores) {
    if (score.method == method && score.subset == "all" && score.log_score) {
      scores.push_back(*score.log_score);
    }
  }
  for (const HeldOutRecord& score : experiment.held_out) {
    if (score.method == method && score.subset == "all" && score.log_score) {
      held_out.push_back(*score.log_score);
    }
  }
  point.error = median_or_none(errors);
  point.width_sigma = median_or_none(widths_sigma);
  point.width_alpha = median_or_none(widths_alpha);
  point.log_score = median_or_none(scores);
  point.held_out_log_score = median_or_none(held_out);
  return point;
}

}  // namespace

std::vector<RunLengthCurve> run_length_curves(const std::vector<RunLengthInput>& inputs) {
  std::vector<RunLengthInput> sorted = inputs;
  std::sort(sorted.begin(), sorted.end(),
            [](const RunLengthInput& a, const RunLengthInput& b) { return a.n < b.n; });
  std::vector<RunLengthCurve> curves;
  if (sorted.empty()) return curves;
  std::vector<std::string> methods = sorted.front().experiment->methods;
  for (const RunLengthInput& input : sorted) {
    for (const std::string& method : input.experiment->methods) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
  }
  for (const std::string& method : methods) {
    RunLengthCurve curve;
    curve.method = method;
    for (const RunLengthInput& input : sorted) curve.points.push_back(point_of(input, method));
    // A method without pooled estimates (the switching fit's rows) has no curve.
    if (std::none_of(curve.points.begin(), curve.points.end(),
                     [](const RunLengthPoint& p) { return p.runs > 0; })) {
      continue;
    }
    for (std::size_t k = 1; k < curve.points.size(); ++k) {
      const RunLengthPoint& a = curve.points[k - 1];
      const RunLengthPoint& b = curve.points[k];
      if (a.error && b.error && *a.error > 0.0 && *b.error > 0.0) {
        curve.slopes.push_back(std::log(*b.error / *a.error) /
                               std::log(static_cast<double>(b.n) / a.n));
      } else {
        curve.slopes.push_back(std::nullopt);
      }
    }
    // From the largest N down: the curve is flat from the first N of the final run of flat
    // (or error-free) intervals.
    for (std::size_t k = curve.slopes.size(); k-- > 0;) {
      const std::optional<double>& slope = curve.slopes[k];
      if (slope && *slope <= kFlatSlope) break;
      curve.flattens_from = curve.points[k].n;
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace abcirl
