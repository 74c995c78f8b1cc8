// Section 6, parameter recovery: the pooled estimates against the truth, and how often each
// kind of interval of the pooled MLE covers the truth and the pseudo-true value.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <abcirl/analysis/estimate_errors.h>
#include <abcirl/analysis/grid_extent.h>
#include <abcirl/analysis/recovery.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>
#include <abcirl/results/demonstrator_estimates.h>

namespace abcirl::report {
namespace fs = std::filesystem;
using namespace section_helpers;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct KindName {
  IntervalKind kind;
  const char* name;
};
constexpr std::array<KindName, 5> kKinds = {{
    {IntervalKind::kObservedInformation, "observed information"},
    {IntervalKind::kSandwich, "independence sandwich"},
    {IntervalKind::kHac, "Newey-West HAC"},
    {IntervalKind::kBlockBootstrap, "moving-block bootstrap"},
    {IntervalKind::kProfile, "profile likelihood"},
}};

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

// Standard errors span decades and some are below 0.0005: three significant figures.
std::string se_cell(const std::vector<double>& values) {
  const auto summary = summarize(values);
  return summary ? format_significant_summary(*summary) : "n/a";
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

// The summary table: one row per experiment and set of methods whose cells are identical.
std::string summary_table(const ResultSet& results, const std::vector<std::string>& methods) {
  MarkdownTable summary({{"experiment"},
                         {"methods"},
                         {"steps"},
                         {"runs", Align::kRight},
                         {"abs error sigma", Align::kRight},
                         {"abs error alpha", Align::kRight},
                         {"within 0.1", Align::kRight}});
  for (const ExperimentResults& experiment : results.experiments) {
    std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> rows;
    for (const std::string& method : methods) {
      // A sampler's run posterior has one estimate over every step, none of the primary's.
      EstimateErrors errors = estimate_errors(estimate_rows(experiment, 0, method, "primary"));
      const bool all_steps = errors.sigma_error.empty();
      if (all_steps) errors = estimate_errors(estimate_rows(experiment, 0, method, "all"));
      if (errors.sigma_error.empty()) continue;
      const std::vector<std::string> cells = {
          all_steps ? "all" : "primary", std::to_string(errors.sigma_error.size()),
          summary_cell(errors.sigma_error, 3), summary_cell(errors.alpha_error, 3),
          format_ratio(errors.within_cell, static_cast<int>(errors.sigma_error.size()))};
      const auto same = std::find_if(rows.begin(), rows.end(),
                                     [&](const auto& row) { return row.second == cells; });
      if (same != rows.end()) {
        same->first.push_back(code_span(method_alias(results, method)));
      } else {
        rows.push_back({{code_span(method_alias(results, method))}, cells});
      }
    }
    for (const auto& [names, cells] : rows) {
      std::vector<std::string> row = {experiment.name, join(names)};
      row.insert(row.end(), cells.begin(), cells.end());
      summary.add_row(row);
    }
  }
  return summary.render();
}

// One parameter of a group's pooled fits, read from estimates.csv.
std::vector<PooledEstimate> pooled_estimates(const std::vector<const EstimateRecord*>& rows,
                                             bool sigma) {
  std::vector<PooledEstimate> estimates;
  for (const EstimateRecord* row : rows) {
    PooledEstimate e;
    if (sigma) {
      e = {row->sigma.value_or(kNaN),
           row->se_sigma.value_or(kNaN),
           row->robust_se_sigma.value_or(kNaN),
           row->sigma_identified,
           row->hac_se_sigma.value_or(kNaN),
           row->bootstrap_se_sigma.value_or(kNaN),
           row->profile_lower_sigma.value_or(kNaN),
           row->profile_upper_sigma.value_or(kNaN)};
    } else {
      e = {row->alpha.value_or(kNaN),           row->se_alpha.value_or(kNaN),
           row->robust_se_alpha.value_or(kNaN), true,
           row->hac_se_alpha.value_or(kNaN),    row->bootstrap_se_alpha.value_or(kNaN)};
    }
    estimates.push_back(e);
  }
  return estimates;
}

// Coverage counts of every kind, against the truth and against the pseudo-true value.
struct KindCoverage {
  std::array<Coverage, kKinds.size()> truth{}, pseudo_true{};
  void add(const std::vector<PooledEstimate>& estimates, const std::vector<double>& truths,
           const std::vector<double>& targets) {
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      const Coverage t = interval_coverage(estimates, truths, kKinds[k].kind);
      const Coverage p = interval_coverage(estimates, targets, kKinds[k].kind);
      truth[k].intervals += t.intervals;
      truth[k].covered += t.covered;
      pseudo_true[k].intervals += p.intervals;
      pseudo_true[k].covered += p.covered;
    }
  }
};

std::string coverage_text(const Coverage& c) {
  return c.intervals == 0 ? "n/a" : format_ratio(c.covered, c.intervals);
}

std::vector<double> truths_of(const std::vector<const EstimateRecord*>& rows, bool sigma) {
  std::vector<double> truths;
  for (const EstimateRecord* row : rows) {
    truths.push_back((sigma ? row->true_sigma : row->true_alpha).value_or(kNaN));
  }
  return truths;
}

// The pooled MLE rows of the LMDP demonstrator's calibration runs.
std::vector<EstimateRecord> lmdp_calibration_fits(const ResultSet& results) {
  std::vector<EstimateRecord> fits;
  for (const fs::path& folder : folders_of_kind(results.root, "calibration")) {
    const std::vector<EstimateRecord> part = demonstrator_mle_fits(folder, "lmdp");
    fits.insert(fits.end(), part.begin(), part.end());
  }
  return fits;
}

// The per-AI rows behind the coverage table: each group's standard errors and the coverage of
// each kind against the truth and its leave-one-set-out pseudo-true value.
struct CoverageTables {
  MarkdownTable per_ai{{{"AI"},
                        {"controller"},
                        {"parameter"},
                        {"truth", Align::kRight},
                        {"pseudo-true", Align::kRight},
                        {"median estimate", Align::kRight},
                        {"spread across sets", Align::kRight},
                        {"se", Align::kRight},
                        {"sandwich se", Align::kRight},
                        {"HAC se", Align::kRight},
                        {"bootstrap se", Align::kRight},
                        {"covers truth (OI, S, HAC, B, P)"},
                        {"covers pseudo-true (OI, S, HAC, B, P)"},
                        {"not identified", Align::kRight}}};
  std::map<std::pair<bool, std::string>, KindCoverage> pooled;  // (sigma?, experiment)
};

void add_coverage_rows(const ExperimentResults& experiment, int ai, const std::string& subset,
                       const std::vector<const EstimateRecord*>& rows, CoverageTables& tables) {
  for (const bool sigma : {true, false}) {
    const std::vector<PooledEstimate> estimates = pooled_estimates(rows, sigma);
    const std::vector<double> truths = truths_of(rows, sigma);
    const std::vector<double> targets = leave_one_out_pseudo_true(estimates);
    KindCoverage group;
    group.add(estimates, truths, targets);
    tables.pooled[{sigma, experiment.name}].add(estimates, truths, targets);
    const RecoverySummary r = summarize_recovery(estimates, truths.front());
    std::vector<double> se, robust, hac, bootstrap, finite_targets;
    for (const PooledEstimate& e : estimates) {
      if (!e.identified) continue;
      for (auto [value, list] :
           {std::pair{e.se, &se}, std::pair{e.robust_se, &robust}, std::pair{e.hac_se, &hac},
            std::pair{e.bootstrap_se, &bootstrap}}) {
        if (std::isfinite(value)) list->push_back(value);
      }
    }
    for (const double t : targets) {
      if (std::isfinite(t)) finite_targets.push_back(t);
    }
    std::vector<std::string> truth_cells, target_cells;
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      truth_cells.push_back(coverage_text(group.truth[k]));
      target_cells.push_back(coverage_text(group.pseudo_true[k]));
    }
    const auto number = [](double value) {
      return std::isfinite(value) ? format_significant(value, 3) : std::string("n/a");
    };
    tables.per_ai.add_row({ai_text(ai), subset, sigma ? "sigma" : "alpha", truth_text(rows, sigma),
                           summary_cell(finite_targets, 3), number(r.median), number(r.spread),
                           se_cell(se), se_cell(robust), se_cell(hac), se_cell(bootstrap),
                           join(truth_cells), join(target_cells),
                           std::to_string(r.not_identified)});
  }
}

