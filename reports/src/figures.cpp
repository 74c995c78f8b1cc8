#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include <abcirl/controllers/fields.h>
#include <abcirl/core/format.h>
#include <abcirl/report/aggregate.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>
#include <abcirl/report/statistics.h>

namespace abcirl::report {
namespace {

// ---- Script helpers ----------------------------------------------------------------------

// Numbers in data files: 8 significant digits are far below a pixel and keep files small.
std::string num(double value) {
  if (!std::isfinite(value)) return "NaN";
  return format_significant(value, 8);
}

// Screen coordinates in scripts: four decimals are a tenth of a pixel.
std::string screen(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  return buffer;
}

// Clears what one panel set so that the next starts from the same state.
const char* const kPanelReset =
    "unset label\nunset arrow\nunset object\nunset logscale\nunset title\nunset xlabel\n"
    "unset ylabel\nset border\nset tics\nset key off\nset autoscale\nunset colorbox\n"
    "set xtics autofreq\nset ytics autofreq\nset grid noxtics noytics\n"
    "set format x '% h'\nset format y '% h'\n";

// Pixel layout of a figure of rows x columns panels above a legend band.
struct Canvas {
  int width = 1200;
  int height = 800;
  int left = 70, right = 20, top = 50, bottom = 60;  // around the panel area, pixels
  int horizontal_gap = 55, vertical_gap = 62;

