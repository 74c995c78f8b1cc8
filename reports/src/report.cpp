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

// ---- 6. Parameter recovery -------------------------------------------------------------------

std::vector<std::string> estimate_subsets(const ExperimentResults& experiment) {
  std::vector<std::string> subsets;
  for (const std::string subset : {"primary", "secondary"}) {
    if (std::any_of(experiment.estimates.begin(), experiment.estimates.end(),
                    [&](const EstimateRecord& r) { return r.subset == subset; })) {
      subsets.push_back(subset);
    }
  }
  return subsets;
}

std::string truth_text(const std::vector<const EstimateRecord*>& rows, bool sigma) {
  std::set<std::string> values;
  for (const EstimateRecord* row : rows) {
    const std::optional<double>& value = sigma ? row->true_sigma : row->true_alpha;
    values.insert(value ? format_parameter(*value) : "n/a");
  }
  return values.empty() ? "n/a" : join({values.begin(), values.end()});
}

// Truths outside the range of the grid's cell centres (from snapshots.csv), which no grid
// estimate can reach.
std::string off_grid_text(const ResultSet& results) {
  const GridValues grid = grid_values(results);
  if (grid.sigmas.empty()) return "";
  const std::vector<double>& sigmas = grid.sigmas;
  const std::vector<double>& alphas = grid.alphas;
  constexpr double kTolerance = 1e-9;
  std::vector<std::string> outside;
  auto check = [&](const std::string& who, double sigma, double alpha) {
    std::vector<std::string> parts;
    if (sigma < *sigmas.begin() - kTolerance || sigma > *sigmas.rbegin() + kTolerance) {
      parts.push_back("sigma " + format_parameter(sigma));
    }
    if (alpha < *alphas.begin() - kTolerance || alpha > *alphas.rbegin() + kTolerance) {
      parts.push_back("alpha " + format_parameter(alpha));
    }
    const std::string text = who + " (" + join(parts) + ")";
    if (!parts.empty() && std::find(outside.begin(), outside.end(), text) == outside.end()) {
      outside.push_back(text);
    }
  };
  for (const ExperimentResults& experiment : results.experiments) {
    for (const RunRecord& run : experiment.runs) check(ai_text(run.ai), run.sigma, run.alpha);
  }
  for (const ExperimentResults& experiment : results.experiments) {
    const double alpha = experiment.secondary_alpha.value_or(*alphas.begin());
    if (alpha < *alphas.begin() - kTolerance || alpha > *alphas.rbegin() + kTolerance) {
      outside.push_back("the secondary alpha " + format_parameter(alpha) + " of " +
                        experiment.name);
    }
  }
  if (outside.empty()) return " Every true parameter lies within the grid.";
  return " Outside the range of the grid's cell centres (sigma " +
         format_parameter(*sigmas.begin()) + "-" + format_parameter(*sigmas.rbegin()) + ", alpha " +
         format_parameter(*alphas.begin()) + "-" + format_parameter(*alphas.rbegin()) +
         ") lie: " + join(outside) + "; no grid cell can match them exactly.";
}

