// Figs. 1-2: the fields of the model and the posteriors at a few steps.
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
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace figure_layout;

namespace {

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
          "Fig. 1  Fields of docs/model.md 2: goal at the origin, "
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
      "Fig. 1. The fields of docs/model.md 2 for sigma = " + format_parameter(options.sigma) +
      ", alpha = " + format_parameter(options.alpha) +
      ": a goal at the origin (red cross) and eight stationary obstacles (white circles) at "
      "distance " +
      format_parameter(options.obstacle_radius) +
      " around it. The controllers move towards low values of the sum (right); the repulsion "
      "is the Gaussian density that docs/model.md reads the study's printed formula as.";
  return figure;
}

// ---- Figure 2 ----------------------------------------------------------------------------

namespace {

// A posterior on its 0.1 x 0.1 grid cells as an image of kCellPixels^2 points per cell:
// gnuplot embeds `with image` as a PNG of the data's size, and a viewer that smooths a
// 14 x 10 image when scaling it up would blur the cells; 8 x 8 points per cell keep them sharp
// with a far smaller file than one polygon per cell.
constexpr int kCellPixels = 8;
constexpr double kCellWidth = 0.1;  // the grid spacing of docs/model.md 4
// The lowest probability Fig. 2 tells apart.
constexpr double kPosteriorFloor = 1e-4;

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

namespace {

// The snapshot run of Fig. 2: its methods in the report's order, its first five snapshot steps
// and its row of runs.csv (the truth).
struct PosteriorSelection {
  const ExperimentResults* experiment = nullptr;
  const SnapshotRun* run = nullptr;
  const RunRecord* truth = nullptr;
  std::vector<std::string> methods;
  std::vector<int> steps;
};

std::optional<PosteriorSelection> posterior_selection(const ResultSet& results) {
  PosteriorSelection selection;
  for (const ExperimentResults& e : results.experiments) {
    if (e.snapshot_run) {
      selection.experiment = &e;
      break;
    }
  }
  if (!selection.experiment) return std::nullopt;
  const ExperimentResults& experiment = *selection.experiment;
  const SnapshotRun& run = *experiment.snapshot_run;
  selection.run = &run;
  std::set<int> step_set;
  std::vector<std::string> methods;
  for (const SnapshotRecord& row : experiment.snapshots) {
    if (row.ai != run.ai || row.set != run.set) continue;
    step_set.insert(row.t);
    if (std::find(methods.begin(), methods.end(), row.method) == methods.end()) {
      methods.push_back(row.method);
    }
  }
  selection.steps.assign(step_set.begin(), step_set.end());
  if (selection.steps.size() > 5) selection.steps.resize(5);
  for (const std::string& method : results.methods) {
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) {
      selection.methods.push_back(method);
    }
  }
  const auto truth =
      std::find_if(experiment.runs.begin(), experiment.runs.end(),
                   [&](const RunRecord& r) { return r.ai == run.ai && r.set == run.set; });
  if (truth != experiment.runs.end()) selection.truth = &*truth;
  return selection;
}

// The true parameters of the controller that made step t (the secondary's alpha on its steps).
std::pair<double, double> true_parameters_at(const PosteriorSelection& selection, int t) {
  if (!selection.truth) return {0.0, 0.0};
  const RunRecord& truth = *selection.truth;
  const Trajectory& trajectory = selection.run->trajectory;
  double alpha = truth.alpha;
  if (t < trajectory.size() && trajectory.transitions[t].controller == ControllerRole::kSecondary &&
      truth.secondary_alpha) {
    alpha = *truth.secondary_alpha;
  }
  return {truth.sigma, alpha};
}

// One heat map of Fig. 2: method r at step c. One colour scale for every panel, logarithmic from
// kPosteriorFloor to 1: a flat posterior (1/140 per cell) and a peaked one compare on the same
// colours.
std::string posterior_panel(const ResultSet& results, const PosteriorSelection& selection,
                            const PanelGrid& heat, int r, int c, Figure& figure) {
  const ExperimentResults& experiment = *selection.experiment;
  const SnapshotRun& run = *selection.run;
  const int rows = static_cast<int>(selection.methods.size());
  const int columns = static_cast<int>(selection.steps.size());
  const int step = selection.steps[c];
  std::map<std::pair<double, double>, double> cells;
  for (const SnapshotRecord& row : experiment.snapshots) {
    if (row.ai == run.ai && row.set == run.set && row.method == selection.methods[r] &&
        row.t == step) {
      cells[{row.sigma, row.alpha}] = std::max(row.probability, kPosteriorFloor);
    }
  }
  figure.data.push_back(
      {"post-" + std::to_string(r) + "-" + std::to_string(c) + ".dat", upsampled_cells(cells)});
  const std::string file = figure.data.back().name;
  const auto [true_sigma, true_alpha] = true_parameters_at(selection, step);
  const Box box = heat.panel(r, c);
  std::string script = kPanelReset;
  if (r == 0 && c == 0) {
    script += figure_title("Fig. 2  Posteriors at five consecutive steps: " + experiment.name +
                           ", " + ai_label(run.ai) + ", set " + std::to_string(run.set));
  }
  script += place_panel(box);
  script += "set xrange [0:1.4]\nset yrange [0:1]\nset logscale cb\nset cbrange [" +
            num(kPosteriorFloor) + ":1]\nset tics scale 0.5 font ',9'\n";
  script += "set xtics 0.2\nset ytics 0.2\n";
  if (r != rows - 1) script += "set format x ''\n";
  if (c != 0) script += "set format y ''\n";
  if (c == 0) {
    script += "set ylabel 'alpha' offset 1.5,0\n";
    script += "set label 902 " + gnuplot_quote(method_alias(results, selection.methods[r])) +
              " at screen 0.008, screen " + screen(0.5 * (box.top + box.bottom)) +
              " left font ',9'\n";
  }
  if (r == 0) script += "set title 't = " + std::to_string(step) + "' offset 0,-0.6\n";
  if (r == rows - 1) script += "set xlabel 'sigma' offset 0,0.8\n";
  if (c == columns - 1 && r == 0) {
    // The one colour bar, beside the whole block of heat maps.
    const double block_bottom = heat.panel(rows - 1, c).bottom;
    script += "set colorbox user origin screen " + screen(box.right + 0.008) + ", screen " +
              screen(block_bottom) + " size screen 0.012, screen " +
              screen(box.top - block_bottom) +
              "\nset cbtics font ',8'\nset format cb '1e%L'\nset cblabel 'probability' "
              "font ',9'\n";
  }
  script += "plot " + gnuplot_quote(file) + " using 1:2:3 with image notitle, '+' using (" +
            num(true_sigma) + "):(" + num(true_alpha) +
            ") every ::0::0 with points pt 4 ps 1.6 lw 2.5 lc rgb 'red' notitle\n";
  return script;
}

// The task-space window of Fig. 2's bottom row: centred on the robot's mean position over the
// shown steps, with equal scales on both axes.
struct TaskWindow {
  Vec2 centre = Vec2::Zero();
  double half_width = 0.0;
  double half_height = 1.6;