  Box area() const {
    return {static_cast<double>(left) / width, 1.0 - static_cast<double>(right) / width,
            static_cast<double>(bottom) / height, 1.0 - static_cast<double>(top) / height};
  }
  PanelGrid grid(int rows, int columns) const {
    return PanelGrid(rows, columns, area(), static_cast<double>(horizontal_gap) / width,
                     static_cast<double>(vertical_gap) / height);
  }
};

std::string header(const std::string& name, const Canvas& canvas) {
  return svg_terminal(canvas.width, canvas.height) + "set output " + gnuplot_quote(name + ".svg") +
         "\nset datafile missing 'NaN'\nset multiplot\n";
}

// A centred title across the top of the canvas (drawn with the first panel only).
std::string figure_title(const std::string& title) {
  return "set label 900 " + gnuplot_quote(title) +
         " at screen 0.5, screen 0.985 center front font 'Helvetica,13'\n";
}

// How a method's series looks in a figure and in its legend.
enum class SeriesStyle { kPoints, kLines, kBoxes };

std::string style_of(SeriesStyle style, std::size_t method_index) {
  const std::string color = " lc rgb " + gnuplot_quote(method_color(method_index));
  switch (style) {
    case SeriesStyle::kPoints:
      return "with points pt 7 ps 0.45" + color;
    case SeriesStyle::kLines:
      return "with lines lw 1.3" + color;
    case SeriesStyle::kBoxes:
      return "with boxes fs solid 0.85 noborder" + color;
  }
  return {};
}

// Fig. 8 starts at the lowest bin holding at least this share of some method's steps.
constexpr double kEntropyZoomShare = 1e-2;

// Fig. 2 draws the observed step this many times its length.
constexpr double kStepArrowScale = 5.0;

// Lowest probability Fig. 6 shows.
constexpr double kEpsilonFloor = 1e-12;

// Pixels under a bottom panel taken by its tick labels and x-axis title.
constexpr double kAxisBand = 58.0;

// The legend band: an empty plot whose key lists every method.
std::string legend(const std::vector<std::string>& methods, const std::vector<std::string>& all,
                   SeriesStyle style, const Canvas& canvas, const std::string& extra = "") {
  // The band below the bottom panels' tick labels and x-axis titles (kAxisBand pixels), so the
  // key never overlaps them.
  const double band = std::max(10.0, canvas.bottom - kAxisBand);
  const double y = 0.5 * band / canvas.height;
  std::string script = kPanelReset;
  script += place_panel({0.0, 1.0, 0.0, band / canvas.height});
  script += "unset border\nunset tics\nset xrange [0:1]\nset yrange [0:1]\n";
  script += "set key at screen 0.5, screen " + screen(y) +
            " center center horizontal maxcols 4 samplen 2.5 spacing 1.1 width 2\n";
  script += "plot ";
  bool first = true;
  for (const std::string& method : methods) {
    const auto index =
        static_cast<std::size_t>(std::find(all.begin(), all.end(), method) - all.begin());
    script += std::string(first ? "" : ", ") + "NaN title " + gnuplot_quote(method) + " " +
              style_of(style, index);
    first = false;
  }
  script += extra + "\n";
  return script;
}

std::size_t index_of(const std::vector<std::string>& list, const std::string& value) {
  return static_cast<std::size_t>(std::find(list.begin(), list.end(), value) - list.begin());
}

std::string ai_label(int ai) { return "AI " + std::to_string(ai); }

// A horizontal reference line at y = value across the panel.
std::string reference_line(double value, int tag) {
  return "set arrow " + std::to_string(tag) + " from graph 0, first " + num(value) +
         " to graph 1, first " + num(value) + " nohead dt 2 lc rgb '#999999' back\n";
}

std::string empty_panel(const std::string& note, const std::string& ranges) {
  return ranges + "set label 901 " + gnuplot_quote(note) +
         " at graph 0.5, graph 0.5 center tc rgb '#777777'\nplot NaN notitle\n";
}

// Adds `data` to the figure as "<prefix>-<k>.dat", k = 0, 1, ... counted by `file_index`, and
// returns the file's name quoted for the script.
std::string add_data_file(Figure& figure, const std::string& prefix, int& file_index,
                          std::string data) {
  const std::string file = prefix + "-" + std::to_string(file_index++) + ".dat";
  figure.data.push_back({file, std::move(data)});
  return gnuplot_quote(file);
}

// ---- Figure 1 ----------------------------------------------------------------------------

std::string viridis_palette() {
  return "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', "
         "4 '#fde725')\n";
}

}  // namespace

Figure field_figure(const FieldFigureOptions& options) {
  Figure figure;
  figure.name = "fig01-fields";
  figure.title = "Fig. 1: attractive and repulsive fields and their sum";
  Points obstacles(2, 8);
  for (int k = 0; k < 8; ++k) {
    const double angle = k * std::numbers::pi / 4.0;
    obstacles.col(k) =
        Vec2(options.obstacle_radius * std::cos(angle), options.obstacle_radius * std::sin(angle));
  }
  const Vec2 goal(0.0, 0.0);
  const FieldParameters parameters{options.sigma, options.alpha};
  std::string grid;
  const double step = 2.0 * options.half_width / (options.grid_points - 1);
  for (int i = 0; i < options.grid_points; ++i) {
    for (int j = 0; j < options.grid_points; ++j) {
      const Vec2 point(-options.half_width + i * step, -options.half_width + j * step);
      const double g = attractive_field(point, goal);
      const double r = repulsive_field(point, obstacles, options.sigma);
      const double v = value(point, obstacles, goal, parameters);
      grid +=
          num(point.x()) + " " + num(point.y()) + " " + num(g) + " " + num(r) + " " + num(v) + "\n";
    }
    grid += "\n";
  }
  std::string points;
  for (int k = 0; k < 8; ++k) points += num(obstacles(0, k)) + " " + num(obstacles(1, k)) + "\n";
  figure.data = {{"field.dat", grid}, {"obstacles.dat", points}};

  Canvas canvas;
  canvas.width = 1260;
  canvas.height = 450;
  canvas.left = 60;
  canvas.right = 85;
  canvas.top = 60;
  canvas.bottom = 55;
  canvas.horizontal_gap = 125;
  const PanelGrid grid_layout = canvas.grid(1, 3);
  std::string script = header(figure.name, canvas);
  const std::string range = num(options.half_width);
  const std::array<std::pair<int, std::string>, 3> panels = {
      std::pair{3, "attractive field g (distance to the goal)"},
      std::pair{4, "repulsive field r (sigma = " + format_parameter(options.sigma) + ")"},
      std::pair{5, "alpha r + (1 - alpha) g (alpha = " + format_parameter(options.alpha) + ")"}};
  for (int k = 0; k < 3; ++k) {
    const Box box = grid_layout.panel(0, k);
    script += kPanelReset;
    if (k == 0)
      script += figure_title(
          "Fig. 1  Fields of SPEC.md 2: goal at the origin, "
          "eight stationary obstacles");
    script += place_panel(box);
    script += viridis_palette();
    script += "set colorbox user origin screen " + screen(box.right + 0.008) + ", screen " +
              screen(box.bottom) + " size screen 0.012, screen " + screen(box.top - box.bottom) +
              "\n";
    script += "set xrange [-" + range + ":" + range + "]\nset yrange [-" + range + ":" + range +
              "]\nset xlabel 'x'\nset ylabel 'y'\n";
    script += "set title " + gnuplot_quote(panels[k].second) + "\n";
    script += "plot 'field.dat' using 1:2:" + std::to_string(panels[k].first) +
              " with image notitle, 'obstacles.dat' using 1:2 with points pt 6 ps 1.2 lw 1.5 "
              "lc rgb 'white' notitle, '+' using (0):(0) every ::0::0 with points pt 3 ps 1.6 "
              "lw 2 lc rgb 'red' notitle\n";
  }
  script += "unset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 1. The fields of SPEC.md 2 for sigma = " + format_parameter(options.sigma) +
      ", alpha = " + format_parameter(options.alpha) +
      ": a goal at the origin (red cross) and eight stationary obstacles (white circles) at "
      "distance " +
      format_parameter(options.obstacle_radius) +
      " around it. The controllers move towards low values of the sum (right); the repulsion "
      "is the Gaussian density that SPEC.md reads the study's printed formula as.";
  return figure;
}

// ---- Figure 2 ----------------------------------------------------------------------------

namespace {

// A posterior on its 0.1 x 0.1 grid cells as an image of kCellPixels^2 points per cell:
// gnuplot embeds `with image` as a PNG of the data's size, and a viewer that smooths a
// 14 x 10 image when scaling it up would blur the cells; 8 x 8 points per cell keep them sharp
// with a far smaller file than one polygon per cell.
constexpr int kCellPixels = 8;
constexpr double kCellWidth = 0.1;  // the grid spacing of SPEC.md 4

std::string upsampled_cells(const std::map<std::pair<double, double>, double>& cells) {
  std::set<double> sigmas, alphas;
  for (const auto& [key, p] : cells) {
    sigmas.insert(key.first);
    alphas.insert(key.second);
  }
  std::string data;
  for (const double sigma : sigmas) {
    for (int i = 0; i < kCellPixels; ++i) {
      const double x = sigma - 0.5 * kCellWidth + (i + 0.5) * kCellWidth / kCellPixels;
      for (const double alpha : alphas) {
        const auto found = cells.find({sigma, alpha});
        const double p =
            found == cells.end() ? std::numeric_limits<double>::quiet_NaN() : found->second;
        for (int j = 0; j < kCellPixels; ++j) {
          const double y = alpha - 0.5 * kCellWidth + (j + 0.5) * kCellWidth / kCellPixels;
          data += num(x) + " " + num(y) + " " + num(p) + "\n";
        }
      }
      data += "\n";
    }
  }
  return data;
}

}  // namespace

std::optional<Figure> posterior_figure(const ResultSet& results) {
  const ExperimentResults* experiment = nullptr;
  for (const ExperimentResults& e : results.experiments) {
    if (e.snapshot_run) {
      experiment = &e;
      break;
    }
  }
  if (!experiment) return std::nullopt;
  const SnapshotRun& run = *experiment->snapshot_run;
  std::set<int> step_set;
  std::vector<std::string> methods;
  for (const SnapshotRecord& row : experiment->snapshots) {
    if (row.ai != run.ai || row.set != run.set) continue;
    step_set.insert(row.t);
    if (std::find(methods.begin(), methods.end(), row.method) == methods.end()) {
      methods.push_back(row.method);
    }
  }
  std::vector<int> steps(step_set.begin(), step_set.end());
  if (steps.size() > 5) steps.resize(5);
  std::vector<std::string> ordered;
  for (const std::string& method : results.methods) {
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) {
      ordered.push_back(method);
    }
  }
  methods = ordered;
  const auto truth =
      std::find_if(experiment->runs.begin(), experiment->runs.end(),
                   [&](const RunRecord& r) { return r.ai == run.ai && r.set == run.set; });