std::string recovery_section(const ResultSet& results, std::string& appendix) {
  std::string text = "## 6. Parameter recovery\n\n";
  const GridValues cells = grid_values(results);
  const std::vector<double>& grid_sigmas = cells.sigmas;
  const std::vector<double>& grid_alphas = cells.alphas;
  const std::vector<std::string> methods = estimate_methods(results);
  text +=
      "Pooled estimates (estimates.csv) against the truth (`true_sigma`, `true_alpha`; for "
      "the secondary controller its own alpha): for an ABC or per-step likelihood method the "
      "grid cell that maximises the summed log posterior over the controller's steps, for "
      "`mle` the pooled maximum-likelihood fit (docs/model.md 6). `within 0.1` counts runs "
      "whose estimate is within one grid step (0.1) of the truth in both parameters; `mle` fits "
      "whose sigma is not identified (a flat profile likelihood) are left out of these "
      "columns." +
      off_grid_text(results) + "\n\n";
  // Compact comparison first: every method, pooled over AIs.
  text +=
      "**Summary** (the primary controller's steps, or every step for an estimate of the whole "
      "run, pooled over AIs): median absolute errors and runs within 0.1 of the truth in both "
      "parameters.\n\n";
  MarkdownTable summary({{"experiment"},
                         {"method"},
                         {"steps"},
                         {"runs", Align::kRight},
                         {"abs error sigma", Align::kRight},
                         {"abs error alpha", Align::kRight},
                         {"within 0.1", Align::kRight}});
  for (const ExperimentResults& experiment : results.experiments) {
    for (const std::string& method : methods) {
      // A sampler's run posterior has one estimate over every step, none of the primary's.
      EstimateErrors errors = estimate_errors(estimate_rows(experiment, 0, method, "primary"));
      const bool all_steps = errors.sigma_error.empty();
      if (all_steps) errors = estimate_errors(estimate_rows(experiment, 0, method, "all"));
      if (errors.sigma_error.empty()) continue;
      summary.add_row(
          {experiment.name, method, all_steps ? "all" : "primary",
           std::to_string(errors.sigma_error.size()), summary_cell(errors.sigma_error, 3),
           summary_cell(errors.alpha_error, 3),
           format_ratio(errors.within_cell, static_cast<int>(errors.sigma_error.size()))});
    }
  }
  text += summary.render() + "\n";
  text +=
      "Per AI and controller, the pooled fits' inverse temperatures, and how often their "
      "standard errors cover the truth: APPENDIX.md, \"Parameter recovery per AI\".\n\n";
  appendix +=
      "## Parameter recovery per AI (REPORT.md section 6)\n\nThe rows behind REPORT.md's "
      "recovery summary, per AI and controller.\n\n";
  for (const ExperimentResults& experiment : results.experiments) {
    appendix += "### " + experiment_title(experiment) + "\n\n";
    MarkdownTable table({{"AI"},
                         {"method"},
                         {"controller"},
                         {"runs", Align::kRight},
                         {"true sigma", Align::kRight},
                         {"true alpha", Align::kRight},
                         {"sigma", Align::kRight},
                         {"alpha", Align::kRight},
                         {"abs error sigma", Align::kRight},
                         {"abs error alpha", Align::kRight},
                         {"within 0.1", Align::kRight}});
    MarkdownTable mle({{"AI"},
                       {"controller"},
                       {"runs", Align::kRight},
                       {"beta", Align::kRight},
                       {"se log beta", Align::kRight},
                       {"robust se log beta", Align::kRight},
                       {"NLL", Align::kRight},
                       {"largest profile gap", Align::kRight},
                       {"evaluations", Align::kRight},
                       {"status"}});
    MarkdownTable coverage({{"AI"},
                            {"controller"},
                            {"parameter"},
                            {"truth", Align::kRight},
                            {"truth to grid", Align::kRight},
                            {"median estimate", Align::kRight},
                            {"spread across sets", Align::kRight},
                            {"median se", Align::kRight},
                            {"median robust se", Align::kRight},
                            {"95% Wald covers", Align::kRight},
                            {"95% robust covers", Align::kRight},
                            {"not identified", Align::kRight}});
    for_each_group(
        experiment, methods, estimate_subsets(experiment),
        [&](int ai, const std::string& method, const std::string& subset) {
          const std::vector<const EstimateRecord*> rows =
              estimate_rows(experiment, ai, method, subset);
          if (rows.empty()) return;
          const EstimateErrors errors = estimate_errors(rows);
          table.add_row({ai_text(ai), method, subset, std::to_string(rows.size()),
                         truth_text(rows, true), truth_text(rows, false),
                         summary_cell(errors.sigma, 3), summary_cell(errors.alpha, 3),
                         summary_cell(errors.sigma_error, 3), summary_cell(errors.alpha_error, 3),
                         format_ratio(errors.within_cell, static_cast<int>(errors.sigma.size()))});
          // Rows with standard errors or a likelihood are fits, not grid cells.
          const bool fitted = std::any_of(rows.begin(), rows.end(), [](const EstimateRecord* r) {
            return r->nll.has_value() || r->se_sigma.has_value() || r->beta.has_value();
          });
          if (!fitted) return;
          std::vector<double> beta, se_log_beta, robust_se_log_beta, nll, evaluations;
          std::optional<double> largest_gap;
          std::map<std::string, int> statuses;
          std::vector<PooledEstimate> sigmas, alphas;
          for (const EstimateRecord* row : rows) {
            if (row->beta) beta.push_back(*row->beta);
            if (row->se_log_beta) se_log_beta.push_back(*row->se_log_beta);
            if (row->robust_se_log_beta) robust_se_log_beta.push_back(*row->robust_se_log_beta);
            if (row->nll) nll.push_back(*row->nll);
            if (row->profile_gap) {
              largest_gap = std::max(largest_gap.value_or(*row->profile_gap), *row->profile_gap);
            }
            if (row->evaluations) evaluations.push_back(static_cast<double>(*row->evaluations));
            ++statuses[row->status.empty() ? "n/a" : row->status];
            const double nan = std::numeric_limits<double>::quiet_NaN();
            sigmas.push_back({row->sigma.value_or(nan), row->se_sigma.value_or(nan),
                              row->robust_se_sigma.value_or(nan), row->sigma_identified});
            alphas.push_back({row->alpha.value_or(nan), row->se_alpha.value_or(nan),
                              row->robust_se_alpha.value_or(nan), true});
          }
          std::vector<std::string> status_text;
          for (const auto& [status, count] : statuses) {
            status_text.push_back(status + " " + std::to_string(count));
          }
          const auto beta_summary = summarize(beta);
          const std::string controller = method == "mle" ? subset : method + ", " + subset;
          mle.add_row({ai_text(ai), controller, std::to_string(rows.size()),
                       beta_summary ? format_significant_summary(*beta_summary) : "n/a",
                       summary_cell(se_log_beta, 3), summary_cell(robust_se_log_beta, 3),
                       summary_cell(nll, 1),
                       largest_gap ? format_significant(*largest_gap, 3) : "n/a",
                       summary_cell(evaluations, 0), join(status_text)});
          const auto add_coverage =
              [&](const std::string& name, const std::vector<PooledEstimate>& estimates,
                  const std::optional<double>& truth, const std::vector<double>& grid) {
                if (!truth) return;
                const RecoverySummary r = summarize_recovery(estimates, *truth);
                const auto number = [](double value) {
                  return std::isfinite(value) ? format_fixed(value, 3) : std::string("n/a");
                };
                coverage.add_row({ai_text(ai), controller, name, format_parameter(*truth),
                                  grid.empty() ? "n/a" : number(distance_to_grid(*truth, grid)),
                                  number(r.median), number(r.spread), number(r.median_se),
                                  number(r.median_robust_se),
                                  format_ratio(r.wald_covered, r.wald_intervals),
                                  format_ratio(r.robust_covered, r.robust_intervals),
                                  std::to_string(r.not_identified)});
              };
          add_coverage("sigma", sigmas, rows.front()->true_sigma, grid_sigmas);
          add_coverage("alpha", alphas, rows.front()->true_alpha, grid_alphas);
        });
    appendix += table.render() + "\n";
    if (!mle.empty()) {
      appendix +=
          "Pooled maximum-likelihood fits: inverse temperature beta with its two standard "
          "errors on log beta (observed information; robust, sandwich), the negative "
          "log-likelihood, the largest profile gap over the runs (the fit's NLL minus the "
          "best value of its full-data scan over sigma: at most 0 when no scanned sigma beats "
          "the optimum), NLL evaluations and NLopt status with any parameter at a limit.\n\n" +
          mle.render() + "\n";
      appendix +=
          "Uncertainty of the pooled fits against the spread of their estimates across the "
          "obstacle sets: the median standard error each run claims, observed-information and "
          "robust (sandwich), beside the standard deviation of the estimates across sets, and "
          "how many runs' 95% intervals (estimate +- 1.96 se) cover the truth. `truth to "
          "grid` is the distance from the truth to the nearest grid value, the least error a "
          "grid method can reach. A sigma whose profile likelihood is flat (`not identified`: "
          "the field barely enters, as with alpha near 0) is left out of the coverage "
          "counts, not scored as a failure.\n\n" +
          coverage.render() + "\n";
    }
  }
  return text;
}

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

