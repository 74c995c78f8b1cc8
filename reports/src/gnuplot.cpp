#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/report/gnuplot.h>

namespace abcirl::report {
namespace fs = std::filesystem;

GnuplotRenderer::GnuplotRenderer(std::string gnuplot)
    : gnuplot_(std::move(gnuplot)), folder_("abcirl-report") {}

namespace {

// Runs a shell command and returns its exit status (-1 when it did not exit normally).
int run_command(const std::string& command) {
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

void write_plain(const fs::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::string read_plain(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

void GnuplotRenderer::check_available() const {
  const fs::path log = folder_.path() / "version.log";
  const std::string command =
      shell_quote(gnuplot_) + " --version > " + shell_quote(log.string()) + " 2>&1";
  if (run_command(command) != 0) {
    std::string output = read_plain(log);
    if (output.size() > 300) output = output.substr(0, 300);
    throw UsageError("--gnuplot = '" + gnuplot_ + "': cannot run it (" +
                     output.substr(0, output.find_last_not_of(" \n") + 1) +
                     "): expected a gnuplot program (install gnuplot-nox or pass --gnuplot PATH)");
  }
}

std::string GnuplotRenderer::render(const Figure& figure) const {
  const fs::path work = folder_.path() / figure.name;
  fs::create_directories(work);
  for (const DataFile& data : figure.data) write_plain(work / data.name, data.content);
  const std::string script = figure.name + ".gp";
  write_plain(work / script, figure.script);
  const std::string command = "cd " + shell_quote(work.string()) + " && " + shell_quote(gnuplot_) +
                              " " + shell_quote(script) + " > gnuplot.log 2>&1";
  const int status = run_command(command);
  const std::string svg = read_plain(work / (figure.name + ".svg"));
  if (status != 0 || !looks_like_svg(svg)) {
    std::string log = read_plain(work / "gnuplot.log");
    if (log.size() > 2000) log = log.substr(log.size() - 2000);
    throw std::runtime_error("gnuplot failed on figure " + figure.name + " (exit status " +
                             std::to_string(status) + "):\n" + log);
  }
  return svg;
}

bool looks_like_svg(const std::string& text) {
  const bool header = text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0;
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  const std::string closing = "</svg>";
  return header && end != std::string::npos && end + 1 >= closing.size() &&
         text.compare(end + 1 - closing.size(), closing.size(), closing) == 0;
}

std::string gnuplot_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    quoted += c;
    if (c == '\'') quoted += '\'';
  }
  return quoted + "'";
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string svg_terminal(int width, int height, int font_size) {
  return "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
         " fixed noenhanced font 'Helvetica," + std::to_string(font_size) +
         "' linewidth 1 background rgb 'white'\n";
}

std::string method_color(std::size_t index) {
  // Seven clearly distinct hues first (the seven methods of the study's tables), then extras.
  static const std::array<const char*, 10> palette = {"#1F77B4", "#FF7F0E", "#2CA02C", "#D62728",
                                                      "#9467BD", "#8C564B", "#000000", "#E377C2",
                                                      "#7F7F7F", "#BCBD22"};
  return palette[index % palette.size()];
}

PanelGrid::PanelGrid(int rows, int columns, Box area, double horizontal_gap, double vertical_gap)
    : rows_(rows),
      columns_(columns),
      area_(area),
      horizontal_gap_(horizontal_gap),
      vertical_gap_(vertical_gap) {
  if (rows < 1 || columns < 1) throw std::invalid_argument("PanelGrid: no panels");
}

Box PanelGrid::panel(int row, int column) const {
  const double width =
      (area_.right - area_.left - horizontal_gap_ * (columns_ - 1)) / static_cast<double>(columns_);
  const double height =
      (area_.top - area_.bottom - vertical_gap_ * (rows_ - 1)) / static_cast<double>(rows_);
  Box box;
  box.left = area_.left + column * (width + horizontal_gap_);
  box.right = box.left + width;
  box.top = area_.top - row * (height + vertical_gap_);
  box.bottom = box.top - height;
  return box;
}

std::string place_panel(const Box& box) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "set lmargin at screen %.4f\nset rmargin at screen %.4f\n"
                "set bmargin at screen %.4f\nset tmargin at screen %.4f\n",
                box.left, box.right, box.bottom, box.top);
  return buffer;
}

}  // namespace abcirl::report
