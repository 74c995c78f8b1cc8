// The kernel-bandwidth study (configs sweep1-3.json): the grid scheme with each kernel at five
// widths, scored out of sample, per experiment.
#include <algorithm>
#include <cmath>
#include <map>

#include <abcirl/analysis/bandwidth_sweep.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
namespace {

const std::vector<std::string> kFamilies = {"exponential", "gaussian", "gaussian-variance"};

std::string num(double value) {
  return std::isfinite(value) ? format_significant(value, 8) : std::string("NaN");
}

}  // namespace

std::optional<Figure> bandwidth_figure(const ResultSet& results) {
  if (results.sweeps.empty()) return std::nullopt;
  Figure figure;
  figure.name = "fig10-bandwidth";
  figure.title = "Fig. 10: out-of-sample log score against kernel bandwidth";
  const int columns = static_cast<int>(results.sweeps.size());
  const int width = 330 * columns + 90;
  const int height = 400;
  const PanelGrid grid(1, columns, {0.08, 0.98, 0.30, 0.86}, 0.06, 0.0);
  std::string script = svg_terminal(width, height) + "set output '" + figure.name + ".svg'\n";
  script +=
      "set multiplot\nset label 1 'Fig. 10  Out-of-sample log score against kernel "
      "bandwidth (grid scheme, all steps; median and interquartile range over runs)' at "
      "screen 0.5, screen 0.96 center\n";
  // One y range for every panel, so panels compare.
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<std::string>> panels;
  for (const ExperimentResults& sweep : results.sweeps) {
    const std::vector<const ExperimentResults*> one = {&sweep};
    std::vector<std::string> plots;
    const auto families = sweep_methods(sweep);
    for (std::size_t f = 0; f < kFamilies.size(); ++f) {
      const auto found = families.find(kFamilies[f]);
      if (found == families.end()) continue;
      std::string data;
      for (const auto& [bandwidth, method] : found->second) {
        const auto summary = summarize(metric_values(one, 0, method, "all", Metric::kLogScore));
        if (!summary) continue;
        low = std::min(low, summary->lower_quartile);
        high = std::max(high, summary->upper_quartile);
        data += num(bandwidth) + " " + num(summary->median) + " " + num(summary->lower_quartile) +
                " " + num(summary->upper_quartile) + "\n";
      }
      const std::string file = figure.name + "-" + sweep.name + "-" + kFamilies[f] + ".dat";
      figure.data.push_back({file, data});
      plots.push_back("'" + file + "' using 1:2:3:4 with yerrorlines lw 1.5 pt 7 ps 0.6 lc rgb '" +
                      method_color(f) + "' notitle");
    }
    // The uniform prior: a horizontal reference line.
    const auto uniform =
        summarize(metric_values(one, 0, kUniformBaseline, "all", Metric::kLogScore));
    if (uniform) {
      low = std::min(low, uniform->median);
      high = std::max(high, uniform->median);
      plots.push_back(num(uniform->median) + " with lines dt 2 lc rgb '#555555' notitle");
    }
    panels.push_back(plots);
  }
  if (!std::isfinite(low)) low = -6.0, high = 0.0;
  const double pad = 0.05 * std::max(high - low, 1e-3);
  for (int c = 0; c < columns; ++c) {
    const ExperimentResults& sweep = results.sweeps[static_cast<std::size_t>(c)];
    script += place_panel(grid.panel(0, c));
    script += "set logscale x 2\nset xrange [0.07:14]\nset xtics (0.1, 0.25, 0.5, 1, 2, 4, 10)\n";
    script += "set yrange [" + num(low - pad) + ":" + num(high + pad) + "]\n";
    script += "set title " + gnuplot_quote(sweep.sweep_of.empty() ? sweep.name : sweep.sweep_of) +
              "\nset xlabel 'bandwidth relative to the study''s kernel'\n";
    script += c == 0 ? "set ylabel 'log score (nats a step)'\n" : "unset ylabel\n";
    script += "set grid\nplot " + join(panels[static_cast<std::size_t>(c)], ", \\\n  ") + "\n";
  }
  // The legend below the panels, drawn as labelled samples off every axis.
  script += "unset title\nunset xlabel\nunset ylabel\nunset logscale\nunset grid\n";
  script +=
      "set lmargin at screen 0.08\nset rmargin at screen 0.98\n"
      "set bmargin at screen 0.02\nset tmargin at screen 0.12\n";
  script += "set xrange [0:1]\nset yrange [0:1]\nunset border\nunset xtics\nunset ytics\n";
  script += "set key horizontal center center\n";
  std::vector<std::string> keys;
  const std::vector<std::string> labels = {"exponential (bandwidth 10 / gamma)",
                                           "gaussian (literal, bandwidth c)",
                                           "gaussian-variance (bandwidth c)"};
  for (std::size_t f = 0; f < kFamilies.size(); ++f) {
    keys.push_back("NaN with linespoints lw 1.5 pt 7 lc rgb '" + method_color(f) + "' title " +
                   gnuplot_quote(labels[f]));
  }
  keys.push_back("NaN with lines dt 2 lc rgb '#555555' title 'uniform prior'");
  script += "plot " + join(keys, ", ") + "\nunset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 10. The out-of-sample log score (scores.csv, all steps) of the grid scheme with "
      "each kernel at five widths (configs sweep1-3.json), against the width relative to the "
      "study's kernel: 10 / gamma for the exponential kernel (gamma = 100 ... 1), the "
      "multiple c of s for the Gaussian kernels; points are medians over runs, bars the "
      "interquartile range, the dashed line the uniform prior's median; one y range for all "
      "panels.";
  return figure;
}

std::string bandwidth_section(const ResultSet& results, const std::vector<Figure>& figures) {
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
            {family, format_significant(bandwidth, 3), code_span(method_alias(method)),
             std::to_string(scores.size()), format_summary(summarize(scores), 3), versus,
             format_summary(summarize(metric_values(one, 0, method, "all", Metric::kCrps)), 2),
             format_summary(
                 summarize(metric_values(one, 0, method, "all", Metric::kHeldOutLogScore)), 3)});
      }
    }
    text += "### " + (sweep.sweep_of.empty() ? sweep.name : sweep.sweep_of) + " (" + sweep.name +
            ", " + std::to_string(sweep.runs.size()) + " runs)\n\n" + table.render() + "\n";
  }
  if (const Figure* figure = find_figure(figures, "fig10-bandwidth")) {
    text += "![" + figure->title + "](figures/" + figure->name + ".svg)\n\n*" + figure->caption +
            "*\n\n";
  }
  return text;
}

}  // namespace abcirl::report
