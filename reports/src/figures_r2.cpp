// Figs. 3-5: R-squared per run, and against the share of primary control.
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
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace figure_layout;

// ---- Figures 3-4 -------------------------------------------------------------------------

namespace {

// R-squared has no lower bound (one run of 50 identical steps gives -1e24), so panels show
// [max(lowest, kR2Floor), 1] and draw values below the floor at the floor.
constexpr double kR2Floor = -5.0;

struct YRange {
  double low = 0.0;
  double high = 1.0;
  std::string command() const { return "set yrange [" + num(low) + ":" + num(high) + "]\n"; }
  std::string references() const {
    std::string text;
    if (low < 0.0 && high > 0.0) text += reference_line(0.0, 10);
    if (low < 0.5 && high > 0.5) text += reference_line(0.5, 11);
    return text;
  }
};

YRange r2_range(const std::vector<double>& values, bool positive_only) {
  if (positive_only || values.empty()) return {0.0, 1.0};
  double low = std::max(*std::min_element(values.begin(), values.end()), kR2Floor);
  const double high = std::max(*std::max_element(values.begin(), values.end()), low + 1e-3);
  const double pad = 0.05 * (high - low);
  return {low - pad, std::min(high + pad, 1.0 + pad)};
}

// What one panel of Figs. 3-4 draws: an experiment's runs on one controller's steps.
struct R2Panel {
  const ResultSet& results;
  const ExperimentResults& experiment;
  const std::vector<std::string>& methods;
  const std::string& subset;
  const std::string& predictor;
  bool positive_only = false;
};

std::vector<double> r2_panel_values(const R2Panel& panel) {
  std::vector<double> values;
  for (const std::string& method : panel.methods) {
    for (const int ai : panel.results.ais) {
      const auto part = r2_values(panel.experiment, ai, method, panel.subset, panel.predictor);
      values.insert(values.end(), part.begin(), part.end());
    }
  }
  return values;
}

// The plot clauses of one panel: each method's runs (spread across its slot of the AI's group),
// runs below the floor as open triangles at the floor, and black median bars; `clipped` counts
// the runs drawn at the floor.
std::vector<std::string> r2_panel_plots(const R2Panel& panel, const YRange& range, Figure& figure,
                                        int& file_index, int& clipped) {
  const std::vector<std::string>& methods = panel.methods;
  const int ai_count = static_cast<int>(panel.results.ais.size());
  const double slot = 0.8 / static_cast<double>(std::max<std::size_t>(methods.size(), 1));
  const double floor = panel.positive_only ? -1e300 : std::max(range.low, kR2Floor);
  std::vector<std::string> plots;
  std::string medians;
  std::string clipped_medians;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::string data;
    std::string below;
    for (int k = 0; k < ai_count; ++k) {
      const std::vector<double> values = r2_values(panel.experiment, panel.results.ais[k],
                                                   methods[m], panel.subset, panel.predictor);
      const double centre = (k + 1) - 0.4 + (static_cast<double>(m) + 0.5) * slot;
      for (std::size_t i = 0; i < values.size(); ++i) {
        const double spread =
            values.size() > 1
                ? static_cast<double>(i) / static_cast<double>(values.size() - 1) - 0.5
                : 0.0;
        const std::string x = num(centre + 0.6 * slot * spread);
        if (panel.positive_only && values[i] < 0.0) continue;  // off the chart by design
        if (values[i] < floor) {
          below += x + " " + num(floor) + "\n";
          ++clipped;
        } else {
          data += x + " " + num(values[i]) + "\n";
        }
      }
      if (!values.empty() && !(panel.positive_only && median(values) < 0.0)) {
        const double middle = median(values);
        medians += num(centre - 0.45 * slot) + " " + num(std::max(middle, floor)) + " " +
                   num(0.9 * slot) + " 0\n";
        // A median below the floor is marked there with its value (neighbouring methods'
        // labels at two heights, so that they do not overlap).
        if (middle < floor) {
          const double lift = (m % 2 == 0 ? 0.07 : 0.15) * (range.high - range.low);
          clipped_medians += num(centre) + " " + num(floor) + " " + num(floor + lift) + " \"" +
                             format_fixed(middle, 1) + "\"\n";
        }
      }
    }
    const std::string& colour = methods[m];
    if (!data.empty()) {
      plots.push_back(add_data_file(figure, figure.name, file_index, data) + " using 1:2 notitle " +
                      style_of(SeriesStyle::kPoints, colour));
    }
    if (!below.empty()) {
      plots.push_back(add_data_file(figure, figure.name, file_index, below) +
                      " using 1:2 notitle with points pt 10 ps 0.8 lc rgb " +
                      gnuplot_quote(method_color(colour)));
    }
  }
  plots.push_back(add_data_file(figure, figure.name, file_index, medians) +
                  " using 1:2:3:4 with vectors nohead lw 1.5 lc rgb 'black' notitle");
  if (!clipped_medians.empty()) {
    const std::string file = add_data_file(figure, figure.name, file_index, clipped_medians);
    plots.push_back(file + " using 1:2 with points pt 11 ps 1.2 lc rgb 'black' notitle");
    plots.push_back(file + " using 1:3:4 with labels font ',8' tc rgb 'black' notitle");
  }
  return plots;
}

