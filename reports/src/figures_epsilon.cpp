// Figs. 6-7: the posterior predictive over epsilon.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include <abcirl/analysis/pooled_distributions.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace figure_layout;

// ---- Figures 6-7 -------------------------------------------------------------------------

namespace {

// Fig. 6 sums the whole-degree distribution into bins this wide: single degrees alternate
// between empty and full bins (a heading is a whole degree), which drew as a comb.
constexpr int kEpsilonBinDegrees = 5;

// The mean probability per degree over each bin (the last bin holds 180 alone, so a sum would
// drop there).
std::vector<double> binned_epsilon(const std::vector<double>& pooled) {
  std::vector<double> bins((pooled.size() + kEpsilonBinDegrees - 1) / kEpsilonBinDegrees, 0.0);
  std::vector<int> degrees(bins.size(), 0);
  for (std::size_t eps = 0; eps < pooled.size(); ++eps) {
    bins[eps / kEpsilonBinDegrees] += pooled[eps];
    ++degrees[eps / kEpsilonBinDegrees];
  }
  for (std::size_t b = 0; b < bins.size(); ++b) bins[b] /= degrees[b];
  return bins;
}

}  // namespace

Figure epsilon_log_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig06-epsilon-log";
  figure.title = "Fig. 6: posterior predictive over epsilon (log scale)";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
  // One floor for every panel: the decade below the smallest bin anywhere, but not below
  // kEpsilonFloor (the likelihood posterior reaches 1e-300); bins below it are gaps, not drops.
  double smallest = 1.0;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : results.ais) {
      for (const std::string& method : methods) {
        for (const double p :
             binned_epsilon(pooled_epsilon(epsilon_rows(experiment, ai, method, "all")))) {
          if (p > 0.0) smallest = std::min(smallest, p);
        }
      }
    }
  }
  const double floor = std::pow(10.0, std::floor(std::log10(std::max(smallest, kEpsilonFloor))));
  facets.draw_panels(
      "Fig. 6  Posterior predictive distribution over epsilon, all steps", "epsilon (degrees)",
      "probability per degree", [&](std::size_t r, std::size_t c) {
        facets.script += "set logscale y\nset format y '1e%L'\nset xtics 30\n";
        std::vector<std::string> plots;
        for (const std::string& method : methods) {
          const std::vector<double> bins = binned_epsilon(
              pooled_epsilon(epsilon_rows(results.experiments[r], results.ais[c], method, "all")));
          if (bins.empty()) continue;
          std::string data;
          for (std::size_t b = 0; b < bins.size(); ++b) {
            // The bin's middle degree (the last bin holds 180 alone).
            const double first = kEpsilonBinDegrees * static_cast<double>(b);
            const double centre = 0.5 * (first + std::min(first + kEpsilonBinDegrees - 1, 180.0));
            data += num(centre) + " " + (bins[b] >= floor ? num(bins[b]) : "NaN") + "\n";
          }
          plots.push_back(add_data_file(figure, "eps", file_index, data) + " using 1:2 notitle " +
                          style_of(SeriesStyle::kLines, method));
        }
        facets.plot(plots, "set xrange [0:180]\nset yrange [" + num(floor) + ":1]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 6. The posterior predictive distribution over epsilon, the angle between the "
      "observed step and the step a posterior draw predicts (epsilon.csv, docs/model.md 5), "
      "averaged "
      "over every step of every run (runs weighted by their steps), as the mean probability per "
      "degree over " +
      std::to_string(kEpsilonBinDegrees) +
      "-degree bins (plotted at their middle degree; Fig. 7 shows the first degrees); log scale "
      "with one floor for every panel, the decade below the smallest bin but not below 1e-12 "
      "(the likelihood posterior's tails reach 1e-300): bins below it are gaps.";
  return figure;
}

Figure epsilon_bins_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig07-epsilon-first-bins";
  figure.title = "Fig. 7: probability of the first five 2-degree bins of epsilon";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 180, static_cast<int>(methods.size()));
  const double slot = 0.8 / static_cast<double>(std::max<std::size_t>(methods.size(), 1));
  int file_index = 0;
  facets.draw_panels(
      "Fig. 7  Probability of epsilon in the first five 2-degree bins, all steps",
      "epsilon (degrees)", "probability", [&](std::size_t r, std::size_t c) {
        facets.script += "set xtics ('0-1' 0, '2-3' 1, '4-5' 2, '6-7' 3, '8-9' 4) scale 0\n";
        std::vector<std::string> plots;
        for (std::size_t m = 0; m < methods.size(); ++m) {
          const std::vector<double> pooled = pooled_epsilon(
              epsilon_rows(results.experiments[r], results.ais[c], methods[m], "all"));
          if (pooled.size() < 10) continue;
          std::string data;
          for (int bin = 0; bin < 5; ++bin) {
            const double p = pooled[2 * bin] + pooled[2 * bin + 1];
            data += num(bin - 0.4 + (static_cast<double>(m) + 0.5) * slot) + " " + num(p) + " " +
                    num(slot * 0.9) + "\n";
          }
          plots.push_back(add_data_file(figure, "bins", file_index, data) +
                          " using 1:2:3 notitle " + style_of(SeriesStyle::kBoxes, methods[m]));
        }
        facets.plot(plots, "set xrange [-0.5:4.5]\nset yrange [0:*]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kBoxes);
  figure.caption =
      "Fig. 7. The same distributions as Fig. 6, summed over 2-degree bins starting at zero "
      "(0-1, 2-3, ..., 8-9 degrees; linear scale).";
  return figure;
}

}  // namespace abcirl::report