// The report's compact table: interval kind x parameter against experiment x target, and the
// LMDP calibration runs against their truths.
std::string coverage_table(const ResultSet& results, const CoverageTables& tables) {
  std::vector<MarkdownTable::Column> columns = {{"parameter"}, {"interval"}};
  for (const ExperimentResults& experiment : results.experiments) {
    columns.push_back({experiment.name + " truth", Align::kRight});
    columns.push_back({experiment.name + " pseudo-true", Align::kRight});
  }
  const std::vector<EstimateRecord> lmdp = lmdp_calibration_fits(results);
  if (!lmdp.empty()) columns.push_back({"LMDP calibration truth", Align::kRight});
  std::vector<const EstimateRecord*> lmdp_rows;
  for (const EstimateRecord& row : lmdp) lmdp_rows.push_back(&row);
  MarkdownTable table(columns);
  for (const bool sigma : {true, false}) {
    KindCoverage calibration;
    const std::vector<PooledEstimate> estimates = pooled_estimates(lmdp_rows, sigma);
    calibration.add(estimates, truths_of(lmdp_rows, sigma),
                    std::vector<double>(estimates.size(), kNaN));
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      if (!sigma && kKinds[k].kind == IntervalKind::kProfile) continue;  // sigma's only
      std::vector<std::string> row = {sigma ? "sigma" : "alpha", kKinds[k].name};
      for (const ExperimentResults& experiment : results.experiments) {
        const auto found = tables.pooled.find({sigma, experiment.name});
        row.push_back(found == tables.pooled.end() ? "n/a" : coverage_text(found->second.truth[k]));
        row.push_back(found == tables.pooled.end() ? "n/a"
                                                   : coverage_text(found->second.pseudo_true[k]));
      }
      if (!lmdp.empty()) row.push_back(coverage_text(calibration.truth[k]));
      table.add_row(row);
    }
  }
  return table.render();
}

