// Every figure of the report in order (each family in its own file).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/behaviour_sections.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {

std::vector<Figure> build_figures(const ResultSet& results) {
  std::vector<Figure> figures;
  figures.push_back(field_figure());
  if (std::optional<Figure> figure = posterior_figure(results)) figures.push_back(*figure);
  figures.push_back(r2_figure(results, kMainPredictor, false, "fig03-r2"));
  figures.push_back(r2_figure(results, "map", false, "fig03-r2-map"));
  figures.push_back(r2_figure(results, "one-step-ahead", false, "fig03-r2-one-step-ahead"));
  figures.push_back(r2_figure(results, kMainPredictor, true, "fig04-r2-positive"));
  figures.push_back(share_figure(results));
  figures.push_back(epsilon_log_figure(results));
  figures.push_back(epsilon_bins_figure(results));
  figures.push_back(entropy_histogram_figure(results));
  if (std::optional<Figure> figure = entropy_series_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = calibration_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = calibration_coverage_figure(results)) {
    figures.push_back(*figure);
  }
  if (std::optional<Figure> figure = bandwidth_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = pit_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = headline_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = closed_loop_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = identifiability_figure(results)) figures.push_back(*figure);
  if (std::optional<Figure> figure = run_length_figure(results)) figures.push_back(*figure);
  return figures;
}

const Figure* find_figure(const std::vector<Figure>& figures, const std::string& name) {
  for (const Figure& figure : figures) {
    if (figure.name == name) return &figure;
  }
  return nullptr;
}

}  // namespace abcirl::report
