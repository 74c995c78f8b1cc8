#pragma once

// The shared layout of the report's gnuplot figures (one file per figure family:
// figures_model.cpp, figures_r2.cpp, figures_epsilon.cpp, figures_entropy.cpp); internal to
// reports/.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <abcirl/core/format.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/markdown.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report::figure_layout {

// ---- Script helpers ----------------------------------------------------------------------

// Numbers in data files: 8 significant digits are far below a pixel and keep files small.
inline std::string num(double value) {
  if (!std::isfinite(value)) return "NaN";
  return format_significant(value, 8);
}

// Screen coordinates in scripts: four decimals are a tenth of a pixel.
inline std::string screen(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  return buffer;
}

// Clears what one panel set so that the next starts from the same state.
inline const char* const kPanelReset =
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

inline std::string header(const std::string& name, const Canvas& canvas) {
  return svg_terminal(canvas.width, canvas.height) + "set output " + gnuplot_quote(name + ".svg") +
         "\nset datafile missing 'NaN'\nset multiplot\n";
}

// A centred title across the top of the canvas (drawn with the first panel only).
inline std::string figure_title(const std::string& title) {
  return "set label 900 " + gnuplot_quote(title) +
         " at screen 0.5, screen 0.985 center front font 'Helvetica,13'\n";
}

// How a method's series looks in a figure and in its legend.
enum class SeriesStyle { kPoints, kLines, kBoxes };

inline std::string style_of(SeriesStyle style, std::size_t method_index) {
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
inline std::string legend(const std::vector<std::string>& methods,
                          const std::vector<std::string>& all, SeriesStyle style,
                          const Canvas& canvas, const std::string& extra = "") {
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

inline std::size_t index_of(const std::vector<std::string>& list, const std::string& value) {
  return static_cast<std::size_t>(std::find(list.begin(), list.end(), value) - list.begin());
}

inline std::string ai_label(int ai) { return "AI " + std::to_string(ai); }

// A horizontal reference line at y = value across the panel.
inline std::string reference_line(double value, int tag) {
  return "set arrow " + std::to_string(tag) + " from graph 0, first " + num(value) +
         " to graph 1, first " + num(value) + " nohead dt 2 lc rgb '#999999' back\n";
}

inline std::string empty_panel(const std::string& note, const std::string& ranges) {
  return ranges + "set label 901 " + gnuplot_quote(note) +
         " at graph 0.5, graph 0.5 center tc rgb '#777777'\nplot NaN notitle\n";
}

// Adds `data` to the figure as "<prefix>-<k>.dat", k = 0, 1, ... counted by `file_index`, and
// returns the file's name quoted for the script.
inline std::string add_data_file(Figure& figure, const std::string& prefix, int& file_index,
                                 std::string data) {
  const std::string file = prefix + "-" + std::to_string(file_index++) + ".dat";
  figure.data.push_back({file, std::move(data)});
  return gnuplot_quote(file);
}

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

}  // namespace abcirl::report::figure_layout
