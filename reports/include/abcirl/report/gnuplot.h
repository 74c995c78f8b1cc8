#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/core/temporary_folder.h>

namespace abcirl::report {

/// A data file a gnuplot script reads, by a name relative to the working folder.
struct DataFile {
  std::string name;
  std::string content;
};

/// One figure: a gnuplot script that writes `<name>.svg` into its working folder, the data
/// it reads, and the text the report shows with it.
struct Figure {
  std::string name;     ///< file stem, e.g. "fig03-r2"
  std::string title;    ///< alt text of the image link
  std::string caption;  ///< Markdown shown under it
  std::string script;
  std::vector<DataFile> data;
};

/// Runs gnuplot on figures, each in its own subfolder of a temporary folder, so that scripts
/// and data never land in reports/.
class GnuplotRenderer {
 public:
  /// `gnuplot` is the program to run (a name on PATH or a path).
  explicit GnuplotRenderer(std::string gnuplot);

  /// Throws UsageError naming the --gnuplot value when the program cannot be run
  /// (`gnuplot --version` fails).
  void check_available() const;

  /// Writes the figure's script and data, runs gnuplot, and returns the SVG text. Throws
  /// std::runtime_error with gnuplot's messages when it fails or the output is not an SVG
  /// document.
  std::string render(const Figure& figure) const;

 private:
  std::string gnuplot_;
  TemporaryFolder folder_;
};

/// True when `text` starts with an XML declaration or an <svg> tag and ends with </svg>.
bool looks_like_svg(const std::string& text);

/// `text` as a gnuplot single-quoted string ('' inside stands for ').
std::string gnuplot_quote(const std::string& text);

/// `text` quoted for /bin/sh.
std::string shell_quote(const std::string& text);

/// The SVG terminal line every figure uses: a fixed size in pixels and a fixed font, so the
/// output depends on nothing but the data.
std::string svg_terminal(int width, int height, int font_size = 11);

/// Colour of the k-th method (0-based), from a fixed palette that repeats after 10.
std::string method_color(std::size_t index);

/// A rectangle in screen coordinates (0..1 across the canvas; y upwards, as gnuplot has it).
struct Box {
  double left = 0.0, right = 1.0, bottom = 0.0, top = 1.0;
};

/// Regular rows x columns of plot areas inside `area`, with gaps (screen units) between them
/// for tick labels and titles. Returns the plot area of (row, column), row 0 at the top.
class PanelGrid {
 public:
  PanelGrid(int rows, int columns, Box area, double horizontal_gap, double vertical_gap);
  Box panel(int row, int column) const;
  int rows() const { return rows_; }
  int columns() const { return columns_; }

 private:
  int rows_, columns_;
  Box area_;
  double horizontal_gap_, vertical_gap_;
};

/// gnuplot commands that make the next plot fill `box` exactly (margins at screen
/// positions), so that panels line up whatever their tick labels are.
std::string place_panel(const Box& box);

}  // namespace abcirl::report