// The axes of one panel: its title, the AI groups on x and the R-squared label on the left.
std::string r2_panel_axes(const R2Panel& panel, bool single, int c) {
  std::string script =
      "set title " +
      gnuplot_quote(panel.experiment.name + ", " + panel.subset + " controller" +
                    (single ? " (no secondary controller in this experiment)" : "")) +
      " offset 0,-0.4\n";
  const std::vector<int>& ais = panel.results.ais;
  std::string xtics = "set xtics (";
  for (std::size_t k = 0; k < ais.size(); ++k) {
    xtics +=
        std::string(k ? ", " : "") + gnuplot_quote(ai_label(ais[k])) + " " + std::to_string(k + 1);
  }
  script += xtics + ") scale 0\n";
  script += "set xrange [0.5:" + num(static_cast<double>(ais.size()) + 0.5) + "]\n";
  if (c == 0) script += "set ylabel 'R-squared'\n";
  return script;
}

std::string r2_caption(const std::string& predictor, bool positive_only, int clipped) {
  return std::string(positive_only
                         ? "Fig. 4. As Fig. 3, drawn on [0, 1] only (the study's Fig. 4)"
                         : "Fig. " +
                               std::string(predictor == kMainPredictor ? "3" : "3 (variant)") +
                               ". R-squared") +
         (positive_only ? "" : " of the " + predictor + " predictor on step vectors (r2.csv)") +
         ": one point per run, grouped by AI and coloured by method, black bars at the medians "
         "(a median below the panel's floor is a black triangle at the floor labelled with its "
         "value); rows are experiments (one y range per row), columns the controller whose "
         "steps are scored (one panel for an experiment without a secondary); dashed lines at 0 "
         "and 0.5." +
         (positive_only ? std::string(" Runs below 0 are off the chart.")
          : clipped > 0
              ? " " + std::to_string(clipped) + " values below " + format_fixed(kR2Floor, 0) +
                    " are drawn at the bottom of their panel as open triangles."
              : std::string());
}

}  // namespace

