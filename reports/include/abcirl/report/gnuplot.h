#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/results/method_description.h>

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

/// Runs gnuplot on figures, each in its own subfolder of a work folder, so that scripts and
/// data never land beside the report. The work folder is a temporary of this process inside
/// `work_parent` (the report's output folder), named as AtomicFile's temporaries are
/// (core/atomic_file.h): removed when the renderer goes away, also after SIGINT or SIGTERM, and,
/// after SIGKILL, by the next report (remove_stale_partials()), never left in the system's
/// temporary folder.
class GnuplotRenderer {
 public:
  /// `gnuplot` is the program to run: a name on PATH, or a path, made absolute here so that
  /// the figures, rendered from their own folders, run the same program.
  GnuplotRenderer(std::string gnuplot, const std::filesystem::path& work_parent);
  ~GnuplotRenderer();
  GnuplotRenderer(const GnuplotRenderer&) = delete;
  GnuplotRenderer& operator=(const GnuplotRenderer&) = delete;

  /// Throws UsageError naming the --gnuplot value when the program cannot be run
  /// (`gnuplot --version` fails).
  void check_available() const;

  /// Writes the figure's script and data, runs gnuplot, and returns the SVG text. Throws
  /// std::runtime_error with gnuplot's messages when it fails or the output is not an SVG
  /// document, and Interrupted (gnuplot stopped) on SIGINT or SIGTERM.
  std::string render(const Figure& figure) const;

 private:
  std::string gnuplot_;
  std::filesystem::path folder_;
};

/// `program` as the report runs it: a path holding '/' made absolute (against the working
/// folder at start-up), a bare name left to the PATH search.
std::string resolved_program(const std::string& program);

/// True when `text` starts with an XML declaration or an <svg> tag and ends with </svg>.
bool looks_like_svg(const std::string& text);

/// `text` as a gnuplot single-quoted string ('' inside stands for ').
std::string gnuplot_quote(const std::string& text);

/// `text` quoted for /bin/sh.
std::string shell_quote(const std::string& text);

/// The SVG terminal line every figure uses: a fixed size in pixels and a fixed font, so the
/// output depends on nothing but the data.
std::string svg_terminal(int width, int height, int font_size = 11);

/// The colour of a method in every figure, fixed by its label: a colour-blind-safe palette
/// (Okabe and Ito's eight, then Paul Tol's muted scheme), one colour for each method the study's
/// configs and the calibration run, and for the series that are not methods: "demonstrator"
/// (black), "true-theta", "uniform-prior" (greys), "mle/lmdp" (the LMDP policy at the pooled
/// MLE). A described method (`description`, its typed description: never its label text) that
/// has no colour of its own takes its family's: a kernel-bandwidth variant that of its kernel at
/// the study's width ("grid/exponential:gamma=30" that of "grid/exponential:gamma=10"), a
/// sampler that of "smc". Other labels get the spare colours in a fixed order of their text, so
/// that two figures always agree.
std::string method_color(const std::string& method, const MethodDescription* description = nullptr);

/// Every colour method_color() can return, known labels first (for the tests).
const std::vector<std::string>& method_palette();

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