  bool contains(double x, double y) const {
    return std::abs(x - centre.x()) <= half_width && std::abs(y - centre.y()) <= half_height;
  }
};

TaskWindow task_window(const Trajectory& trajectory, const std::vector<int>& steps,
                       const Box& first_box, const Canvas& canvas) {
  TaskWindow window;
  int counted = 0;
  for (const int t : steps) {
    if (t < trajectory.size()) {
      window.centre += trajectory.transitions[t].position;
      ++counted;
    }
  }
  if (counted > 0) window.centre /= counted;
  const double pixel_width = (first_box.right - first_box.left) * canvas.width;
  const double pixel_height = (first_box.top - first_box.bottom) * canvas.height;
  window.half_width = window.half_height * pixel_width / pixel_height;
  return window;
}

// The robot's path from 40 steps before the first shown step to 40 after the last; only the
// part inside the window, since points outside it would lie off the axes.
std::string task_path(const Trajectory& trajectory, const std::vector<int>& steps,
                      const TaskWindow& window) {
  std::string path;
  if (steps.empty()) return path;
  const int from = std::max(0, steps.front() - 40);
  const int to = std::min(trajectory.size() - 1, steps.back() + 40);
  for (int t = from; t <= to; ++t) {
    const Vec2& p = trajectory.transitions[t].position;
    path += window.contains(p.x(), p.y()) ? num(p.x()) + " " + num(p.y()) + "\n"
                                          : std::string("NaN NaN\n");
  }
  return path;
}

// The goal of a step: its letter when inside the window, else an arrow towards it.
std::string goal_marks(const Transition& step, const TaskWindow& window) {
  const Vec2 to_goal = step.goal - step.position;
  if (std::abs(to_goal.x()) < window.half_width && std::abs(to_goal.y()) < window.half_height) {
    return "set label 3 'G' at " + num(step.goal.x()) + "," + num(step.goal.y()) +
           " center front tc rgb '#009E73' font ',12'\n";
  }
  const Vec2 tip = step.position + 0.9 * to_goal.normalized();
  return "set arrow 2 from " + num(step.position.x()) + "," + num(step.position.y()) + " to " +
         num(tip.x()) + "," + num(tip.y()) +
         " head filled size screen 0.006,20 lw 1.2 lc rgb '#009E73' front\n" +
         "set label 3 'to G' at " + num(tip.x()) + "," + num(tip.y()) +
         " offset 0.5,0.5 front tc rgb '#009E73' font ',9'\n";
}

// One task-space panel of Fig. 2 at step t: obstacles in the window, the robot with its
// observed step, the goal and the path.
std::string task_panel(const Trajectory& trajectory, int t, int c, const Box& box,
                       const TaskWindow& window, Figure& figure) {
  std::string script = kPanelReset + place_panel(box);
  script += "set xrange [" + num(window.centre.x() - window.half_width) + ":" +
            num(window.centre.x() + window.half_width) + "]\nset yrange [" +
            num(window.centre.y() - window.half_height) + ":" +
            num(window.centre.y() + window.half_height) + "]\nset tics scale 0.5 font ',9'\n";
  script += "set title 'task space, t = " + std::to_string(t) + "' offset 0,-0.6\n";
  script += "set xlabel 'x' offset 0,0.8\n";
  if (c == 0) script += "set ylabel 'y' offset 1.5,0\n";
  if (t >= trajectory.size()) return script + empty_panel("step beyond the trajectory", "");
  const Transition& step = trajectory.transitions[t];
  std::string obstacles;
  const Points& positions = trajectory.obstacles[t];
  for (Eigen::Index j = 0; j < positions.cols(); ++j) {
    if (std::abs(positions(0, j) - window.centre.x()) > window.half_width ||
        std::abs(positions(1, j) - window.centre.y()) > window.half_height) {
      continue;  // off the window
    }
    obstacles += num(positions(0, j)) + " " + num(positions(1, j)) + "\n";
  }
  if (obstacles.empty()) obstacles = "NaN NaN\n";
  const std::string file = "obstacles-" + std::to_string(c) + ".dat";
  figure.data.push_back({file, obstacles});
  // The step itself (0.13) is 4% of the panel: drawn kStepArrowScale times longer so that
  // its direction can be seen.
  const Vec2 arrow_tip = step.position + kStepArrowScale * (step.next_position - step.position);
  script += "set arrow 1 from " + num(step.position.x()) + "," + num(step.position.y()) + " to " +
            num(arrow_tip.x()) + "," + num(arrow_tip.y()) +
            " head filled size screen 0.012,25 lw 2.5 lc rgb '#D62728' front\n";
  script += goal_marks(step, window);
  script += "set label 4 'R' at " + num(step.position.x()) + "," + num(step.position.y()) +
            " offset -1.2,-0.9 front font ',10'\n";
  script += "set label 5 " +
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
  return script;
}

std::string posterior_caption(const PosteriorSelection& selection) {
  std::string truth_text = "the true parameters (red squares)";
  if (const RunRecord* truth = selection.truth) {
    truth_text += ": sigma = " + format_parameter(truth->sigma) +
                  ", alpha = " + format_parameter(truth->alpha);
    if (truth->secondary_alpha) {
      truth_text += " (secondary alpha " + format_parameter(*truth->secondary_alpha) +
                    " on the secondary controller's steps)";
    }
  }
  return "Fig. 2. Top: the posterior over the 14 x 10 grid (snapshots.csv) of every method "
         "(rows, by the aliases of the tables) at " +
         std::to_string(selection.steps.size()) + " consecutive steps of " +
         selection.experiment->name + ", " + ai_label(selection.run->ai) + ", obstacle set " +
         std::to_string(selection.run->set) + ", with " + truth_text +
         "; one logarithmic colour scale for every panel (probabilities below 1e-4 drawn at "
         "1e-4). Bottom: the task space at the same steps "
         "(trajectory.transitions.csv and trajectory.obstacles.csv): obstacles (grey, the circle "
         "is the 0.5 collision distance), the robot R with the direction of its observed step "
         "(red arrow, drawn 5 times the step's length), its "
         "path (blue) and the goal G or its direction.";
}

}  // namespace

