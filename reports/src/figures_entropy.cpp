// Figs. 8-9: posterior entropy.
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

// ---- Figures 8-9 -------------------------------------------------------------------------

Figure entropy_histogram_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig08-entropy-histograms";
  figure.title = "Fig. 8: histograms of posterior entropy";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
  // One x range for every panel: from the half bit below the lowest bin that holds 1% of some
  // method's steps in any panel, where the mass is.
  std::size_t lowest_bin = 71;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : results.ais) {
      for (const std::string& method : methods) {
        const std::vector<double> histogram =
            pooled_entropy_histogram(entropy_rows(experiment, ai, method, "all"));
        for (std::size_t k = 0; k < histogram.size(); ++k) {
          if (histogram[k] >= kEntropyZoomShare) {
            lowest_bin = std::min(lowest_bin, k);
            break;
          }
        }
      }
    }
  }
  const double from = std::min(6.5, 0.5 * std::floor(0.2 * static_cast<double>(lowest_bin)));
  facets.draw_panels(
      "Fig. 8  Entropy of every posterior (0.1-bit bins), all steps", "entropy (bits)",
      "share of steps", [&](std::size_t r, std::size_t c) {
        facets.script += "set logscale y\nset format y '1e%L'\nset xtics 1\n";
        facets.script += "set arrow 12 from first " + num(kMaxEntropyBits) + ", graph 0 to first " +
                         num(kMaxEntropyBits) + ", graph 1 nohead dt 2 lc rgb '#999999' back\n";
        std::vector<std::string> plots;
        for (const std::string& method : methods) {
          const std::vector<double> histogram = pooled_entropy_histogram(
              entropy_rows(results.experiments[r], results.ais[c], method, "all"));
          if (histogram.empty()) continue;
          std::string data;
          for (std::size_t k = 0; k < histogram.size(); ++k) {
            data += num(0.1 * static_cast<double>(k) + 0.05) + " " +
                    (histogram[k] >= 1e-4 ? num(histogram[k]) : "NaN") + "\n";
          }
          plots.push_back(add_data_file(figure, "entropy", file_index, data) +
                          " using 1:2 notitle with histeps lw 1.1 lc rgb " +
                          gnuplot_quote(method_color(method)));
        }
        facets.plot(plots, "set xrange [" + num(from) + ":7.3]\nset xtics " +
                               (from >= 5.0 ? "0.5" : "1") + "\nset yrange [1e-4:1]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 8. Histograms of the posterior entropy of every step (entropy.csv, h0..h71, "
      "0.1-bit bins) pooled over the runs, as a share of the steps on a log scale; the dashed "
      "line marks the maximum log2 140 = 7.129 bits of a uniform posterior. Every panel starts "
      "at the same entropy, the half bit below the lowest bin that holds 1% of some method's "
      "steps in any panel, where the mass is; shares below 1e-4 are off the chart.";
  return figure;
}

int entropy_series_block(int steps) { return std::max(20, (steps + 99) / 100); }

namespace {

// The number of steps of the longest step series of any experiment; 0 without one.
int longest_series(const ResultSet& results) {
  int longest = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const StepSeries& series : experiment.step_series) {
      longest = std::max(longest, static_cast<int>(series.steps.size()));
    }
  }
  return longest;
}

// About four labelled ticks over `longest` steps, at a round step.
int round_tick_step(int longest) {
  int tick_step = 1;
  for (const int step : {1, 2, 5, 10, 20, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10000}) {
    tick_step = step;
    if (longest / step <= 4) break;
  }
  return tick_step;
}

// Every step averaged over the same fixed blocks of `block` steps, whoever decided: one
// resolution for the whole line (the grey bands say who was in control). Lines "t entropy".
std::string block_means(const std::vector<StepEntropy>& steps, int block) {
  std::string data;
  for (std::size_t start = 0; start < steps.size();) {
    const std::size_t end = std::min(steps.size(), start + static_cast<std::size_t>(block));
    double sum = 0.0;
    for (std::size_t k = start; k < end; ++k) sum += steps[k].entropy;
    const double t = 0.5 * (steps[start].t + steps[end - 1].t);
    data += num(t) + " " + num(sum / static_cast<double>(end - start)) + "\n";
    start = end;
  }
  return data;
}

// Grey bands where the secondary controller decides (the same for every method); a comment
// line when it never does.
std::string secondary_shading(const std::vector<StepEntropy>& steps) {
  std::string shading;
  int object = 100;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!steps[k].secondary || (k > 0 && steps[k - 1].secondary)) continue;
    std::size_t end = k;
    while (end + 1 < steps.size() && steps[end + 1].secondary) ++end;
    shading += "set object " + std::to_string(object++) + " rect from first " +
               num(steps[k].t - 0.5) + ", graph 0 to first " + num(steps[end].t + 0.5) +
               ", graph 1 fc rgb '#cccccc' fs solid 0.7 noborder behind\n";
  }
  return shading.empty() ? "# no secondary steps\n" : shading;
}

}  // namespace

std::optional<Figure> entropy_series_figure(const ResultSet& results) {
  const int longest = longest_series(results);
  if (longest == 0) return std::nullopt;
  const int block = entropy_series_block(longest);
  const int tick_step = round_tick_step(longest);
  Figure figure;
  figure.name = "fig09-entropy-series";
  figure.title = "Fig. 9: entropy time series of the first run";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 180, static_cast<int>(methods.size()));
  int file_index = 0;
  facets.draw_panels(
      "Fig. 9  Posterior entropy along the first run of each AI", "step t", "entropy (bits)",
      [&](std::size_t r, std::size_t c) {
        const ExperimentResults& experiment = results.experiments[r];
        long long set = 0;
        for (const StepSeries& series : experiment.step_series) {
          if (series.ai == results.ais[c]) set = series.set;
        }
        if (set != 0) {
          facets.script += "set title " +
                           gnuplot_quote(experiment.name + ", " + ai_label(results.ais[c]) +
                                         ", set " + std::to_string(set)) +
                           " offset 0,-0.4\n";
        }
        std::vector<std::string> plots;
        std::string shading;
        for (const std::string& method : methods) {
          const auto series = std::find_if(
              experiment.step_series.begin(), experiment.step_series.end(),
              [&](const StepSeries& s) { return s.ai == results.ais[c] && s.method == method; });
          if (series == experiment.step_series.end() || series->steps.empty()) continue;
          if (shading.empty()) shading = secondary_shading(series->steps);
          plots.push_back(
              add_data_file(figure, "series", file_index, block_means(series->steps, block)) +
              " using 1:2 notitle " + style_of(SeriesStyle::kLines, method));
        }
        facets.plot(plots, shading +
                               "set yrange [0:7.4]\nset xrange [0:" + std::to_string(longest) +
                               "]\nset xtics " + std::to_string(tick_step) + "\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 9. Posterior entropy at every step of the first run (obstacle set) of "
      "each AI (runs/<run>/steps/<method>.csv, column entropy); every line is the mean over "
      "consecutive blocks of " +
      std::to_string(block) +
      " steps, whichever controller made them, and grey bands mark the secondary controller's "
      "steps. The maximum is 7.129 bits.";
  return figure;
}

}  // namespace abcirl::report
