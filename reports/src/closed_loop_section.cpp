#include <algorithm>
#include <cmath>

#include <abcirl/analysis/closed_loop_summary.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/report/behaviour_sections.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/world/geometry.h>

namespace abcirl::report {
namespace {

// The truth's rows of held_out_closed_loop.csv: the RL controller at the true parameters.
constexpr const char* kTruthModel = "true-theta";

using namespace section_helpers;
using namespace figure_layout;

std::string interval(const std::optional<ClusterMean>& value, int decimals, bool sign) {
  if (!value) return "n/a";
  const auto text = [&](double x) {
    const std::string body = format_fixed(x, decimals);
    return sign && x >= 0.0 ? "+" + body : body;
  };
  return text(value->mean) + " [" + text(value->low) + ", " + text(value->high) + "]";
}

std::string model_name(const ResultSet& results, const ClosedLoopRow& row) {
  return code_span(method_alias(results, row.method)) + (row.policy == "lmdp" ? " LMDP" : " RL");
}

const ExperimentResults* first_with_closed_loop(const ResultSet& results) {
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.closed_loop.empty()) return &experiment;
  }
  return nullptr;
}

int max_seeds(const ClosedLoopSummary& summary) {
  int seeds = 0;
  for (const ClosedLoopRow& row : summary.models) seeds = std::max(seeds, row.seeds);
  return seeds;
}

// True when an interval holds 0: the model and the demonstrator do not differ at 95%.
bool holds_zero(const std::optional<ClusterMean>& value) {
  return value && value->low <= 0.0 && value->high >= 0.0;
}

// "Neither its goals by step N (...) nor its collisions (...) differ", or which of them do.
std::string comparison(const ClosedLoopRow& row, const ClosedLoopRow& observed) {
  const std::string goals = "its goals by step N (" + interval(row.goals, 2, true) +
                            " against the demonstrator's " +
                            (observed.goals ? format_fixed(observed.goals->mean, 2) : "n/a") + ")";
  const std::string collisions =
      "its collisions (" + interval(row.collisions, 1, true) + " against " +
      (observed.collisions ? format_fixed(observed.collisions->mean, 1) : "n/a") + ")";
  const bool same_goals = holds_zero(row.goals), same_collisions = holds_zero(row.collisions);
  if (same_goals && same_collisions) return "Neither " + goals + " nor " + collisions + " differ";
  if (!same_goals && !same_collisions) return "Both " + goals + " and " + collisions + " differ";
  const std::string& differing = same_goals ? collisions : goals;
  const std::string& same = same_goals ? goals : collisions;
  return "Of " + same + " and " + differing + " only the latter differs";
}

// The finding: the fitted model nearest the observed path over 500 steps against the truth's
// RL controller, and whether its goals and collisions differ from the demonstrator's.
std::string finding(const ResultSet& results, const ClosedLoopSummary& summary) {
  const ClosedLoopRow* best = nullptr;
  const ClosedLoopRow* truth = nullptr;
  for (const ClosedLoopRow& row : summary.models) {
    if (!row.distance_500) continue;
    if (row.method == kTruthModel) {
      if (row.policy == "rl") truth = &row;
      continue;
    }
    if (!best || row.distance_500->mean < best->distance_500->mean) best = &row;
  }
  if (!best) return "No fitted model ran 500 steps.";
  std::string text =
      "Run on its own from the start of a held-out run, the fitted model nearest the "
      "demonstrator's path is " +
      model_name(results, *best) + ", " + interval(best->distance_500, 2, false) +
      " units from it on average over the first 500 steps (a step is 0.13)" +
      (truth ? ", against " + interval(truth->distance_500, 2, false) +
                   " for the RL controller at the true parameters"
             : std::string()) +
      ". " + comparison(*best, summary.observed) +
      " from the demonstrator's at 95%, while its path drifts from the observed one by about " +
      format_fixed(best->distance_500->mean / kStepLength, 0) + " steps' length.";
  return text;
}

}  // namespace