std::string cost_section(const ResultSet& results) {
  std::string text = "## 7. Cost\n\n";
  text +=
      "Evaluations per run (timings.csv, deterministic): `evidence` counts the Gaussian terms "
      "of the field evaluation that every grid method shares, `fit` the NLL evaluations of "
      "the pooled MLE. Phases and methods without evaluations (the ABC schemes work on the "
      "shared evidence) are left out. Wall-clock seconds, which differ between reruns, are "
      "in `COSTS.md`, written beside this report when it is regenerated (not committed).\n\n";
  MarkdownTable table({{"experiment"},
                       {"AI"},
                       {"method"},
                       {"phase"},
                       {"runs", Align::kRight},
                       {"evaluations per run", Align::kRight}});
  for_each_cost_group(results, [&](const ExperimentResults& experiment, int ai, const auto& key,
                                   const std::vector<const TimingRecord*>& rows) {
    std::vector<double> evaluations;
    bool any = false;
    for (const TimingRecord* row : rows) {
      evaluations.push_back(static_cast<double>(row->evaluations));
      any = any || row->evaluations > 0;
    }
    if (!any) return;
    table.add_row({experiment.name, ai_text(ai), key.first, key.second, std::to_string(rows.size()),
                   summary_cell(evaluations, 0)});
  });
  text += table.empty() ? "No phase recorded any evaluations.\n\n" : table.render() + "\n";
  return text;
}

}  // namespace

std::pair<std::string, std::string> render_report_and_appendix(const ResultSet& results,
                                                               const std::vector<Claim>& claims,
                                                               const std::vector<Figure>& figures) {
  std::string appendix =
      "# Appendix to [REPORT.md](REPORT.md): per-AI tables and configurations\n\n"
      "Generated with REPORT.md by `abcirl-report` from the same tables; the sections below "
      "hold the per-AI rows behind REPORT.md's sections 2-6.\n\n";
  std::string text = title_block();
  text += summary_section(results, claims);
  text += claims_section(claims);
  text += comparison_section(results);
  text += figure_block(figures, "fig17-pit");
  text += ground_truth_section(results, figures);
  text += r2_section(results, figures, appendix);
  text += share_section(results, figures, appendix);
  text += epsilon_section(results, figures, appendix);
  text += entropy_section(results, figures, appendix);
  text += recovery_section(results, appendix);
  text += cost_section(results);
  text += calibration_section(results, figures);
  text += bandwidth_section(results, figures);
  text += switching_section(results, figures);
  text += closed_loop_section(results, figures);
  text += identifiability_section(results, figures);
  text += run_length_section(results, figures);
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
