// The kernel-bandwidth study (configs sweep1-3.json): the grid scheme with each kernel at five
// widths, scored out of sample, per experiment.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include <abcirl/analysis/bandwidth_sweep.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using section_helpers::to_appendix;
namespace {

const std::vector<std::string> kFamilies = {"exponential", "gaussian", "gaussian-variance"};

// A kernel family's colour: that of the grid scheme with the kernel at the study's width.
std::string family_color(const std::string& family) {
  return method_color("grid/" + family + (family == "exponential" ? ":gamma=10" : ""));
}

std::string num(double value) {
  return std::isfinite(value) ? format_significant(value, 8) : std::string("NaN");
}

// The plot elements of every panel of Fig. 10 (a row per sweep; the exponential kernel, then
// the Gaussian ones): each point the median paired difference of the log score to the uniform
// prior, with its 95% interval; `low` and `high` widened to every interval.
std::vector<std::array<std::vector<std::string>, 2>> paired_panels(const ResultSet& results,
                                                                   Figure& figure, double& low,
                                                                   double& high) {
  std::vector<std::array<std::vector<std::string>, 2>> panels;
  for (const ExperimentResults& sweep : results.sweeps) {
    const std::vector<const ExperimentResults*> one = {&sweep};
    std::array<std::vector<std::string>, 2> plots;
    const auto families = sweep_methods(sweep);
    for (std::size_t f = 0; f < kFamilies.size(); ++f) {
      const auto found = families.find(kFamilies[f]);
      if (found == families.end()) continue;
      const bool exponential = kFamilies[f] == "exponential";
      std::string data;
      for (const auto& [bandwidth, method] : found->second) {
        const auto d = compare_methods(one, 0, method, kUniformBaseline, "all", Metric::kLogScore);
        if (!d) continue;
        low = std::min(low, d->low);
        high = std::max(high, d->high);
        // The exponential kernel's own parameter: gamma = 10 / (relative width).
        const double x = exponential ? 10.0 / bandwidth : bandwidth;
        data += num(x) + " " + num(d->median_difference) + " " + num(d->low) + " " + num(d->high) +
                "\n";
      }
      const std::string file = figure.name + "-" + sweep.name + "-" + kFamilies[f] + ".dat";
      figure.data.push_back({file, data});
      plots[exponential ? 0 : 1].push_back(
          "'" + file + "' using 1:2:3:4 with yerrorlines lw 1.5 pt 7 ps 0.6 lc rgb '" +
          family_color(kFamilies[f]) + "' notitle");
    }
    panels.push_back(plots);
  }
  return panels;
}

}  // namespace