std::string closed_loop_section(const ResultSet& results, const std::vector<Figure>& figures,
                                std::string& appendix) {
  std::string text;
  std::string tables;
  for (const ExperimentResults& experiment : results.experiments) {
    if (experiment.closed_loop.empty()) continue;
    const ClosedLoopSummary summary = summarize_closed_loop(experiment.closed_loop);
    if (text.empty()) {
      text = "## 11. Closed loop: does the fitted controller behave like the demonstrator?\n\n" +
             figure_block(figures, kClosedLoopFigure) + finding(results, summary) + "\n\n";
      text +=
          "Every score elsewhere is one step ahead. Here each method's fit on the first half of "
          "an AI's obstacle sets (the median of its pooled estimates, as in held_out.csv) is run "
          "forward from the start of each held-out run, on that run's own obstacles, for its N "
          "steps (held_out_closed_loop.csv, docs/model.md 5): the RL controller at the estimate "
          "(`RL`), and for `MLE` also the LMDP policy at the pooled fit's beta "
          "(`LMDP`, " +
          std::to_string(max_seeds(summary)) +
          " seeds a run, averaged). Goals, first goal and collisions are the model's minus the "
          "demonstrator's on the same run; distance is the mean distance between the model's and "
          "the observed position at the same step over the first 100 and 500 steps. Each cell is "
          "the mean over the held-out runs with a 95% interval from a cluster bootstrap that "
          "resamples obstacle sets (the AIs of one set share its obstacles), 2000 resamples.\n\n";
    }
    MarkdownTable table({{"model"},
                         {"runs", Align::kRight},
                         {"goals by N", Align::kRight},
                         {"steps to first goal", Align::kRight},
                         {"never reached", Align::kRight},
                         {"collisions", Align::kRight},
                         {"distance, 100 steps", Align::kRight},
                         {"distance, 500 steps", Align::kRight}});
    const ClosedLoopRow& own = summary.observed;
    table.add_row({"demonstrator (observed, absolute)", std::to_string(own.runs),
                   interval(own.goals, 2, false), interval(own.first_goal, 0, false), "0",
                   interval(own.collisions, 1, false), "0", "0"});
    // Methods whose rows are identical (the same fitted cell on every run) share one row.
    struct Merged {
      std::string cells;
      std::vector<std::string> names;
      const ClosedLoopRow* row;
    };
    std::vector<Merged> merged;
    for (const ClosedLoopRow& row : summary.models) {
      const std::vector<std::string> cells = {std::to_string(row.runs),
                                              interval(row.goals, 2, true),
                                              interval(row.first_goal, 0, true),
                                              std::to_string(row.first_goal_missed),
                                              interval(row.collisions, 1, true),
                                              interval(row.distance_100, 2, false),
                                              interval(row.distance_500, 2, false)};
      const std::string key = join(cells, "|") + "|" + row.policy;
      const auto same = std::find_if(merged.begin(), merged.end(),
                                     [&](const Merged& m) { return m.cells == key; });
      if (same != merged.end() && row.method != kTruthModel) {
        same->names.push_back(model_name(results, row));
      } else {
        merged.push_back({key, {model_name(results, row)}, &row});
      }
    }
    for (const Merged& m : merged) {
      const ClosedLoopRow& row = *m.row;
      table.add_row({join(m.names, " = "), std::to_string(row.runs), interval(row.goals, 2, true),
                     interval(row.first_goal, 0, true), std::to_string(row.first_goal_missed),
                     interval(row.collisions, 1, true), interval(row.distance_100, 2, false),
                     interval(row.distance_500, 2, false)});
    }
    tables += "### " + experiment_title(experiment) + "\n\n" + table.render() + "\n";
  }
  text += to_appendix(appendix, "Closed loop per experiment", tables,
                      "Every model's goals, first goal, collisions and distance per experiment");
  return text;
}

