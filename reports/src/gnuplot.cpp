#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/report/gnuplot.h>

extern char** environ;

namespace abcirl::report {
namespace fs = std::filesystem;

std::string resolved_program(const std::string& program) {
  if (program.find('/') == std::string::npos) return program;
  return fs::absolute(program).lexically_normal().string();
}

GnuplotRenderer::GnuplotRenderer(std::string gnuplot, const fs::path& work_parent)
    : gnuplot_(resolved_program(gnuplot)),
      // Absolute: gnuplot runs in a subfolder, and its log is opened from there.
      folder_(fs::absolute(work_parent / (".abcirl-report-work" + partial_suffix()))) {
  fs::remove_all(folder_);  // this process's own name: only ever its own temporary
  fs::create_directories(folder_);
}

GnuplotRenderer::~GnuplotRenderer() {
  std::error_code ignored;
  fs::remove_all(folder_, ignored);
}

namespace {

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

// Runs `argv` in `folder` with stdout and stderr in `log`; returns its exit status, or -n when
// signal n ended it. Polls the interrupt flag while it runs: on SIGINT or SIGTERM it stops the
// program (the terminal's Ctrl-C reaches it too) and throws Interrupted.
int run_program(const std::vector<std::string>& argv, const fs::path& folder, const fs::path& log) {
  std::vector<std::string> words = argv;
  std::vector<char*> pointers;
  for (std::string& word : words) pointers.push_back(word.data());
  pointers.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int error = ::posix_spawnp(&pid, pointers[0], &actions, nullptr, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return 127;  // as a shell reports a program it cannot run
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (interrupt_requested()) {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, &status, 0);
      throw Interrupted();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  throw_if_interrupted();  // a Ctrl-C that ended gnuplot first
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

void GnuplotRenderer::check_available() const {
  const fs::path log = folder_ / "version.log";
  if (run_program({gnuplot_, "--version"}, folder_, log) != 0) {
    std::string output = read_plain(log);
    if (output.size() > 300) output = output.substr(0, 300);
    if (output.empty()) output = "not found, or not a program";
    throw UsageError("--gnuplot = '" + gnuplot_ + "': cannot run it (" +
                     output.substr(0, output.find_last_not_of(" \n") + 1) +
                     "): expected a gnuplot program (install gnuplot-nox or pass --gnuplot PATH)");
  }
}

std::string GnuplotRenderer::render(const Figure& figure) const {
  const fs::path work = folder_ / figure.name;
  fs::create_directories(work);
  for (const DataFile& data : figure.data) write_plain(work / data.name, data.content);
  const std::string script = figure.name + ".gp";
  write_plain(work / script, figure.script);
  const int status = run_program({gnuplot_, script}, work, work / "gnuplot.log");
  const std::string svg = read_plain(work / (figure.name + ".svg"));
  if (status != 0 || !looks_like_svg(svg)) {
    std::string log = read_plain(work / "gnuplot.log");
    if (log.size() > 2000) log = log.substr(log.size() - 2000);
    throw std::runtime_error("gnuplot failed on figure " + figure.name + " (" +
                             (status < 0 ? "killed by signal " + std::to_string(-status)
                                         : "exit status " + std::to_string(status)) +
                             "):\n" + log);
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
constexpr std::array<NamedColor, 21> kNamedColors = {{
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
    {"uniform-heading", "#BBBBBB"},
    {"prior-predictive", "#DDAA33"},
    {"oracle-plug-in", "#BB5566"},
    {"true-controller", "#004488"},
}};

constexpr std::array<const char*, 4> kSpareColors = {"#661100", "#6699CC", "#AA7744", "#117777"};

// The palette's label of a described method's family: "smc" for a sampler, else its scheme with
// its kernel at the study's width ("grid/exponential:gamma=30" -> "grid/exponential:gamma=10").
std::string family_of(const MethodDescription& method) {
  if (method.scheme == "smc" || method.scheme == "smc-subsample") return "smc";
  if (method.kernel.empty()) return method.scheme_label;
  return method.scheme_label + "/" + method.kernel +
         (method.kernel == "exponential" ? ":gamma=10" : "");
}

}  // namespace

std::string method_color(const std::string& method, const MethodDescription* description) {
  for (const std::string& label : {method, description ? family_of(*description) : method}) {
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
