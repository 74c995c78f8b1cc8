// Fig. 17: the randomised PIT histograms of the forecasts along each run (scores.csv, pit0 to
// pit19; docs/model.md 5, "Forecasts"). A calibrated forecast gives a flat histogram at 1.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <abcirl/abc/forecast_scores.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
namespace {

using namespace figure_layout;

// A method's PIT counts over every run of an experiment (all steps), in table order.
struct PitSeries {
  std::string method;
  std::array<long long, kPitBins> counts{};
  long long total = 0;
};

std::vector<PitSeries> pit_series(const ExperimentResults& experiment) {
  std::vector<PitSeries> series;
  std::map<std::string, std::size_t> index;
  for (const ScoreRecord& row : experiment.scores) {
    if (row.subset != "all" || row.pit.size() != static_cast<std::size_t>(kPitBins)) continue;
    if (!index.count(row.method)) {
      index[row.method] = series.size();
      series.push_back({row.method, {}, 0});
    }
    PitSeries& s = series[index.at(row.method)];
    for (int b = 0; b < kPitBins; ++b) {
      s.counts[static_cast<std::size_t>(b)] += row.pit[static_cast<std::size_t>(b)];
      s.total += row.pit[static_cast<std::size_t>(b)];
    }
  }
  series.erase(
      std::remove_if(series.begin(), series.end(), [](const PitSeries& s) { return s.total == 0; }),
      series.end());
  return series;
}

double density(const PitSeries& s, int bin) {
  return static_cast<double>(s.counts[static_cast<std::size_t>(bin)]) * kPitBins /
         static_cast<double>(s.total);
}

}  // namespace

std::optional<Figure> pit_figure(const ResultSet& results) {
  std::vector<std::pair<const ExperimentResults*, std::vector<PitSeries>>> panels;
  std::vector<std::string> methods;
  double top = 2.0;
  for (const ExperimentResults& experiment : results.experiments) {
    std::vector<PitSeries> series = pit_series(experiment);
    if (series.empty()) continue;
    for (const PitSeries& s : series) {
      if (std::find(methods.begin(), methods.end(), s.method) == methods.end()) {
        methods.push_back(s.method);
      }
      for (int b = 0; b < kPitBins; ++b) top = std::max(top, density(s, b));
    }
    panels.emplace_back(&experiment, std::move(series));
  }
  if (panels.empty()) return std::nullopt;
  Figure figure;
  figure.name = "fig17-pit";
  figure.title = "Fig. 17: PIT histograms of the forecasts along each run";
  Canvas canvas;
  canvas.width = 1200;
  canvas.height = 520;
  canvas.bottom = 150;
  const PanelGrid grid = canvas.grid(1, static_cast<int>(panels.size()));
  std::string script = header(figure.name, canvas);
  const double y_top = 1.05 * top;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const auto& [experiment, series] = panels[p];
    // kPanelReset clears every label: the figure's title is set after it, in the first panel.
    script += kPanelReset + std::string(p == 0 ? figure_title(figure.title) : "") +
              place_panel(grid.panel(0, static_cast<int>(p)));
    script += "set title " + gnuplot_quote(experiment_title(*experiment)) + "\n";
    script += "set xrange [0:1]\nset yrange [0:" + num(y_top) + "]\nset xlabel 'PIT'\n";
    script += p == 0 ? "set ylabel 'density (1: calibrated)'\n" : "unset ylabel\n";
    std::vector<std::string> plots = {"1 with lines dt 2 lc rgb '#555555' notitle"};
    for (std::size_t k = 0; k < series.size(); ++k) {
      const PitSeries& s = series[k];
      std::string data;
      for (int b = 0; b <= kPitBins; ++b) {
        // histeps-like steps: each bin's density held over its width.
        const int bin = std::min(b, kPitBins - 1);
        data += num(static_cast<double>(b) / kPitBins) + " " + num(density(s, bin)) + "\n";
      }
      const std::string file = "pit-" + std::to_string(p) + "-" + std::to_string(k) + ".dat";
      figure.data.push_back({file, data});
      plots.push_back(gnuplot_quote(file) + " using 1:2 with steps lw 1.3 lc rgb " +
                      gnuplot_quote(method_color(s.method)) + " notitle");
    }
    script += "plot " + join(plots, ", ") + "\n";
  }
  std::vector<std::string> keys;
  for (const std::string& method : methods) {
    keys.push_back("NaN with lines lw 2 lc rgb " + gnuplot_quote(method_color(method)) + " title " +
                   gnuplot_quote(method_alias(results, method)));
  }
  script += kPanelReset;
  script += place_panel(Box{0.02, 0.98, 0.0, 90.0 / canvas.height});
  script +=
      "unset border\nunset tics\nset xrange [0:1]\nset yrange [0:1]\nset key center center "
      "horizontal maxcols 7 samplen 2.5 width 1\nplot " +
      join(keys, ", ") + "\nunset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 17. Randomised probability integral transform (docs/model.md 5) of every "
      "method's and baseline's forecast of each step along the run (scores.csv, all steps of "
      "every run, 20 bins), one panel per experiment, one y range for all. A calibrated "
      "forecast is flat at 1 (dashed); a U shape is over-confidence, a hump in the middle "
      "under-confidence, a slope a bias to one side.";
  return figure;
}

}  // namespace abcirl::report
