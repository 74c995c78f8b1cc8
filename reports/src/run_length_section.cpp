#include <algorithm>
#include <cmath>
#include <optional>

#include <abcirl/analysis/run_length.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/report/behaviour_sections.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/results/verified_files.h>

namespace abcirl::report {
namespace {

using namespace section_helpers;
using namespace figure_layout;

// The experiment the prefixes cut, and every N with its calibration rows.
struct RunLengthData {
  const ExperimentResults* full = nullptr;
  std::vector<RunLengthInput> inputs;
};

RunLengthData data_of(const ResultSet& results) {
  RunLengthData data;
  if (results.prefixes.empty()) return data;
  const std::string& of = results.prefixes.front().prefix_of;
  for (const ExperimentResults& experiment : results.experiments) {
    if (experiment.name == of) data.full = &experiment;
  }
  if (!data.full) return data;
  const auto input = [](const ExperimentResults& experiment) {
    RunLengthInput in{experiment.max_transitions, &experiment, {}};
    if (stores_run_tables(experiment.folder, "calibration.csv")) {
      for (const CalibrationRecord& record :
           read_calibration_table(read_run_tables(experiment.folder, "calibration.csv"))) {
        const auto value = [](const Measured& width) {
          return width.exists() ? std::optional<double>(width.value) : std::nullopt;
        };
        in.widths.push_back(
            {record.row.method, value(record.row.width90_sigma), value(record.row.width90_alpha)});
      }
    }
    return in;
  };
  data.inputs.push_back(input(*data.full));
  for (const ExperimentResults& prefix : results.prefixes) {
    if (prefix.prefix_of == of) data.inputs.push_back(input(prefix));
  }
  return data;
}

std::string slope_text(const std::optional<double>& slope) {
  return slope ? format_fixed(*slope, 2) : std::string("n/a");
}

// The finding: how the MLE's error falls against N^-1/2, which methods keep falling at half
// that rate and where the others flatten.
std::string run_length_finding(const ResultSet& results, const std::vector<RunLengthCurve>& curves,
                               const std::vector<int>& ns, const std::string& name) {
  std::string text;
  // The finding: which methods keep falling at N^-1/2 and where the others flatten.
  std::vector<std::string> falling, flat;
  const RunLengthCurve* mle = nullptr;
  for (const RunLengthCurve& curve : curves) {
    if (curve.method == "mle") mle = &curve;
    if (curve.flattens_from) {
      flat.push_back(code_span(method_alias(results, curve.method)) +
                     " from N = " + std::to_string(*curve.flattens_from));
    } else {
      falling.push_back(code_span(method_alias(results, curve.method)));
    }
  }
  text += "Cut to its first N steps, every run of " + name + " gives estimates whose median error ";
  if (mle && mle->points.front().error && mle->points.back().error) {
    text += "for `MLE` falls from " + format_fixed(*mle->points.front().error, 3) +
            " at N = " + std::to_string(ns.front()) + " to " +
            format_fixed(*mle->points.back().error, 3) + " at N = " + std::to_string(ns.back()) +
            " (log-log slopes " +
            join(
                [&] {
                  std::vector<std::string> parts;
                  for (const auto& slope : mle->slopes) parts.push_back(slope_text(slope));
                  return parts;
                }(),
                ", ") +
            " against the -0.5 of a consistent estimator)";
  }
  text += "; " +
          (falling.empty() ? std::string("no method keeps falling at half that rate or faster")
                           : join(falling) + (falling.size() == 1 ? " keeps" : " keep") +
                                 " falling at least at half that rate") +
          ", and the curve flattens (slope above -0.25 to the longest N) for " +
          (flat.empty() ? std::string("no method") : join(flat)) +
          ". A flat curve is a floor: the grid's spacing for a cell estimate, and for every "
          "method the misfit between the APF controller that made the data and the LMDP model "
          "it fits, which more data cannot remove.\n\n";
  return text;
}

}  // namespace

std::string run_length_section(const ResultSet& results, const std::vector<Figure>& figures,
                               std::string& appendix) {
  const RunLengthData data = data_of(results);
  if (!data.full || data.inputs.size() < 2) return "";
  const std::vector<RunLengthCurve> curves = run_length_curves(data.inputs);
  std::vector<int> ns;
  for (const RunLengthPoint& point : curves.front().points) ns.push_back(point.n);
  std::string text =
      "## 13. Sensitivity to the run length N\n\n" + figure_block(figures, kRunLengthFigure);
  text += run_length_finding(results, curves, ns, data.full->name);
  text += "The runs of " + data.full->name + " cut at N = " + join([&] {
            std::vector<std::string> parts;
            for (const int n : ns) parts.push_back(std::to_string(n));
            return parts;
          }()) +
          " (configs with `prefix_of`: the same AIs, obstacle sets and controller, so each shorter "
          "run is the start of the longer one; all steps). Per method and N, medians over the "
          "runs: the error |(sigma, alpha) - truth| of the pooled estimate (estimates.csv; `MLE` "
          "only where sigma is identified), the width of the central 90% interval of each "
          "marginal of the run-level posterior (calibration.csv), the out-of-sample log score "
          "(scores.csv) and the held-out log score (held_out.csv: fitted on sets 1-5 at that "
          "N, scored on the rest at that N). `slope` is the log-log slope of the error from "
          "the previous N.\n\n";
  MarkdownTable table({{"method"},
                       {"N", Align::kRight},
                       {"runs", Align::kRight},
                       {"error", Align::kRight},
                       {"slope", Align::kRight},
                       {"90% width sigma", Align::kRight},
                       {"90% width alpha", Align::kRight},
                       {"log score", Align::kRight},
                       {"held-out log score", Align::kRight}});
  for (const RunLengthCurve& curve : curves) {
    for (std::size_t k = 0; k < curve.points.size(); ++k) {
      const RunLengthPoint& p = curve.points[k];
      table.add_row({code_span(method_alias(results, curve.method)), std::to_string(p.n),
                     std::to_string(p.runs), format_fixed_or_na(p.error, 3),
                     k == 0 ? std::string("") : slope_text(curve.slopes[k - 1]),
                     format_fixed_or_na(p.width_sigma, 3), format_fixed_or_na(p.width_alpha, 3),
                     format_fixed_or_na(p.log_score, 3),
                     format_fixed_or_na(p.held_out_log_score, 3)});
    }
  }
  text += to_appendix(appendix, "Sensitivity to the run length per method", table.render() + "\n",
                      "Error, slope, interval widths and scores per method and N");
  return text;
}

namespace {

// The smallest and the largest positive error or width of the curves, for one log y range.
std::pair<double, double> positive_range(const std::vector<RunLengthCurve>& curves) {
  double low = INFINITY, high = 0.0;
  for (const RunLengthCurve& curve : curves) {
    for (const RunLengthPoint& p : curve.points) {
      for (const std::optional<double>& v : {p.error, p.width_sigma}) {
        if (v && *v > 0.0) {
          low = std::min(low, *v);
          high = std::max(high, *v);
        }
      }
    }
  }
  return {low, high};
}

// Panel c's lines (0: the error, 1: the width of sigma's interval), one per method, and the
// N^-1/2 reference through the median of the first N's values; their data go to `figure`.
std::vector<std::string> run_length_plots(const std::vector<RunLengthCurve>& curves, int c,
                                          int n_low, Figure& figure, int& file_index) {
  const auto value = [c](const RunLengthPoint& p) -> const std::optional<double>& {
    return c == 0 ? p.error : p.width_sigma;
  };
  std::vector<std::string> plots;
  for (const RunLengthCurve& curve : curves) {
    std::string series;
    for (const RunLengthPoint& p : curve.points) {
      const std::optional<double>& v = value(p);
      if (v && *v > 0.0) series += std::to_string(p.n) + " " + num(*v) + "\n";
    }
    if (series.empty()) continue;
    plots.push_back(add_data_file(figure, figure.name, file_index, series) +
                    " using 1:2 with linespoints lw 1.5 pt 7 ps 0.6 lc rgb " +
                    gnuplot_quote(method_color(curve.method)) + " notitle");
  }
  std::vector<double> first;
  for (const RunLengthCurve& curve : curves) {
    const std::optional<double>& v = value(curve.points.front());
    if (v && *v > 0.0) first.push_back(*v);
  }
  if (!first.empty()) {
    const double anchor = median(first);
    plots.push_back(num(anchor) + " * (x / " + std::to_string(n_low) +
                    ") ** -0.5 with lines dt 2 lw 1.5 lc rgb '#777777' notitle");
  }
  return plots;
}

// The legend inside the canvas, below the panels, with the method aliases.
std::string run_length_legend(const ResultSet& results, const std::vector<RunLengthCurve>& curves,
                              const Canvas& canvas) {
  std::string script = kPanelReset;
  const double band = std::max(10.0, canvas.bottom - kAxisBand);
  script += place_panel({0.0, 1.0, 0.0, band / canvas.height});
  script += "unset border\nunset tics\nset xrange [0:1]\nset yrange [0:1]\n";
  script += "set key at screen 0.5, screen " + screen(0.5 * band / canvas.height) +
            " center center horizontal maxcols 5 samplen 2.5 spacing 1.1 width 2\nplot ";
  std::vector<std::string> keys;
  for (const RunLengthCurve& curve : curves) {
    keys.push_back("NaN title " + gnuplot_quote(method_alias(results, curve.method)) +
                   " with linespoints lw 1.5 pt 7 lc rgb " +
                   gnuplot_quote(method_color(curve.method)));
  }
  keys.push_back("NaN title 'N^-1/2' with lines dt 2 lw 1.5 lc rgb '#777777'");
  return script + join(keys) + "\nunset multiplot\n";
}

}  // namespace

std::optional<Figure> run_length_figure(const ResultSet& results) {
  const RunLengthData data = data_of(results);
  if (!data.full || data.inputs.size() < 2) return std::nullopt;
  const std::vector<RunLengthCurve> curves = run_length_curves(data.inputs);
  Figure figure;
  figure.name = kRunLengthFigure;
  figure.title = "Fig. 15: recovery error and interval width against the run length N";
  Canvas canvas;
  canvas.width = 1000;
  canvas.height = 520;
  canvas.bottom =
      static_cast<int>(kAxisBand) + 14 + 18 * ((static_cast<int>(curves.size()) + 4) / 4);
  std::string script = header(figure.name, canvas);
  const PanelGrid grid = canvas.grid(1, 2);
  int file_index = 0;
  auto [low, high] = positive_range(curves);
  if (!std::isfinite(low)) low = 1e-3, high = 1.0;
  const int n_low = curves.front().points.front().n, n_high = curves.front().points.back().n;
  for (int c = 0; c < 2; ++c) {
    script += kPanelReset;
    if (c == 0) script += figure_title(figure.title.substr(9));
    script += place_panel(grid.panel(0, c));
    // One y range for both panels: the error and the width are both in parameter units.
    script += "set logscale xy\nset xrange [" + num(n_low / 1.3) + ":" + num(n_high * 1.3) +
              "]\nset yrange [" + num(low / 2.0) + ":" + num(high * 2.0) +
              "]\nset xlabel 'N (steps)'\nset grid\n";
    script += "set title " +
              gnuplot_quote(c == 0 ? "median error |(sigma, alpha) - truth|"
                                   : "median width of the 90% interval of sigma") +
              " offset 0,-0.4\n";
    if (c == 0) script += "set ylabel 'parameter units'\n";
    script += "plot " + join(run_length_plots(curves, c, n_low, figure, file_index)) + "\n";
  }
  script += run_length_legend(results, curves, canvas);
  figure.script = script;
  figure.caption = "Fig. 15. " + data.full->name +
                   " cut at N steps: the median over runs of the pooled estimate's distance "
                   "from the truth (left) and of the width of the run-level posterior's central "
                   "90% interval of sigma (right), log axes, one y range; the dashed line falls "
                   "as N^-1/2 from the median of the methods' values at the smallest N.";
  return figure;
}

}  // namespace abcirl::report