  Figure figure;
  figure.name = "fig02-posteriors";
  figure.title = "Fig. 2: consecutive posteriors and the task space";
  const int rows = static_cast<int>(methods.size());
  const int columns = static_cast<int>(steps.size());
  Canvas canvas;
  canvas.width = 1250;
  canvas.left = 250;
  canvas.right = 95;
  canvas.top = 60;
  canvas.bottom = 330;  // the task-space row sits below the heat maps
  canvas.horizontal_gap = 18;
  canvas.vertical_gap = 14;
  canvas.height = canvas.top + canvas.bottom + rows * 120 + (rows - 1) * canvas.vertical_gap;
  const PanelGrid heat = canvas.grid(rows, columns);
  std::string script = header(figure.name, canvas);
  script += viridis_palette();

  for (int r = 0; r < rows; ++r) {
    // One colour scale per method (row), so the five steps compare directly.
    double top = 0.0;
    for (const SnapshotRecord& row : experiment->snapshots) {
      if (row.ai == run.ai && row.set == run.set && row.method == methods[r] &&
          std::find(steps.begin(), steps.end(), row.t) != steps.end()) {
        top = std::max(top, row.probability);
      }
    }
    for (int c = 0; c < columns; ++c) {
      std::map<std::pair<double, double>, double> cells;
      for (const SnapshotRecord& row : experiment->snapshots) {
        if (row.ai == run.ai && row.set == run.set && row.method == methods[r] &&
            row.t == steps[c]) {
          cells[{row.sigma, row.alpha}] = row.probability;
        }
      }
      figure.data.push_back(
          {"post-" + std::to_string(r) + "-" + std::to_string(c) + ".dat", upsampled_cells(cells)});
      const std::string file = figure.data.back().name;
      // The true parameters of the controller that made this step.
      double true_sigma = truth != experiment->runs.end() ? truth->sigma : 0.0;
      double true_alpha = truth != experiment->runs.end() ? truth->alpha : 0.0;
      if (truth != experiment->runs.end() && steps[c] < run.trajectory.size() &&
          run.trajectory.transitions[steps[c]].controller == ControllerRole::kSecondary &&
          truth->secondary_alpha) {
        true_alpha = *truth->secondary_alpha;
      }
      const Box box = heat.panel(r, c);
      script += kPanelReset;
      if (r == 0 && c == 0) {
        script += figure_title("Fig. 2  Posteriors at five consecutive steps: " + experiment->name +
                               ", " + ai_label(run.ai) + ", set " + std::to_string(run.set));
      }
      script += place_panel(box);
      script +=
          "set xrange [0:1.4]\nset yrange [0:1]\nset cbrange [0:" + num(top > 0.0 ? top : 1.0) +
          "]\nset tics scale 0.5 font ',9'\n";
      script += "set xtics 0.2\nset ytics 0.2\n";
      if (r != rows - 1) script += "set format x ''\n";
      if (c != 0) script += "set format y ''\n";
      if (c == 0) {
        script += "set ylabel 'alpha' offset 1.5,0\n";
        script += "set label 902 " + gnuplot_quote(methods[r]) + " at screen 0.008, screen " +
                  screen(0.5 * (box.top + box.bottom)) + " left font ',9'\n";
      }
      if (r == 0) script += "set title 't = " + std::to_string(steps[c]) + "' offset 0,-0.6\n";
      if (r == rows - 1) script += "set xlabel 'sigma' offset 0,0.8\n";
      if (c == columns - 1) {
        script += "set colorbox user origin screen " + screen(box.right + 0.008) + ", screen " +
                  screen(box.bottom) + " size screen 0.01, screen " + screen(box.top - box.bottom) +
                  "\nset cbtics font ',8'\n";
      }
      script += "plot " + gnuplot_quote(file) + " using 1:2:3 with image notitle, '+' using (" +
                num(true_sigma) + "):(" + num(true_alpha) +
                ") every ::0::0 with points pt 4 ps 1.6 lw 2.5 lc rgb 'red' notitle\n";
    }
  }

