#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <abcirl/analysis/estimate_errors.h>
#include <abcirl/analysis/grid_extent.h>
#include <abcirl/analysis/recovery.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/core/format.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/version.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/behaviour_sections.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>
#include <abcirl/report/switching_section.h>

namespace abcirl::report {
namespace fs = std::filesystem;
using namespace section_helpers;
namespace {

// ---- 7. Cost ---------------------------------------------------------------------------------

// (method, phase) pairs in order of first appearance.
std::vector<std::pair<std::string, std::string>> cost_keys(const ExperimentResults& experiment) {
  std::vector<std::pair<std::string, std::string>> keys;
  for (const TimingRecord& row : experiment.timings) {
    const std::pair<std::string, std::string> key{row.method, row.phase};
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

std::vector<const TimingRecord*> timing_rows(const ExperimentResults& experiment, int ai,
                                             const std::pair<std::string, std::string>& key) {
  std::vector<const TimingRecord*> rows;
  for (const TimingRecord& row : experiment.timings) {
    if ((ai == 0 || row.ai == ai) && row.method == key.first && row.phase == key.second) {
      rows.push_back(&row);
    }
  }
  return rows;
}

// Calls visit(experiment, ai, key, rows) for the timing rows of every experiment x AI x
// (method, phase), the row order of the per-run cost tables of REPORT.md and COSTS.md.
template <typename Visit>
void for_each_cost_group(const ResultSet& results, Visit visit) {
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : experiment.ais) {
      for (const auto& key : cost_keys(experiment)) {
        visit(experiment, ai, key, timing_rows(experiment, ai, key));
      }
    }
  }
}

// Two sentences from the counts: the shared evidence per run in each experiment, and the
// largest median count of any other phase.
std::string cost_finding(const ResultSet& results) {
  std::vector<std::string> evidence;
  std::optional<std::pair<std::string, double>> other;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const auto& key : cost_keys(experiment)) {
      std::vector<double> counts;
      for (const TimingRecord* row : timing_rows(experiment, 0, key)) {
        counts.push_back(static_cast<double>(row->evaluations));
      }
      if (counts.empty() || median(counts) <= 0.0) continue;
      const double m = median(counts);
      if (key.second == "evidence") {
        evidence.push_back(format_significant(m, 3) + " in " + experiment.name);
      } else if (!other || m > other->second) {
        other = std::make_pair(key.second + " (" + experiment.name + ")", m);
      }
    }
  }
  if (evidence.empty()) return "";
  std::string text =
      "The shared field evaluation costs a median number of Gaussian terms per "
      "run of " +
      join(evidence, ", ") + ".";
  if (other) {
    text += " No other phase counts more than a median of " + format_significant(other->second, 3) +
            " evaluations per run (" + other->first + ").";
  }
  return text + "\n\n";
}

std::string cost_section(const ResultSet& results, std::string& appendix) {
  std::string text = "## 7. Cost\n\n";
  text +=
      "Evaluations per run (timings.csv, deterministic): `evidence` counts the Gaussian terms "
      "of the field evaluation that every grid method shares, `fit` the NLL evaluations of "
      "the pooled MLE. Phases and methods without evaluations (the ABC schemes work on the "
      "shared evidence) are left out. Wall-clock seconds, which differ between reruns, are "
      "in `COSTS.md`, written beside this report when it is regenerated (not committed).\n\n";
  const std::vector<MarkdownTable::Column> columns = {{"experiment"},
                                                      {"AI"},
                                                      {"method"},
                                                      {"phase"},
                                                      {"runs", Align::kRight},
                                                      {"evaluations per run", Align::kRight}};
  MarkdownTable pooled(columns);
  MarkdownTable table(columns);
  const auto add = [](MarkdownTable& to, const std::string& experiment, const std::string& ai,
                      const auto& key, const std::vector<const TimingRecord*>& rows) {
    std::vector<double> evaluations;
    bool any = false;
    for (const TimingRecord* row : rows) {
      evaluations.push_back(static_cast<double>(row->evaluations));
      any = any || row->evaluations > 0;
    }
    if (!any) return;
    to.add_row({experiment, ai, key.first, key.second, std::to_string(rows.size()),
                summary_cell(evaluations, 0)});
  };
  for (const ExperimentResults& experiment : results.experiments) {
    for (const auto& key : cost_keys(experiment)) {
      add(pooled, experiment.name, "all", key, timing_rows(experiment, 0, key));
    }
  }
  for_each_cost_group(results, [&](const ExperimentResults& experiment, int ai, const auto& key,
                                   const std::vector<const TimingRecord*>& rows) {
    add(table, experiment.name, ai_text(ai), key, rows);
  });
  if (pooled.empty()) return text + "No phase recorded any evaluations.\n\n";
  text += cost_finding(results) + pooled.render() + "\n";
  text += to_appendix(appendix, "Cost per AI", table.render() + "\n", "The same counts per AI");
  return text;
}

}  // namespace

std::pair<std::string, std::string> render_report_and_appendix(const ResultSet& results,
                                                               const std::vector<Claim>& claims,
                                                               const std::vector<Figure>& figures) {
  std::string appendix =
      "# Appendix to [REPORT.md](REPORT.md): per-AI tables and configurations\n\n"
      "Generated with REPORT.md by `abcirl-report` from the same tables; the sections below "
      "hold the tables behind REPORT.md's sections, each linked from its section there.\n\n" +
      alias_legend(results);
  std::string text = title_block();
  text += summary_section(results, claims, figures, appendix);
  text += claims_section(claims, appendix);
  text += comparison_section(results, appendix);
  text += figure_block(figures, "fig17-pit");
  text += ground_truth_section(results, figures);
  text += r2_section(results, figures, appendix);
  text += share_section(results, figures, appendix);
  text += epsilon_section(results, figures, appendix);
  text += entropy_section(results, figures, appendix);
  text += recovery_section(results, appendix);
  text += cost_section(results, appendix);
  text += calibration_section(results, figures, appendix);
  text += bandwidth_section(results, figures, appendix);
  text += switching_section(results, figures, appendix);
  text += closed_loop_section(results, figures, appendix);
  text += identifiability_section(results, figures);
  text += run_length_section(results, figures, appendix);
  text += limitations_section();
  text += header_section(results);  // provenance last
  appendix += configurations_appendix(results);
  return {text, appendix};
}