std::optional<Figure> bandwidth_figure(const ResultSet& results) {
  if (results.sweeps.empty()) return std::nullopt;
  Figure figure;
  figure.name = "fig10-bandwidth";
  figure.title = "Fig. 10: out-of-sample log score against kernel bandwidth";
  // Rows: the experiments; columns: the exponential kernel against its gamma, and the two
  // Gaussian kernels against their multiple c of s (a different unit, so its own axis).
  const int rows = static_cast<int>(results.sweeps.size());
  const int width = 1000;
  const int height = 90 + 220 * rows + 45 * (rows - 1) + 70;
  const double bottom = 100.0 / height;
  const PanelGrid grid(rows, 2, {0.08, 0.98, bottom, 1.0 - 60.0 / height}, 0.07, 45.0 / height);
  std::string script = svg_terminal(width, height) + "set output '" + figure.name + ".svg'\n";
  script +=
      "set multiplot\nset label 1 'Fig. 10  Out-of-sample log score against kernel "
      "bandwidth, paired with the uniform prior on the same runs' at screen 0.5, screen " +
      num(1.0 - 25.0 / height) + " center\n";
  double low = 0.0;
  double high = 0.0;
  const std::vector<std::array<std::vector<std::string>, 2>> panels =
      paired_panels(results, figure, low, high);
  const double pad = 0.05 * std::max(high - low, 1e-3);
  for (int r = 0; r < rows; ++r) {
    const ExperimentResults& sweep = results.sweeps[static_cast<std::size_t>(r)];
    for (int c = 0; c < 2; ++c) {
      // The figure's title with the first panel only; x tick labels under the bottom row only
      // (a column shares its x axis).
      script += std::string(r == 0 && c == 0 ? "" : "unset label 1\n") + "unset arrow\n" +
                place_panel(grid.panel(r, c));
      script += r == rows - 1 ? "set format x '% h'\n" : "set format x ''\n";
      script += c == 0
                    ? "set logscale x 10\nset xrange [0.7:140]\nset xtics (1, 3, 10, 30, 100)\n"
                    : "set logscale x 2\nset xrange [0.18:5.5]\nset xtics (0.25, 0.5, 1, 2, 4)\n";
      script += "set yrange [" + num(low - pad) + ":" + num(high + pad) + "]\n";
      script +=
          "set arrow 5 from graph 0, first 0 to graph 1, first 0 nohead dt 2 lc rgb "
          "'#555555' back\n";
      script += "set title " +
                gnuplot_quote((sweep.sweep_of.empty() ? sweep.name : sweep.sweep_of) +
                              (c == 0 ? ": exponential kernel" : ": Gaussian kernels")) +
                "\n";
      script += r == rows - 1 ? (c == 0 ? "set xlabel 'gamma (the study: 10)'\n"
                                        : "set xlabel 'c, multiple of s (the study: 1)'\n")
                              : "unset xlabel\n";
      script +=
          c == 0 ? "set ylabel 'log score - uniform prior''s (nats a step)'\n" : "unset ylabel\n";
      const auto& plots = panels[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      script += "set grid\nplot " +
                (plots.empty() ? std::string("NaN notitle") : join(plots, ", \\\n  ")) + "\n";
    }
  }
  // The legend inside the canvas, below the panels, drawn as labelled samples off every axis.
  script += "unset title\nunset xlabel\nunset ylabel\nunset logscale\nunset grid\nunset arrow\n";
  script += place_panel({0.05, 0.95, 0.0, 45.0 / height});
  script += "set xrange [0:1]\nset yrange [0:1]\nunset border\nunset xtics\nunset ytics\n";
  script += "set key horizontal center center\n";
  std::vector<std::string> keys;
  const std::vector<std::string> labels = {"exponential, exp(-gamma d)",
                                           "gaussian (literal), exp(-d^2 / (c s))",
                                           "gaussian-variance, exp(-d^2 / (2 (c s)^2))"};
  for (std::size_t f = 0; f < kFamilies.size(); ++f) {
    keys.push_back("NaN with linespoints lw 1.5 pt 7 lc rgb '" + family_color(kFamilies[f]) +
                   "' title " + gnuplot_quote(labels[f]));
  }
  script += "plot " + join(keys, ", ") + "\nunset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 10. The out-of-sample log score (scores.csv, all steps) of the grid scheme with "
      "each kernel at five widths (configs sweep1-3.json), as the median over runs of its "
      "paired difference to the uniform prior's score on the same run, with its bootstrap "
      "95% interval (as the `vs U` column); above the dashed zero line a kernel forecasts "
      "better than no information. Left, the exponential kernel against its gamma; right, "
      "the Gaussian kernels against the multiple c of the step's spread s (the study's kernels "
      "at gamma = 10 and c = 1); rows are experiments, one y range for all panels.";
  return figure;
}

namespace {

// The method of `sweep` with the highest median of `metric` over its runs, with that median.
std::optional<std::pair<std::string, double>> best_of(const ExperimentResults& sweep,
                                                      Metric metric) {
  const std::vector<const ExperimentResults*> one = {&sweep};
  std::optional<std::pair<std::string, double>> best;
  for (const auto& [family, list] : sweep_methods(sweep)) {
    for (const auto& [bandwidth, method] : list) {
      const std::vector<double> values = metric_values(one, 0, method, "all", metric);
      if (values.empty()) continue;
      const double m = median(values);
      if (!best || m > best->second) best = std::make_pair(method, m);
    }
  }
  return best;
}

// Two sentences: the best kernel and width per experiment along each run and held out.
std::string bandwidth_finding(const ResultSet& results) {
  std::string text;
  for (const auto& [metric, words] :
       {std::pair{Metric::kLogScore, "Along each run the highest median log score is "},
        std::pair{Metric::kHeldOutLogScore, "Held out it is "}}) {
    std::vector<std::string> parts;
    for (const ExperimentResults& sweep : results.sweeps) {
      if (const auto best = best_of(sweep, metric)) {
        parts.push_back(code_span(best->first) + "'s in " +
                        (sweep.sweep_of.empty() ? sweep.name : sweep.sweep_of) + " (" +
                        format_fixed(best->second, 3) + ")");
      }
    }
    if (!parts.empty()) text += words + join(parts, "; ") + ". ";
  }
  if (!text.empty()) text.back() = '\n';
  return text.empty() ? text : text + "\n";
}

}  // namespace

std::string bandwidth_section(const ResultSet& results, const std::vector<Figure>& figures,
                              std::string& appendix) {
  std::string text = "## 9. Kernel bandwidth\n\n";
  if (results.sweeps.empty()) {
    return text + "No bandwidth study (configs with `sweep_of`) is in these results.\n\n";
  }
  text +=
      "The grid scheme with the exponential kernel at gamma in {1, 3, 10, 30, 100} and the two "
      "Gaussian kernels at bandwidth multiples c in {0.25, 0.5, 1, 2, 4} "
      "(`gaussian:bandwidth=c`: exp(-d^2 / (c s)); `gaussian-variance:bandwidth=c`: "
      "exp(-d^2 / (2 (c s)^2))), run as separate batches (configs sweep1-3.json) on the "
      "obstacle sets listed in the header, so the study's three experiments stay as they are. "
      "They share one field evaluation per run: the whole study costs one evidence pass and "
      "15 grid schemes per run (evaluations in section 7, seconds in the regenerated `COSTS.md`). "
      "Scores as in "
      "the out-of-sample section; `vs U` is the median paired difference of the log score to the "
      "uniform "
      "prior with its bootstrap 95% interval.\n\n";
  if (const Figure* figure = find_figure(figures, "fig10-bandwidth")) {
    text = "## 9. Kernel bandwidth\n\n![" + figure->title + "](figures/" + figure->name +
           ".svg)\n\n*" + figure->caption + "*\n\n" + bandwidth_finding(results) +
           text.substr(std::string("## 9. Kernel bandwidth\n\n").size());
  }
  std::string tables;
  std::vector<std::string> legend;
  for (const ExperimentResults& sweep : results.sweeps) {
    const std::vector<const ExperimentResults*> one = {&sweep};
    MarkdownTable table({{"kernel"},
                         {"bandwidth", Align::kRight},
                         {"method"},
                         {"runs", Align::kRight},
                         {"log score", Align::kRight},
                         {"vs U", Align::kRight},
                         {"CRPS", Align::kRight},
                         {"held-out log score", Align::kRight}});
    for (const auto& [family, list] : sweep_methods(sweep)) {
      for (const auto& [bandwidth, method] : list) {
        const std::vector<double> scores = metric_values(one, 0, method, "all", Metric::kLogScore);
        std::string versus = "n/a";
        if (const auto d =
                compare_methods(one, 0, method, kUniformBaseline, "all", Metric::kLogScore)) {
          versus = format_difference(*d, 4);
        }
        table.add_row(
            {family, format_significant(bandwidth, 3), code_span(method_alias(results, method)),
             std::to_string(scores.size()), format_summary(summarize(scores), 3), versus,
             format_summary(summarize(metric_values(one, 0, method, "all", Metric::kCrps)), 2),
             format_summary(
                 summarize(metric_values(one, 0, method, "all", Metric::kHeldOutLogScore)), 3)});
      }
    }
    tables += "### " + (sweep.sweep_of.empty() ? sweep.name : sweep.sweep_of) + " (" + sweep.name +
              ", " + std::to_string(sweep.runs.size()) + " runs)\n\n" + table.render() + "\n";
    for (const auto& [family, list] : sweep_methods(sweep)) {
      for (const auto& entry : list) legend.push_back(entry.second);
    }
  }
  std::sort(legend.begin(), legend.end());
  legend.erase(std::unique(legend.begin(), legend.end()), legend.end());
  text += to_appendix(appendix, "Kernel bandwidth per experiment",
                      "Aliases: " + method_legend(results, legend) + ".\n\n" + tables,
                      "The scores of every kernel and width per experiment");
  return text;
}

}  // namespace abcirl::report