// "from 12% (HAC) to 80% (profile likelihood)": the least and the most covering kind of
// `counts` (each summed over the parameters).
std::string coverage_range(const std::array<Coverage, kKinds.size()>& counts) {
  std::optional<std::size_t> low, high;
  const auto share = [&](std::size_t k) {
    return static_cast<double>(counts[k].covered) / counts[k].intervals;
  };
  for (std::size_t k = 0; k < kKinds.size(); ++k) {
    if (counts[k].intervals == 0) continue;
    if (!low || share(k) < share(*low)) low = k;
    if (!high || share(k) > share(*high)) high = k;
  }
  if (!low) return "(no intervals)";
  return "from " + format_percent(share(*low), 0) + " (" + kKinds[*low].name + ") to " +
         format_percent(share(*high), 0) + " (" + kKinds[*high].name + ")";
}

// The coverage of every kind on the LMDP calibration runs, both parameters summed.
std::array<Coverage, kKinds.size()> lmdp_coverage(const std::vector<EstimateRecord>& fits) {
  std::array<Coverage, kKinds.size()> lmdp{};
  std::vector<const EstimateRecord*> rows;
  for (const EstimateRecord& row : fits) rows.push_back(&row);
  for (const bool sigma : {true, false}) {
    KindCoverage c;
    const std::vector<PooledEstimate> estimates = pooled_estimates(rows, sigma);
    c.add(estimates, truths_of(rows, sigma), std::vector<double>(estimates.size(), kNaN));
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      lmdp[k].intervals += c.truth[k].intervals;
      lmdp[k].covered += c.truth[k].covered;
    }
  }
  return lmdp;
}

// What the LMDP calibration column leaves out: a fit whose optimum lies on a bound has no
// standard errors (docs/model.md 6), and a run whose sigma is not identified is no recovery
// result (interval_coverage), so a row's n can be below the number of runs.
std::string lmdp_left_out_text(const std::vector<EstimateRecord>& fits) {
  int no_wald = 0;
  int not_identified = 0;
  for (const EstimateRecord& fit : fits) {
    no_wald += fit.se_alpha ? 0 : 1;
    not_identified += fit.sigma_identified ? 0 : 1;
  }
  return " Of its " + std::to_string(fits.size()) + " runs, " + std::to_string(no_wald) +
         " have no Wald interval (the optimum on a bound of sigma, alpha or beta: no standard "
         "errors) and are left out of the Wald rows, and " +
         std::to_string(not_identified) +
         " have sigma not identified and are left out of sigma's rows.";
}