  // Task space at the same steps: a window around the robot, equal scales on both axes.
  const Trajectory& trajectory = run.trajectory;
  Vec2 centre = Vec2::Zero();
  int counted = 0;
  for (const int t : steps) {
    if (t < trajectory.size()) {
      centre += trajectory.transitions[t].position;
      ++counted;
    }
  }
  if (counted > 0) centre /= counted;
  const double task_top = static_cast<double>(canvas.bottom - 90) / canvas.height;
  const double task_bottom = 70.0 / canvas.height;
  const PanelGrid task(
      1, columns, {heat.panel(0, 0).left, heat.panel(0, columns - 1).right, task_bottom, task_top},
      45.0 / canvas.width, 0.0);
  const Box first_box = task.panel(0, 0);
  const double pixel_width = (first_box.right - first_box.left) * canvas.width;
  const double pixel_height = (first_box.top - first_box.bottom) * canvas.height;
  const double half_height = 1.6;
  const double half_width = half_height * pixel_width / pixel_height;
  std::string path;
  if (!steps.empty()) {
    const int from = std::max(0, steps.front() - 40);
    const int to = std::min(trajectory.size() - 1, steps.back() + 40);
    for (int t = from; t <= to; ++t) {
      path += num(trajectory.transitions[t].position.x()) + " " +
              num(trajectory.transitions[t].position.y()) + "\n";
    }
  }
  figure.data.push_back({"path.dat", path});
  for (int c = 0; c < columns; ++c) {
    const int t = steps[c];
    const Box box = task.panel(0, c);
    script += kPanelReset + place_panel(box);
    script += "set xrange [" + num(centre.x() - half_width) + ":" + num(centre.x() + half_width) +
              "]\nset yrange [" + num(centre.y() - half_height) + ":" +
              num(centre.y() + half_height) + "]\nset tics scale 0.5 font ',9'\n";
    script += "set title 'task space, t = " + std::to_string(t) + "' offset 0,-0.6\n";
    script += "set xlabel 'x' offset 0,0.8\n";
    if (c == 0) script += "set ylabel 'y' offset 1.5,0\n";
    if (t >= trajectory.size()) {
      script += empty_panel("step beyond the trajectory", "");
      continue;
    }
    const Transition& step = trajectory.transitions[t];
    std::string obstacles;
    const Points& positions = trajectory.obstacles[t];
    for (Eigen::Index j = 0; j < positions.cols(); ++j) {
      obstacles += num(positions(0, j)) + " " + num(positions(1, j)) + "\n";
    }
    const std::string file = "obstacles-" + std::to_string(c) + ".dat";
    figure.data.push_back({file, obstacles});
    // The step itself (0.13) is 4% of the panel: drawn kStepArrowScale times longer so that
    // its direction can be seen.
    const Vec2 arrow_tip = step.position + kStepArrowScale * (step.next_position - step.position);
    script += "set arrow 1 from " + num(step.position.x()) + "," + num(step.position.y()) + " to " +
              num(arrow_tip.x()) + "," + num(arrow_tip.y()) +
              " head filled size screen 0.012,25 lw 2.5 lc rgb '#D62728' front\n";
    const Vec2 to_goal = step.goal - step.position;
    const bool goal_visible =
        std::abs(to_goal.x()) < half_width && std::abs(to_goal.y()) < half_height;
    if (goal_visible) {
      script += "set label 3 'G' at " + num(step.goal.x()) + "," + num(step.goal.y()) +
                " center front tc rgb '#009E73' font ',12'\n";
    } else {
      const Vec2 tip = step.position + 0.9 * to_goal.normalized();
      script += "set arrow 2 from " + num(step.position.x()) + "," + num(step.position.y()) +
                " to " + num(tip.x()) + "," + num(tip.y()) +
                " head filled size screen 0.006,20 lw 1.2 lc rgb '#009E73' front\n";
      script += "set label 3 'to G' at " + num(tip.x()) + "," + num(tip.y()) +
                " offset 0.5,0.5 front tc rgb '#009E73' font ',9'\n";
    }
    script += "set label 4 'R' at " + num(step.position.x()) + "," + num(step.position.y()) +
              " offset -1.2,-0.9 front font ',10'\n";
    script +=
        "set label 5 " +
        gnuplot_quote(step.controller == ControllerRole::kSecondary ? "secondary" : "primary") +
        " at graph 0.03, graph 0.06 left font ',9' tc rgb '#555555'\n";
    script += "plot " + gnuplot_quote(file) +
              " using 1:2:(0.5) with circles lc rgb '#999999' fs transparent solid 0.25 "
              "notitle, " +
              gnuplot_quote(file) +
              " using 1:2 with points pt 7 ps 0.5 lc rgb '#555555' notitle, 'path.dat' using "
              "1:2 with lines lw 1 lc rgb '#0072B2' notitle, '+' using (" +
              num(step.position.x()) + "):(" + num(step.position.y()) +
              ") every ::0::0 with points pt 7 ps 0.9 lc rgb 'black' notitle\n";
  }
  script += "unset multiplot\n";
  figure.script = script;
  std::string truth_text = "the true parameters (red squares)";
  if (truth != experiment->runs.end()) {
    truth_text += ": sigma = " + format_parameter(truth->sigma) +
                  ", alpha = " + format_parameter(truth->alpha);
    if (truth->secondary_alpha) {
      truth_text += " (secondary alpha " + format_parameter(*truth->secondary_alpha) +
                    " on the secondary controller's steps)";
    }
  }
  figure.caption =
      "Fig. 2. Top: the posterior over the 14 x 10 grid (snapshots.csv) of every method at " +
      std::to_string(steps.size()) + " consecutive steps of " + experiment->name + ", " +
      ai_label(run.ai) + ", obstacle set " + std::to_string(run.set) + ", with " + truth_text +
      "; one colour scale per row. Bottom: the task space at the same steps "
      "(trajectory.transitions.csv and trajectory.obstacles.csv): obstacles (grey, the circle "
      "is the 0.5 collision distance), the robot R with the direction of its observed step "
      "(red arrow, drawn 5 times the step's length), its "
      "path (blue) and the goal G or its direction.";
  return figure;
}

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
  const int ai_count = static_cast<int>(results.ais.size());
  const double slot = 0.8 / static_cast<double>(std::max<std::size_t>(methods.size(), 1));
  int file_index = 0;
  int clipped = 0;
  for (int r = 0; r < rows; ++r) {
    const ExperimentResults& experiment = results.experiments[r];
    // One y range for the row, so that its two controllers compare at a glance.
    std::vector<double> row_values;
    for (const std::string& subset : subsets) {
      for (const std::string& method : methods) {
        for (const int ai : results.ais) {
          const auto part = r2_values(experiment, ai, method, subset, predictor);
          row_values.insert(row_values.end(), part.begin(), part.end());
        }
      }
    }
    for (int c = 0; c < 2; ++c) {
      script += kPanelReset;
      if (r == 0 && c == 0) {
        script += figure_title(std::string(positive_only ? "Fig. 4" : "Fig. 3") + "  R-squared (" +
                               predictor + ", step vectors) per run" +
                               (positive_only ? ", range [0, 1]" : ""));
      }
      script += place_panel(grid.panel(r, c));
      script += "set title " + gnuplot_quote(experiment.name + ", " + subsets[c] + " controller") +
                " offset 0,-0.4\n";
      std::string xtics = "set xtics (";
      for (int k = 0; k < ai_count; ++k) {
        xtics += std::string(k ? ", " : "") + gnuplot_quote(ai_label(results.ais[k])) + " " +
                 std::to_string(k + 1);
      }
      script += xtics + ") scale 0\n";
      script += "set xrange [0.5:" + num(ai_count + 0.5) + "]\n";
      if (c == 0) script += "set ylabel 'R-squared'\n";
      std::vector<double> panel_values;
      for (const std::string& method : methods) {
        for (const int ai : results.ais) {
          const auto part = r2_values(experiment, ai, method, subsets[c], predictor);
          panel_values.insert(panel_values.end(), part.begin(), part.end());
        }
      }
      if (panel_values.empty()) {
        script += empty_panel("no steps by this controller", "set yrange [0:1]\n");
        continue;
      }
      const YRange range = r2_range(row_values, positive_only);
      const double floor = positive_only ? -1e300 : std::max(range.low, kR2Floor);
      script += range.command() + range.references();
      std::vector<std::string> plots;
      std::string medians;
      for (std::size_t m = 0; m < methods.size(); ++m) {
        std::string data;
        std::string below;
        for (int k = 0; k < ai_count; ++k) {
          const std::vector<double> values =
              r2_values(experiment, results.ais[k], methods[m], subsets[c], predictor);
          const double centre = (k + 1) - 0.4 + (static_cast<double>(m) + 0.5) * slot;
          for (std::size_t i = 0; i < values.size(); ++i) {
            const double spread =
                values.size() > 1
                    ? static_cast<double>(i) / static_cast<double>(values.size() - 1) - 0.5
                    : 0.0;
            const std::string x = num(centre + 0.6 * slot * spread);
            if (values[i] < floor) {
              below += x + " " + num(floor) + "\n";
              ++clipped;
            } else {
              data += x + " " + num(values[i]) + "\n";
            }
          }
          if (!values.empty()) {
            medians += num(centre - 0.45 * slot) + " " + num(std::max(median(values), floor)) +
                       " " + num(0.9 * slot) + " 0\n";
          }
        }
        const std::size_t colour = index_of(results.methods, methods[m]);
        if (!data.empty()) {
          plots.push_back(add_data_file(figure, name, file_index, data) + " using 1:2 notitle " +
                          style_of(SeriesStyle::kPoints, colour));
        }
        if (!below.empty()) {
          plots.push_back(add_data_file(figure, name, file_index, below) +
                          " using 1:2 notitle with points pt 10 ps 0.8 lc rgb " +
                          gnuplot_quote(method_color(colour)));
        }
      }
      plots.push_back(add_data_file(figure, name, file_index, medians) +
                      " using 1:2:3:4 with vectors nohead lw 1.5 lc rgb 'black' notitle");
      script += "plot " + join(plots) + "\n";
    }
  }
  script += legend(methods, results.methods, SeriesStyle::kPoints, canvas,
                   ", NaN title 'median' with lines lw 1.5 lc rgb 'black'");
  script += "unset multiplot\n";
  figure.script = script;
  figure.title =
      std::string(positive_only ? "Fig. 4" : "Fig. 3") + ": R-squared (" + predictor + ") per run";
  figure.caption =
      std::string(positive_only
                      ? "Fig. 4. As Fig. 3, drawn on [0, 1] only (the study's Fig. 4)"
                      : "Fig. " + std::string(predictor == kMainPredictor ? "3" : "3 (variant)") +
                            ". R-squared") +
      (positive_only ? "" : " of the " + predictor + " predictor on step vectors (r2.csv)") +
      ": one point per run, grouped by AI and coloured by method, black bars at the medians; "
      "rows are experiments (one y range per row), columns the controller whose steps are "
      "scored; dashed lines at 0 "
      "and 0.5." +
      (positive_only ? std::string(" Runs below 0 are off the chart.")
       : clipped > 0
           ? " " + std::to_string(clipped) + " values below " + format_fixed(kR2Floor, 0) +
                 " are drawn at the bottom of their panel as open triangles."
           : std::string());
  return figure;
}