std::optional<Figure> posterior_figure(const ResultSet& results) {
  const std::optional<PosteriorSelection> selection = posterior_selection(results);
  if (!selection) return std::nullopt;
  Figure figure;
  figure.name = "fig02-posteriors";
  figure.title = "Fig. 2: consecutive posteriors and the task space";
  const int rows = static_cast<int>(selection->methods.size());
  const int columns = static_cast<int>(selection->steps.size());
  Canvas canvas;
  canvas.width = 1250;
  canvas.left = 150;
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
    for (int c = 0; c < columns; ++c)
      script += posterior_panel(results, *selection, heat, r, c, figure);
  }
  // Task space at the same steps, below the heat maps.
  const Trajectory& trajectory = selection->run->trajectory;
  const double task_top = static_cast<double>(canvas.bottom - 90) / canvas.height;
  const double task_bottom = 70.0 / canvas.height;
  const PanelGrid task(
      1, columns, {heat.panel(0, 0).left, heat.panel(0, columns - 1).right, task_bottom, task_top},
      45.0 / canvas.width, 0.0);
  const TaskWindow window = task_window(trajectory, selection->steps, task.panel(0, 0), canvas);
  figure.data.push_back({"path.dat", task_path(trajectory, selection->steps, window)});
  for (int c = 0; c < columns; ++c) {
    script += task_panel(trajectory, selection->steps[c], c, task.panel(0, c), window, figure);
  }
  script += "unset multiplot\n";
  figure.script = script;
  figure.caption = posterior_caption(*selection);
  return figure;
}

}  // namespace abcirl::report