// The coverage table with its definitions and a finding computed from its counts.
std::string coverage_section_text(const ResultSet& results, const CoverageTables& tables) {
  std::array<Coverage, kKinds.size()> truth{}, target{};
  for (const auto& [key, counts] : tables.pooled) {
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      truth[k].intervals += counts.truth[k].intervals;
      truth[k].covered += counts.truth[k].covered;
      target[k].intervals += counts.pseudo_true[k].intervals;
      target[k].covered += counts.pseudo_true[k].covered;
    }
  }
  const std::vector<EstimateRecord> fits = lmdp_calibration_fits(results);
  std::string finding =
      "Pooled over the experiments, AIs, controllers and both parameters, the 95% intervals "
      "cover the truth " +
      coverage_range(truth) + " of the time, and the pseudo-true value " + coverage_range(target) +
      ".";
  if (!fits.empty()) {
    finding +=
        " On the LMDP calibration runs, where the model that `MLE` fits made the data, they "
        "cover the truth " +
        coverage_range(lmdp_coverage(fits)) + ".";
  }
  return "**Coverage of the pooled likelihood fit's 95% intervals** (`MLE`, one fit per run and "
         "controller, primary and secondary pooled; k/n runs). " +
         finding +
         " Kinds: estimate +- 1.96 se with the observed-information se, the sandwich se that "
         "treats the steps as independent, the Newey-West (Bartlett) HAC se, and the "
         "moving-block bootstrap se within the run; and the chi-square(1) cut of sigma's "
         "full-data profile likelihood (docs/model.md 6). Under misspecification the MLE "
         "estimates the pseudo-true theta, the LMDP parameter nearest the APF demonstrator, "
         "not the truth; a run's pseudo-true value here is the median of the pooled estimates "
         "of the *other* obstacle sets of its AI, experiment and controller (leave one set out, "
         "so the target is not fitted on the run it judges), not a pooled refit over those "
         "sets. The LMDP calibration column counts the calibration runs demonstrated by the "
         "LMDP policy (`MLE`, all steps), each against its own drawn truth." +
         (fits.empty() ? std::string() : lmdp_left_out_text(fits)) + "\n\n" +
         coverage_table(results, tables) + "\n";
}

// The recovery table's row of one AI, method and controller: its estimates against the truth
// and the truth's distance to the grid `cells`.
std::vector<std::string> recovery_row(const ResultSet& results, int ai, const std::string& method,
                                      const std::string& subset,
                                      const std::vector<const EstimateRecord*>& rows,
                                      const GridValues& cells) {
  const EstimateErrors errors = estimate_errors(rows);
  std::string to_grid = "n/a";
  if (!cells.sigmas.empty() && rows.front()->true_sigma && rows.front()->true_alpha) {
    to_grid = format_fixed(distance_to_grid(*rows.front()->true_sigma, cells.sigmas), 3) + ", " +
              format_fixed(distance_to_grid(*rows.front()->true_alpha, cells.alphas), 3);
  }
  return {ai_text(ai),
          code_span(method_alias(results, method)),
          subset,
          std::to_string(rows.size()),
          truth_text(rows, true),
          truth_text(rows, false),
          summary_cell(errors.sigma, 3),
          summary_cell(errors.alpha, 3),
          summary_cell(errors.sigma_error, 3),
          summary_cell(errors.alpha_error, 3),
          format_ratio(errors.within_cell, static_cast<int>(errors.sigma.size())),
          to_grid};
}

// The pooled likelihood fits' row of one AI and controller: beta and its standard errors, the
// NLL, the largest profile gap, the evaluations and the statuses counted.
std::vector<std::string> mle_row(int ai, const std::string& subset,
                                 const std::vector<const EstimateRecord*>& rows) {
  std::vector<double> beta, se, robust, hac, nll, evaluations;
  std::optional<double> largest_gap;
  std::map<std::string, int> statuses;
  for (const EstimateRecord* row : rows) {
    if (row->beta) beta.push_back(*row->beta);
    if (row->se_log_beta) se.push_back(*row->se_log_beta);
    if (row->robust_se_log_beta) robust.push_back(*row->robust_se_log_beta);
    if (row->hac_se_log_beta) hac.push_back(*row->hac_se_log_beta);
    if (row->nll) nll.push_back(*row->nll);
    if (row->profile_gap) {
      largest_gap = std::max(largest_gap.value_or(*row->profile_gap), *row->profile_gap);
    }
    if (row->evaluations) evaluations.push_back(static_cast<double>(*row->evaluations));
    ++statuses[row->status.empty() ? "n/a" : row->status];
  }
  std::vector<std::string> status_text;
  for (const auto& [status, count] : statuses) {
    status_text.push_back(status + " " + std::to_string(count));
  }
  return {ai_text(ai),
          subset,
          std::to_string(rows.size()),
          se_cell(beta),
          se_cell(se),
          se_cell(robust),
          se_cell(hac),
          summary_cell(nll, 1),
          largest_gap ? format_significant(*largest_gap, 3) : "n/a",
          summary_cell(evaluations, 0),
          join(status_text)};
}

