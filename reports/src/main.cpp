// abcirl-report: regenerates reports/REPORT.md, COSTS.md and figures/ from the result tables
// alone. Exit codes as every abcirl command (core/error.h).
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include <abcirl/core/command_line.h>
#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/version.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/report.h>

namespace {

int run(int argc, char** argv) {
  using abcirl::ExitCode;
  abcirl::report::ReportOptions options;
  std::string results = options.results.string();
  std::string out = options.out.string();
  bool quiet = false;
  CLI::App app{"abcirl-report: the report (REPORT.md, COSTS.md, figures/*.svg) from result tables"};
  app.set_version_flag("--version", std::string(abcirl::version()));
  app.add_option("--results", results, "Folder of experiment result folders")
      ->capture_default_str();
  app.add_option("--out", out, "Where REPORT.md, COSTS.md and figures/ are written")
      ->capture_default_str();
  app.add_option("--gnuplot", options.gnuplot, "The gnuplot program")->capture_default_str();
  app.add_flag("--quiet,-q", quiet, "Print nothing on success");
  if (const std::optional<int> code = abcirl::parse_command_line(app, argc, argv)) {
    return *code;
  }
  options.results = results;
  options.out = out;
  // Resolved now: the figures are rendered from folders of their own (`--gnuplot ./mygnuplot`).
  options.gnuplot = abcirl::report::resolved_program(options.gnuplot);
  // Ctrl-C or SIGTERM stops gnuplot and the report with exit 130, nothing written, no temporary
  // left (core/interrupt.h).
  abcirl::install_interrupt_handlers();
  const abcirl::report::GeneratedReport generated = abcirl::report::generate_report(options);
  for (const std::string& warning : generated.warnings) {
    std::cerr << "abcirl-report: warning: " << warning << '\n';
  }
  if (!quiet) {
    std::cerr << "abcirl-report: wrote " << generated.report.string() << ", "
              << generated.costs.string() << " and " << generated.figures.size() << " figures\n";
  }
  return static_cast<int>(ExitCode::kSuccess);
}

}  // namespace

int main(int argc, char** argv) {
  return abcirl::run_command("abcirl-report", [&] { return run(argc, argv); });
}
