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

namespace {

struct NamedColor {
  const char* method;
  const char* color;
};

// Okabe-Ito (2008) first, then Tol's muted scheme (2021): both readable with the common colour
// vision deficiencies. The study's three grid kernels get the three most distinct hues.
constexpr std::array<NamedColor, 17> kNamedColors = {{
    {"grid/exponential:gamma=10", "#0072B2"},
    {"grid/gaussian", "#E69F00"},
    {"grid/gaussian-variance", "#009E73"},
    {"windowed:w=5/exponential:gamma=10", "#56B4E9"},
    {"windowed:w=5/gaussian", "#CC79A7"},
    {"windowed:w=5/gaussian-variance", "#117733"},
    {"fitted-exponential:first=50:growth=4", "#D55E00"},
    {"likelihood", "#882255"},
    {"mle", "#332288"},
    {"mle-robust", "#88CCEE"},
    {"mle/lmdp", "#44AA99"},
    {"smc", "#999933"},
    {"reference", "#AA4499"},
    {"switching", "#DDCC77"},
    {"demonstrator", "#000000"},
    {"true-theta", "#555555"},
    {"uniform-prior", "#AAAAAA"},
}};

constexpr std::array<const char*, 4> kSpareColors = {"#661100", "#6699CC", "#AA7744", "#117777"};

// "grid/exponential:gamma=30" -> "grid/exponential:gamma=10", "smc:...": the family's label.
std::string family_of(const std::string& method) {
  if (method.rfind("smc", 0) == 0) return "smc";
  const std::size_t slash = method.find('/');
  if (slash == std::string::npos) return method;
  const std::string scheme = method.substr(0, slash);
  std::string kernel = method.substr(slash + 1);
  kernel = kernel.substr(0, kernel.find(':'));
  if (kernel == "exponential") kernel += ":gamma=10";
  return scheme + "/" + kernel;
}

}  // namespace

std::string method_color(const std::string& method) {
  for (const std::string& label : {method, family_of(method)}) {
    for (const NamedColor& named : kNamedColors) {
      if (label == named.method) return named.color;
    }
  }
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a of the label: the same on every run
  for (const char c : method) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return kSpareColors[hash % kSpareColors.size()];
}

const std::vector<std::string>& method_palette() {
  static const std::vector<std::string> palette = [] {
    std::vector<std::string> colors;
    for (const NamedColor& named : kNamedColors) colors.push_back(named.color);
    for (const char* color : kSpareColors) colors.push_back(color);
    return colors;
  }();
  return palette;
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