// The appendix's per-AI recovery tables of one experiment, and the coverage rows.
std::string per_ai_tables(const ResultSet& results, const ExperimentResults& experiment,
                          const std::vector<std::string>& methods, const GridValues& cells,
                          CoverageTables& coverage) {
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
                       {"within 0.1", Align::kRight},
                       {"truth to grid", Align::kRight}});
  MarkdownTable mle({{"AI"},
                     {"controller"},
                     {"runs", Align::kRight},
                     {"beta", Align::kRight},
                     {"se log beta", Align::kRight},
                     {"sandwich se log beta", Align::kRight},
                     {"HAC se log beta", Align::kRight},
                     {"NLL", Align::kRight},
                     {"largest profile gap", Align::kRight},
                     {"evaluations", Align::kRight},
                     {"status"}});
  for_each_group(experiment, methods, estimate_subsets(experiment),
                 [&](int ai, const std::string& method, const std::string& subset) {
                   const std::vector<const EstimateRecord*> rows =
                       estimate_rows(experiment, ai, method, subset);
                   if (rows.empty()) return;
                   table.add_row(recovery_row(results, ai, method, subset, rows, cells));
                   if (method != "mle") return;
                   mle.add_row(mle_row(ai, subset, rows));
                   add_coverage_rows(experiment, ai, subset, rows, coverage);
                 });
  std::string text = table.render() + "\n";
  if (!mle.empty()) {
    text +=
        "Pooled maximum-likelihood fits: inverse temperature beta with its standard errors on "
        "log beta (observed information; sandwich, steps independent; HAC), the negative "
        "log-likelihood, the largest profile gap over the runs (the fit's NLL minus the best "
        "value of its full-data scan over sigma: at most 0 when no scanned sigma beats the "
        "optimum), NLL evaluations and NLopt status with any parameter at a limit.\n\n" +
        mle.render() + "\n";
  }
  return text;
}

}  // namespace

std::string recovery_section(const ResultSet& results, std::string& appendix) {
  std::string text = "## 6. Parameter recovery\n\n";
  const std::vector<std::string> methods = estimate_methods(results);
  const GridValues cells = grid_values(results);
  CoverageTables coverage;
  std::string details =
      "The rows behind REPORT.md's recovery summary and coverage table, per AI and controller. "
      "`truth to grid` is the distance from the true sigma and alpha to the nearest grid "
      "value, the least error a grid method can reach.\n\n";
  for (const ExperimentResults& experiment : results.experiments) {
    details += "### " + experiment_title(experiment) + "\n\n" +
               per_ai_tables(results, experiment, methods, cells, coverage);
  }
  if (!coverage.per_ai.empty()) {
    details +=
        "### Coverage of the pooled fits' intervals per AI\n\nThe median standard error each "
        "run claims, of each kind, beside the standard deviation of the estimates across "
        "obstacle sets, and how many runs' 95% intervals cover the truth and the pseudo-true "
        "value (the median of the other obstacle sets' estimates), in the order observed "
        "information (OI), sandwich (S), HAC, moving-block bootstrap (B), profile (P, sigma "
        "only). A sigma whose profile likelihood is flat (`not identified`) is left out of the "
        "counts.\n\n" +
        coverage.per_ai.render() + "\n";
  }
  text +=
      "Pooled estimates (estimates.csv) against the truth (`true_sigma`, `true_alpha`; for "
      "the secondary controller its own alpha): for an ABC or per-step likelihood method the "
      "grid cell that maximises the summed log posterior over the controller's steps, for "
      "`MLE` the pooled maximum-likelihood fit (docs/model.md 6). `within 0.1` counts runs "
      "whose estimate is within one grid step (0.1) of the truth in both parameters; `MLE` fits "
      "whose sigma is not identified (a flat profile likelihood) are left out of these "
      "columns." +
      off_grid_text(results) + "\n\n";
  text +=
      "**Summary** (the primary controller's steps, or every step for an estimate of the whole "
      "run, pooled over AIs; methods with identical cells share a row): median absolute "
      "errors and runs within 0.1 of the truth in both parameters.\n\n" +
      summary_table(results, methods) + "\n";
  if (!coverage.pooled.empty()) text += coverage_section_text(results, coverage);
  text += to_appendix(appendix, "Parameter recovery per AI", details,
                      "Per AI and controller, every method's estimates, the pooled fits' inverse "
                      "temperatures and standard errors, and the coverage per AI");
  return text;
}

}  // namespace abcirl::report