// ---- Figure 5 ----------------------------------------------------------------------------

namespace {

// Faceted figure of experiments (rows) x AIs (columns) with one series per method.
struct FacetFigure {
  const ResultSet& results;
  Canvas canvas;
  PanelGrid grid;
  std::string script;

  FacetFigure(const ResultSet& set, const std::string& name, int panel_height, int methods)
      : results(set),
        canvas(make_canvas(set, panel_height, methods)),
        grid(canvas.grid(static_cast<int>(set.experiments.size()),
                         static_cast<int>(set.ais.size()))) {
    script = header(name, canvas);
  }

  static Canvas make_canvas(const ResultSet& set, int panel_height, int methods) {
    Canvas canvas;
    const int rows = static_cast<int>(set.experiments.size());
    canvas.horizontal_gap = 50;
    canvas.bottom = static_cast<int>(kAxisBand) + 14 + 18 * ((methods + 3) / 4);
    canvas.height =
        canvas.top + canvas.bottom + rows * panel_height + (rows - 1) * canvas.vertical_gap;
    return canvas;
  }

  // Starts panel (r, c): reset, placement, title and axis labels on the outer panels.
  void begin_panel(int r, int c, const std::string& title, const std::string& xlabel,
                   const std::string& ylabel) {
    script += kPanelReset;
    if (r == 0 && c == 0) script += figure_title(title);
    script += place_panel(grid.panel(r, c));
    script += "set title " +
              gnuplot_quote(results.experiments[r].name + ", " + ai_label(results.ais[c])) +
              " offset 0,-0.4\n";
    if (r == grid.rows() - 1) script += "set xlabel " + gnuplot_quote(xlabel) + " offset 0,0.5\n";
    if (c == 0) script += "set ylabel " + gnuplot_quote(ylabel) + "\n";
  }