Figure r2_figure(const ResultSet& results, const std::string& predictor, bool positive_only,
                 const std::string& name) {
  Figure figure;
  figure.name = name;
  const std::vector<std::string> methods = posterior_methods(results);
  const std::vector<std::string> subsets = {"primary", "secondary"};
  const int rows = static_cast<int>(results.experiments.size());
  Canvas canvas;
  canvas.bottom =
      static_cast<int>(kAxisBand) + 14 + 18 * static_cast<int>((methods.size() + 3) / 4);
  canvas.height = canvas.top + canvas.bottom + rows * 200 + (rows - 1) * canvas.vertical_gap;
  const PanelGrid grid = canvas.grid(rows, 2);
  std::string script = header(name, canvas);
  int file_index = 0;
  int clipped = 0;
  for (int r = 0; r < rows; ++r) {
    const ExperimentResults& experiment = results.experiments[r];
    // One y range for the row, so that its two controllers compare at a glance.
    std::vector<double> row_values;
    for (const std::string& subset : subsets) {
      const std::vector<double> part =
          r2_panel_values({results, experiment, methods, subset, predictor, positive_only});
      row_values.insert(row_values.end(), part.begin(), part.end());
    }
    // An experiment without a secondary controller has one panel across the row.
    const bool single = !experiment.has_secondary();
    for (int c = 0; c < (single ? 1 : 2); ++c) {
      const R2Panel panel{results, experiment, methods, subsets[c], predictor, positive_only};
      script += kPanelReset;
      if (r == 0 && c == 0) {
        script += figure_title(std::string(positive_only ? "Fig. 4" : "Fig. 3") + "  R-squared (" +
                               predictor + ", step vectors) per run" +
                               (positive_only ? ", range [0, 1]" : ""));
      }
      Box box = grid.panel(r, c);
      if (single) box.right = grid.panel(r, 1).right;
      script += place_panel(box) + r2_panel_axes(panel, single, c);
      if (r2_panel_values(panel).empty()) {
        script += empty_panel("no steps by this controller", "set yrange [0:1]\n");
        continue;
      }
      const YRange range = r2_range(row_values, positive_only);
      script += range.command() + range.references();
      script += "plot " + join(r2_panel_plots(panel, range, figure, file_index, clipped)) + "\n";
    }
  }
  script += legend(methods, results.methods, SeriesStyle::kPoints, canvas,
                   ", NaN title 'median' with lines lw 1.5 lc rgb 'black'");
  script += "unset multiplot\n";
  figure.script = script;
  figure.title =
      std::string(positive_only ? "Fig. 4" : "Fig. 3") + ": R-squared (" + predictor + ") per run";
  figure.caption = r2_caption(predictor, positive_only, clipped);
  return figure;
}

// ---- Figure 5 ----------------------------------------------------------------------------

Figure share_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig05-r2-vs-primary-share";
  figure.title = "Fig. 5: R-squared against the share of primary control";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
  // One y range for every panel (and one x range per row of the same experiment), so that
  // panels compare.
  std::vector<double> all_values;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : results.ais) {
      for (const std::string& method : methods) {
        const SharePoints points = r2_against_share(experiment, ai, method, "all", kMainPredictor);
        all_values.insert(all_values.end(), points.r2.begin(), points.r2.end());
      }
    }
  }
  const YRange range = r2_range(all_values, false);
  const double floor = std::max(range.low, kR2Floor);
  facets.draw_panels(
      "Fig. 5  R-squared (" + std::string(kMainPredictor) +
          ", all steps) against the share of primary control",
      "primary control (% of steps)", "R-squared", [&](std::size_t r, std::size_t c) {
        const ExperimentResults& experiment = results.experiments[r];
        double lowest = 100.0;
        for (const RunRecord& run : experiment.runs) {
          lowest = std::min(lowest, 100.0 * run.primary_share);
        }
        const double from = std::floor((lowest - 0.5) / 5.0) * 5.0;
        const std::string ranges = "set xrange [" + num(std::min(from, 95.0)) + ":100.5]\n";
        facets.script += range.references();
        std::vector<std::string> plots;
        for (const std::string& method : methods) {
          const SharePoints points =
              r2_against_share(experiment, results.ais[c], method, "all", kMainPredictor);
          std::string data;
          for (std::size_t i = 0; i < points.share.size(); ++i) {
            data += num(100.0 * points.share[i]) + " " + num(std::max(points.r2[i], floor)) + "\n";
          }
          if (data.empty()) continue;
          plots.push_back(add_data_file(figure, "share", file_index, data) + " using 1:2 notitle " +
                          style_of(SeriesStyle::kPoints, method));
        }
        facets.plot(plots, ranges + range.command());
      });
  figure.script = facets.finish(methods, SeriesStyle::kPoints);
  figure.caption =
      "Fig. 5. R-squared of the " + std::string(kMainPredictor) +
      " predictor over all steps of a run against the share of the run's steps made by the "
      "primary controller (runs.csv), one point per run and method; rows are experiments, "
      "columns AIs, one y range for every panel (values below " +
      format_fixed(kR2Floor, 0) + " drawn at " + format_fixed(kR2Floor, 0) +
      "). Without a secondary controller every run sits at 100%.";
  return figure;
}

}  // namespace abcirl::report
