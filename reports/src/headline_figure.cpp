// The summary's figure: what each method's forecasts gain over the uniform heading
// distribution, along each run and held out (docs/model.md 5, "Forecasts").

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <abcirl/analysis/method_comparison.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
namespace {

using namespace figure_layout;

// gnuplot's "lc rgb variable" takes the colour as the integer 0xRRGGBB.
std::string colour_number(const std::string& hex) {
  unsigned value = 0;
  std::sscanf(hex.c_str() + 1, "%x", &value);
  return std::to_string(value);
}

}  // namespace

std::optional<Figure> headline_figure(const ResultSet& results) {
  std::vector<const ExperimentResults*> all;
  for (const ExperimentResults& experiment : results.experiments) all.push_back(&experiment);
  // The summary table's methods and baselines, less the reference itself.
  std::vector<std::string> methods = glance_methods(results);
  std::erase(methods, std::string(kUniformBaseline));
  // Row k from the top: the method's paired difference (median and 95% cluster-bootstrap
  // interval) along each run just above the row's line, held out just below.
  std::string sequential, held_out;
  double low = 0.0, high = 0.0;
  std::string ytics;
  int rows = 0;
  for (const std::string& method : methods) {
    const auto along = compare_methods(all, 0, method, kUniformBaseline, "all", Metric::kLogScore);
    const auto apart =
        compare_methods(all, 0, method, kUniformBaseline, "all", Metric::kHeldOutLogScore);
    if (!along && !apart) continue;
    ++rows;
    const double y = -static_cast<double>(rows);
    const std::string colour = colour_number(method_color(method));
    for (const auto& [d, offset, data] :
         {std::tuple{along, 0.15, &sequential}, std::tuple{apart, -0.15, &held_out}}) {
      if (!d) continue;
      *data += num(d->median_difference) + " " + num(y + offset) + " " + num(d->low) + " " +
               num(d->high) + " " + colour + "\n";
      low = std::min(low, d->low);
      high = std::max(high, d->high);
    }
    ytics += std::string(ytics.empty() ? "" : ", ") + gnuplot_quote(method_alias(results, method)) +
             " " + num(y);
  }
  if (rows == 0) return std::nullopt;
  Figure figure;
  figure.name = "fig00-summary";
  figure.title = "Summary figure: what each method's forecasts gain over the uniform heading";
  Canvas canvas;
  canvas.width = 900;
  canvas.left = 110;
  canvas.bottom = 70;
  canvas.height = canvas.top + canvas.bottom + 26 * rows + 20;
  const double pad = 0.05 * (high - low);
  // kPanelReset clears every label, the figure's title among them: the title comes after it.
  std::string script = header(figure.name, canvas) + kPanelReset + figure_title(figure.title);
  script += place_panel(canvas.grid(1, 1).panel(0, 0));
  script += "set xrange [" + num(low - pad) + ":" + num(high + pad) + "]\nset yrange [" +
            num(-rows - 0.6) + ":-0.4]\nset ytics (" + ytics + ") scale 0\n";
  script += "set xlabel 'log score gain over U (nats a step), median and 95% interval'\n";
  script += "set key top right box opaque\n";
  figure.data.push_back({"sequential.dat", sequential});
  figure.data.push_back({"held-out.dat", held_out});
  script +=
      "set arrow 10 from first 0, graph 0 to first 0, graph 1 nohead dt 2 lc rgb '#999999' "
      "back\n";
  script +=
      "plot 'sequential.dat' using 1:2:3:4:5 with xerrorbars pt 7 ps 1.1 lc rgb variable "
      "notitle, 'held-out.dat' using 1:2:3:4:5 with xerrorbars pt 6 ps 1.1 lc rgb "
      "variable notitle, NaN with points pt 7 lc rgb '#000000' title 'along each run', "
      "NaN with points pt 6 lc rgb '#666666' title 'held out'\n";
  script += "unset multiplot\n";
  figure.script = script;
  figure.caption =
      "Summary figure. For every method and baseline (rows, by the aliases of the tables), the "
      "median "
      "paired difference of its log score to the uniform heading distribution `U` over all "
      "steps of every experiment's runs, with its 95% cluster-bootstrap interval over obstacle "
      "sets: filled, forecasting along each run (scores.csv); open, fitted on other obstacle "
      "sets (held_out.csv). Right of the dashed line at 0 is better than `U`.";
  return figure;
}

}  // namespace abcirl::report