  // Every panel in turn, row by row: begin_panel, then draw(r, c) adds the rest and plots.
  template <typename Draw>
  void draw_panels(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                   Draw draw) {
    for (std::size_t r = 0; r < results.experiments.size(); ++r) {
      for (std::size_t c = 0; c < results.ais.size(); ++c) {
        begin_panel(static_cast<int>(r), static_cast<int>(c), title, xlabel, ylabel);
        draw(r, c);
      }
    }
  }

  void plot(const std::vector<std::string>& plots, const std::string& ranges) {
    if (plots.empty()) {
      script += empty_panel("no data", ranges);
      return;
    }
    script += ranges + "plot " + join(plots) + "\n";
  }

  // The legend band under the panels and the end of the script.
  std::string finish(const std::vector<std::string>& methods, SeriesStyle style) {
    script += legend(methods, results.methods, style, canvas);
    script += "unset multiplot\n";
    return script;
  }
};

}  // namespace

Figure share_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig05-r2-vs-primary-share";
  figure.title = "Fig. 5: R-squared against the share of primary control";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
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
        std::vector<double> panel_values;
        for (const std::string& method : methods) {
          const SharePoints points =
              r2_against_share(experiment, results.ais[c], method, "all", kMainPredictor);
          panel_values.insert(panel_values.end(), points.r2.begin(), points.r2.end());
        }
        const YRange range = r2_range(panel_values, false);
        const double floor = std::max(range.low, kR2Floor);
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
                          style_of(SeriesStyle::kPoints, index_of(results.methods, method)));
        }
        facets.plot(plots, ranges + range.command());
      });
  figure.script = facets.finish(methods, SeriesStyle::kPoints);
  figure.caption =
      "Fig. 5. R-squared of the " + std::string(kMainPredictor) +
      " predictor over all steps of a run against the share of the run's steps made by the "
      "primary controller (runs.csv), one point per run and method; rows are experiments, "
      "columns AIs (values below " +
      format_fixed(kR2Floor, 0) + " drawn at " + format_fixed(kR2Floor, 0) +
      "). Without a secondary controller every run sits at 100%.";
  return figure;
}