namespace {

// A drawn path: the method and its policy (rl, lmdp, or observed for the demonstrator).
using PathSeries = std::pair<std::string, std::string>;

std::string path_color(const PathSeries& s) {
  return method_color(s.second == "lmdp" ? s.first + "/lmdp" : s.first);
}

// The plot elements of one panel of Fig. 13: the goals of docs/model.md 1 and every series'
// path on the `selection` run.
std::vector<std::string> path_plots(const ExperimentResults& experiment,
                                    const std::string& selection,
                                    const std::vector<PathSeries>& series, Figure& figure,
                                    int& file_index) {
  std::vector<std::string> plots;
  plots.push_back(
      add_data_file(figure, figure.name, file_index, "0 0\n25 25\n-25 -25\n25 -25\n-25 25\n") +
      " using 1:2 with points pt 6 ps 2 lc rgb '#777777' notitle");
  for (const PathSeries& s : series) {
    std::string data;
    for (const PathRecord& point : experiment.closed_loop_paths) {
      if (point.selection == selection && point.method == s.first && point.policy == s.second) {
        data += num(point.x) + " " + num(point.y) + "\n";
      }
    }
    if (data.empty()) continue;
    const bool observed = s.first == "demonstrator";
    plots.push_back(add_data_file(figure, figure.name, file_index, data) +
                    " using 1:2 with lines lw " + (observed ? "2.2" : "1.3") + " lc rgb " +
                    gnuplot_quote(path_color(s)) + " notitle");
  }
  return plots;
}

// A series' name in the legend.
std::string path_label(const ResultSet& results, const PathSeries& s) {
  if (s.first == "demonstrator") return std::string("demonstrator (observed)");
  return method_alias(results, s.first) +
         (s.second == "lmdp" ? " LMDP policy (seed 1)" : " RL controller");
}

// The AI and obstacle set of the held-out run chosen as `selection` ("typical" or "worst");
// 0 and 0 when none is.
std::pair<int, long long> selected_run(const ExperimentResults& experiment,
                                       const std::string& selection) {
  for (const PathRecord& point : experiment.closed_loop_paths) {
    if (point.selection == selection) return {point.ai, point.set};
  }
  return {0, 0};
}

// The legend inside the canvas, below the panels.
std::string closed_loop_legend(const ResultSet& results, const std::vector<PathSeries>& series) {
  std::vector<std::string> keys;
  for (const auto& s : series) {
    keys.push_back("NaN with lines lw 2 lc rgb " + gnuplot_quote(path_color(s)) + " title " +
                   gnuplot_quote(path_label(results, s)));
  }
  keys.push_back("NaN with points pt 6 ps 2 lc rgb '#777777' title 'goals'");
  std::string script = kPanelReset;
  script += place_panel({0.02, 0.98, 0.01, 0.09});
  script +=
      "unset border\nunset tics\nset xrange [0:1]\nset yrange [0:1]\n"
      "set key at screen 0.5, screen 0.05 center center horizontal maxcols 3 samplen 2.5\n";
  return script + "plot " + join(keys) + "\nunset multiplot\n";
}

}  // namespace

std::optional<Figure> closed_loop_figure(const ResultSet& results) {
  const ExperimentResults* experiment = first_with_closed_loop(results);
  if (!experiment || experiment->closed_loop_paths.empty()) return std::nullopt;
  // The series drawn: the observed path, the truth's and the MLE's RL paths, the MLE's LMDP
  // path (first seed) and the study's method; the others are in the table.
  const std::vector<PathSeries> series = {{"demonstrator", "observed"},
                                          {kTruthModel, "rl"},
                                          {"grid/exponential:gamma=10", "rl"},
                                          {"mle", "rl"},
                                          {"mle", "lmdp"}};
  Canvas canvas;
  canvas.width = 1100;
  canvas.height = 640;
  canvas.bottom = 110;
  Figure figure;
  figure.name = kClosedLoopFigure;
  figure.title = "Fig. 13: fitted controllers run forward against the observed path";
  std::string script = header(figure.name, canvas);
  const PanelGrid grid = canvas.grid(1, 2);
  int file_index = 0;
  std::string captions;
  // One square range for both panels that holds every path (the goals lie within 25).
  double extent = 32.0;
  for (const PathRecord& point : experiment->closed_loop_paths) {
    extent = std::max({extent, std::abs(point.x) + 2.0, std::abs(point.y) + 2.0});
  }
  const std::string range = "[" + num(-std::ceil(extent)) + ":" + num(std::ceil(extent)) + "]";
  for (int c = 0; c < 2; ++c) {
    const std::string selection = c == 0 ? "typical" : "worst";
    const auto [ai, set] = selected_run(*experiment, selection);
    script += kPanelReset;
    if (c == 0) script += figure_title(figure.title.substr(figure.title.find(':') + 2));
    script += place_panel(grid.panel(0, c));
    script += "set title " +
              gnuplot_quote(selection + " held-out run: " + ai_label(ai) + ", obstacle set " +
                            std::to_string(set)) +
              "\nset size ratio -1\nset xrange " + range + "\nset yrange " + range +
              "\nset xlabel 'x'\n";
    if (c == 0) script += "set ylabel 'y'\n";
    captions += (captions.empty() ? "" : "; ") + selection + ": " + ai_label(ai) + ", set " +
                std::to_string(set);
    script += "plot " + join(path_plots(*experiment, selection, series, figure, file_index)) + "\n";
  }
  script += closed_loop_legend(results, series);
  figure.script = script;
  figure.caption =
      "Fig. 13. " + experiment->name +
      ": the demonstrator's path and the fitted controllers run forward on the same obstacles "
      "from the same start (closed_loop_paths.csv; " +
      captions +
      "). The typical run is the one at the median, the worst the one with the largest mean "
      "distance of the `MLE` RL path from the observed one over the first 500 steps; the "
      "controllers are fitted on the other obstacle sets. Circles are the goals (collected "
      "within 0.6). One scale on both panels.";
  return figure;
}

}  // namespace abcirl::report