std::string render_report(const ResultSet& results, const std::vector<Claim>& claims,
                          const std::vector<Figure>& figures) {
  return render_report_and_appendix(results, claims, figures).first;
}

std::string render_appendix(const ResultSet& results, const std::vector<Claim>& claims,
                            const std::vector<Figure>& figures) {
  return render_report_and_appendix(results, claims, figures).second;
}

std::string render_costs(const ResultSet& results) {
  std::string text = "# Costs: wall-clock time per method\n\n";
  text +=
      "Seconds from timings.csv, regenerated with [REPORT.md](REPORT.md) by `abcirl-report`. "
      "Wall-clock time depends on the machine, the load and the thread count, so this file "
      "differs between reruns and REPORT.md does not show it. Phases: `simulate` (the "
      "trajectory), `evidence` (the field evaluation every grid method shares), `scheme` "
      "(one method's posteriors and metrics), `fit` (the pooled MLE).\n\n";
  text += "## Totals per experiment\n\n";
  MarkdownTable totals({{"experiment"},
                        {"method"},
                        {"phase"},
                        {"runs", Align::kRight},
                        {"total seconds", Align::kRight},
                        {"evaluations", Align::kRight}});
  for (const ExperimentResults& experiment : results.experiments) {
    for (const auto& key : cost_keys(experiment)) {
      const std::vector<const TimingRecord*> rows = timing_rows(experiment, 0, key);
      double seconds = 0.0;
      double evaluations = 0.0;
      for (const TimingRecord* row : rows) {
        seconds += row->seconds;
        evaluations += static_cast<double>(row->evaluations);
      }
      totals.add_row({experiment.name, key.first, key.second, std::to_string(rows.size()),
                      format_fixed(seconds, 2), format_fixed(evaluations, 0)});
    }
  }
  text += totals.render() + "\n";
  text += "## Per run, by AI\n\n";
  MarkdownTable table({{"experiment"},
                       {"AI"},
                       {"method"},
                       {"phase"},
                       {"runs", Align::kRight},
                       {"seconds per run", Align::kRight},
                       {"evaluations per run", Align::kRight}});
  for_each_cost_group(results, [&](const ExperimentResults& experiment, int ai, const auto& key,
                                   const std::vector<const TimingRecord*>& rows) {
    if (rows.empty()) return;
    std::vector<double> seconds, evaluations;
    for (const TimingRecord* row : rows) {
      seconds.push_back(row->seconds);
      evaluations.push_back(static_cast<double>(row->evaluations));
    }
    table.add_row({experiment.name, ai_text(ai), key.first, key.second, std::to_string(rows.size()),
                   summary_cell(seconds, 4), summary_cell(evaluations, 0)});
  });
  text += table.render();
  return text;
}

GeneratedReport generate_report(const ReportOptions& options) {
  if (options.out.empty()) throw UsageError("--out = '': an empty path: expected a folder");
  // Held while the tables are read: a `run` or `merge` writing one of the folders (an
  // exclusive lock) makes the report stop at once instead of mixing two batches; the tables'
  // checksums catch what a shard rewrites meanwhile (docs/formats.md, "The report folder").
  const std::vector<std::unique_ptr<FolderLock>> locks = lock_result_folders(options.results);
  ResultSet results = load_results(options.results);
  const std::vector<Claim> claims = evaluate_claims(results);
  std::vector<Figure> figures = build_figures(results);
  if (std::optional<Figure> switching = switching_figure(results)) figures.push_back(*switching);
  const auto [report, appendix] = render_report_and_appendix(results, claims, figures);
  const std::string costs = render_costs(results);

  // Every figure is rendered before anything is written, so a failure leaves the previous
  // report as it was. The renderer works in a temporary of this process inside the output
  // folder; a killed report's is removed here.
  const OutputFolder folder(options.out);
  GnuplotRenderer renderer(options.gnuplot, options.out);
  renderer.check_available();
  std::vector<std::pair<std::string, std::string>> svgs;
  for (const Figure& figure : figures) {
    throw_if_interrupted();
    svgs.emplace_back(figure.name, renderer.render(figure));
  }

  GeneratedReport generated;
  generated.warnings = results.warnings;
  std::vector<std::pair<std::string, std::string>> files;  // relative path, content
  for (const auto& [name, svg] : svgs) {
    files.emplace_back(std::string(kFiguresFolder) + "/" + name + ".svg", svg);
    generated.figures.push_back(options.out / kFiguresFolder / (name + ".svg"));
  }
  files.emplace_back(kCostsFile, costs);
  files.emplace_back(kReportFile, report);
  generated.costs = options.out / kCostsFile;
  generated.appendix = options.out / kAppendixFile;
  files.emplace_back(kAppendixFile, appendix);
  generated.report = options.out / kReportFile;
  write_report_files(options.out, files, generated.warnings);
  folder.keep();
  const std::string source = source_fingerprint_of(results);
  if (source != std::string(source_fingerprint())) {
    generated.warnings.push_back("the tables were produced by source fingerprint " + source +
                                 ", this generator is " + std::string(source_fingerprint()));
  }
  return generated;
}

}  // namespace abcirl::report