// ---- Figures 6-7 -------------------------------------------------------------------------

Figure epsilon_log_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig06-epsilon-log";
  figure.title = "Fig. 6: posterior predictive over epsilon (log scale)";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
  facets.draw_panels(
      "Fig. 6  Posterior predictive distribution over epsilon, all steps", "epsilon (degrees)",
      "probability", [&](std::size_t r, std::size_t c) {
        facets.script += "set logscale y\nset format y '1e%L'\nset xtics 30\n";
        std::vector<std::string> plots;
        // The axis ends where the data end, but not below kEpsilonFloor: the likelihood
        // posterior reaches 1e-300, which would squash every other method into the top row.
        double smallest = 1.0;
        for (const std::string& method : methods) {
          const std::vector<double> pooled =
              pooled_epsilon(epsilon_rows(results.experiments[r], results.ais[c], method, "all"));
          if (pooled.empty()) continue;
          std::string data;
          for (std::size_t eps = 0; eps < pooled.size(); ++eps) {
            if (pooled[eps] > 0.0) smallest = std::min(smallest, pooled[eps]);
            data +=
                std::to_string(eps) + " " + (pooled[eps] > 0.0 ? num(pooled[eps]) : "NaN") + "\n";
          }
          plots.push_back(add_data_file(figure, "eps", file_index, data) + " using 1:2 notitle " +
                          style_of(SeriesStyle::kLines, index_of(results.methods, method)));
        }
        const double floor =
            std::pow(10.0, std::floor(std::log10(std::max(smallest, kEpsilonFloor))));
        facets.plot(plots, "set xrange [0:180]\nset yrange [" + num(floor) + ":1]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 6. The posterior predictive distribution over epsilon, the angle between the "
      "observed step and the step a posterior draw predicts (epsilon.csv, SPEC.md 5), averaged "
      "over every step of every run (runs weighted by their steps); log scale, so bins with "
      "zero probability are gaps; each axis ends at the decade below its smallest value, but "
      "not below 1e-12 (the likelihood posterior's tails reach 1e-300 and are cut there).";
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
                          " using 1:2:3 notitle " +
                          style_of(SeriesStyle::kBoxes, index_of(results.methods, methods[m])));
        }
        facets.plot(plots, "set xrange [-0.5:4.5]\nset yrange [0:*]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kBoxes);
  figure.caption =
      "Fig. 7. The same distributions as Fig. 6, summed over 2-degree bins starting at zero "
      "(0-1, 2-3, ..., 8-9 degrees; linear scale).";
  return figure;
}

// ---- Figures 8-9 -------------------------------------------------------------------------

Figure entropy_histogram_figure(const ResultSet& results) {
  Figure figure;
  figure.name = "fig08-entropy-histograms";
  figure.title = "Fig. 8: histograms of posterior entropy";
  const std::vector<std::string> methods = posterior_methods(results);
  FacetFigure facets(results, figure.name, 190, static_cast<int>(methods.size()));
  int file_index = 0;
  facets.draw_panels(
      "Fig. 8  Entropy of every posterior (0.1-bit bins), all steps", "entropy (bits)",
      "share of steps", [&](std::size_t r, std::size_t c) {
        facets.script += "set logscale y\nset format y '1e%L'\nset xtics 1\n";
        facets.script += "set arrow 12 from first " + num(kMaxEntropyBits) + ", graph 0 to first " +
                         num(kMaxEntropyBits) + ", graph 1 nohead dt 2 lc rgb '#999999' back\n";
        std::vector<std::string> plots;
        std::size_t lowest_bin = 71;
        for (const std::string& method : methods) {
          const std::vector<double> histogram = pooled_entropy_histogram(
              entropy_rows(results.experiments[r], results.ais[c], method, "all"));
          if (histogram.empty()) continue;
          std::string data;
          for (std::size_t k = 0; k < histogram.size(); ++k) {
            data += num(0.1 * static_cast<double>(k) + 0.05) + " " +
                    (histogram[k] > 0.0 ? num(histogram[k]) : "NaN") + "\n";
          }
          plots.push_back(add_data_file(figure, "entropy", file_index, data) +
                          " using 1:2 notitle with histeps lw 1.1 lc rgb " +
                          gnuplot_quote(method_color(index_of(results.methods, method))));
          // Zoom where the mass is: from the lowest bin holding 1% of any method's steps.
          for (std::size_t k = 0; k < histogram.size(); ++k) {
            if (histogram[k] >= kEntropyZoomShare) {
              lowest_bin = std::min(lowest_bin, k);
              break;
            }
          }
        }
        const double from = std::min(
            6.5,
            0.5 * std::floor(0.2 * static_cast<double>(std::min<std::size_t>(lowest_bin, 71))));
        facets.plot(plots, "set xrange [" + num(from) + ":7.3]\nset xtics " +
                               (from >= 5.0 ? "0.5" : "1") + "\nset yrange [1e-4:1]\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 8. Histograms of the posterior entropy of every step (entropy.csv, h0..h71, "
      "0.1-bit bins) pooled over the runs, as a share of the steps on a log scale; the dashed "
      "line marks the maximum log2 140 = 7.129 bits of a uniform posterior. Each panel starts "
      "at the half bit below the lowest bin that holds 1% of some method's steps, where the "
      "mass is; shares below 1e-4 are off the chart.";
  return figure;
}

int entropy_series_block(int steps) { return std::max(1, (steps + 199) / 200); }

std::optional<Figure> entropy_series_figure(const ResultSet& results) {
  int longest = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const StepSeries& series : experiment.step_series) {
      longest = std::max(longest, static_cast<int>(series.steps.size()));
    }
  }
  if (longest == 0) return std::nullopt;
  const int block = entropy_series_block(longest);
  // About four labelled ticks per panel, at a round step.
  int tick_step = 1;
  for (const int step : {1, 2, 5, 10, 20, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10000}) {
    tick_step = step;
    if (longest / step <= 4) break;
  }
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
          // Primary stretches are averaged over blocks (the SVG stays small); a block never
          // crosses a change of controller, and secondary steps are drawn one by one, so the
          // 10-step engagements keep their shape.
          std::string data;
          const std::vector<StepEntropy>& steps = series->steps;
          for (std::size_t start = 0; start < steps.size();) {
            std::size_t end = start + 1;
            if (!steps[start].secondary) {
              while (end < steps.size() && end - start < static_cast<std::size_t>(block) &&
                     !steps[end].secondary) {
                ++end;
              }
            }
            double sum = 0.0;
            for (std::size_t k = start; k < end; ++k) sum += steps[k].entropy;
            const double t = 0.5 * (steps[start].t + steps[end - 1].t);
            data += num(t) + " " + num(sum / static_cast<double>(end - start)) + "\n";
            start = end;
          }
          if (shading.empty()) {
            // Grey bands where the secondary controller decides (the same for every method).
            int object = 100;
            for (std::size_t k = 0; k < steps.size(); ++k) {
              if (!steps[k].secondary || (k > 0 && steps[k - 1].secondary)) continue;
              std::size_t end = k;
              while (end + 1 < steps.size() && steps[end + 1].secondary) ++end;
              shading += "set object " + std::to_string(object++) + " rect from first " +
                         num(steps[k].t - 0.5) + ", graph 0 to first " + num(steps[end].t + 0.5) +
                         ", graph 1 fc rgb '#cccccc' fs solid 0.7 noborder behind\n";
            }
            if (shading.empty()) shading = "# no secondary steps\n";
          }
          plots.push_back(add_data_file(figure, "series", file_index, data) +
                          " using 1:2 notitle " +
                          style_of(SeriesStyle::kLines, index_of(results.methods, method)));
        }
        facets.plot(plots, shading +
                               "set yrange [0:7.4]\nset xrange [0:" + std::to_string(longest) +
                               "]\nset xtics " + std::to_string(tick_step) + "\n");
      });
  figure.script = facets.finish(methods, SeriesStyle::kLines);
  figure.caption =
      "Fig. 9. Posterior entropy at every step of the first run (obstacle set) of "
      "each AI (runs/<run>/steps/<method>.csv, column entropy)" +
      std::string(block > 1 ? "; the primary controller's stretches are averaged over blocks of "
                              "at most " +
                                  std::to_string(block) +
                                  " consecutive steps to keep the figure small, the secondary "
                                  "controller's steps (grey bands) are drawn one by one"
                            : "; grey bands mark the secondary controller's steps") +
      ". The maximum is 7.129 bits.";
  return figure;
}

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
  if (std::optional<Figure> figure = bandwidth_figure(results)) figures.push_back(*figure);
  return figures;
}

const Figure* find_figure(const std::vector<Figure>& figures, const std::string& name) {
  for (const Figure& figure : figures) {
    if (figure.name == name) return &figure;
  }
  return nullptr;
}

}  // namespace abcirl::report
