#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include <abcirl/analysis/grid_sensitivity.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/calibration_curves.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/results/verified_files.h>

namespace abcirl::report {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRankFigure = "fig12-calibration-ranks";

std::string coverage_cell(const Proportion& p) {
  if (p.total == 0) return "n/a";
  return format_percent(p.share, 0) + " [" + format_percent(p.low, 0) + ", " +
         format_percent(p.high, 0) + "]";
}

// "apf-17" -> 17.
int draw_of(const std::string& ai) { return std::stoi(ai.substr(ai.find('-') + 1)); }

// The draws of the truth sample that every demonstrator of `groups` ran.
std::set<int> common_draws(const std::vector<CalibrationRecord>& records,
                           const std::vector<CalibrationGroup>& groups) {
  std::vector<std::set<int>> draws(groups.size());
  for (const CalibrationRecord& record : records) {
    const std::string who = demonstrator_of(record.ai);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].demonstrator == who) draws[g].insert(draw_of(record.ai));
    }
  }
  std::set<int> common = draws.front();
  for (const std::set<int>& d : draws) {
    std::set<int> both;
    std::set_intersection(common.begin(), common.end(), d.begin(), d.end(),
                          std::inserter(both, both.begin()));
    common = both;
  }
  return common;
}

// Recovery on the truths that every demonstrator ran, side by side: what changes when the data
// come from the model itself (rl) rather than from the APF controller.
std::string demonstrator_comparison(const std::vector<MethodDescription>& descriptions,
                                    const std::vector<CalibrationRecord>& records) {
  const std::vector<CalibrationGroup> groups = calibration_groups(records);
  if (groups.size() < 2) return "";
  const std::set<int> common = common_draws(records, groups);
  std::vector<MarkdownTable::Column> columns = {{"method"}};
  for (const char* parameter : {"sigma", "alpha"}) {
    for (const CalibrationGroup& group : groups) {
      columns.push_back(
          {"RMSE " + std::string(parameter) + ", " + group.demonstrator, Align::kRight});
    }
  }
  MarkdownTable table(columns);
  std::string finding;
  // Methods with identical cells share a row.
  std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> merged;
  for (const std::string& method : groups.front().methods) {
    std::vector<std::string> sigma_cells, alpha_cells;
    std::vector<double> sigma_rmse;
    for (const CalibrationGroup& group : groups) {
      std::vector<CalibrationRow> rows;
      for (const CalibrationRecord& record : records) {
        if (record.row.method == method && demonstrator_of(record.ai) == group.demonstrator &&
            common.count(draw_of(record.ai))) {
          rows.push_back(record.row);
        }
      }
      if (rows.empty()) {
        sigma_cells.push_back("n/a");
        alpha_cells.push_back("n/a");
        sigma_rmse.push_back(std::nan(""));
        continue;
      }
      const CalibrationSummary s = summarize_calibration(rows);
      sigma_cells.push_back(format_fixed_or_na(s.rmse_sigma, 3));
      alpha_cells.push_back(format_fixed_or_na(s.rmse_alpha, 3));
      sigma_rmse.push_back(s.rmse_sigma);
    }
    std::vector<std::string> cells = sigma_cells;
    cells.insert(cells.end(), alpha_cells.begin(), alpha_cells.end());
    const auto same = std::find_if(merged.begin(), merged.end(),
                                   [&](const auto& row) { return row.second == cells; });
    const std::string name = code_span(method_alias(descriptions, method));
    if (same != merged.end()) {
      same->first.push_back(name);
    } else {
      merged.push_back({{name}, cells});
    }
    const bool apf_and_rl =
        groups.front().demonstrator == "apf" && groups.back().demonstrator == "rl";
    if ((method == groups.front().methods.front() || method == "mle") && apf_and_rl &&
        std::isfinite(sigma_rmse.front()) && std::isfinite(sigma_rmse.back()) &&
        sigma_rmse.front() > 0.0) {
      finding += std::string(finding.empty() ? "The RMSE of sigma " : "; ") + "of " +
                 code_span(method) + " is " + format_fixed(sigma_rmse.front(), 3) +
                 " on the APF's data and " + format_fixed(sigma_rmse.back(), 3) +
                 " on the RL controller's own, so " +
                 format_percent(std::max(0.0, 1.0 - sigma_rmse.back() / sigma_rmse.front()), 0) +
                 " of its APF error is the APF being another controller";
    }
  }
  for (const auto& [names, cells] : merged) {
    std::vector<std::string> row = {join(names)};
    row.insert(row.end(), cells.begin(), cells.end());
    table.add_row(row);
  }
  if (!finding.empty()) {
    finding += "; the rest is inference error (the grid, the kernel, the data).";
  }
  return "#### Recovery under each demonstrator\n\nRMSE over the " + std::to_string(common.size()) +
         " truths that every demonstrator ran (the first draws of the sample), so the columns "
         "differ only in who made the data. " +
         finding + "\n\n" + table.render() + "\n";
}

std::string calibration_tables(const std::vector<CalibrationRecord>& records) {
  std::string text;
  for (const CalibrationGroup& group : calibration_groups(records)) {
    MarkdownTable table({{"method"},
                         {"runs", Align::kRight},
                         {"bias sigma", Align::kRight},
                         {"bias alpha", Align::kRight},
                         {"RMSE sigma", Align::kRight},
                         {"RMSE alpha", Align::kRight},
                         {"50% set covers", Align::kRight},
                         {"90% set covers", Align::kRight},
                         {"rank chi2 sigma", Align::kRight},
                         {"rank chi2 alpha", Align::kRight},
                         {"W1 sigma", Align::kRight},
                         {"W1 alpha", Align::kRight},
                         {"KL", Align::kRight}});
    // The distances of the truths to the grid: the root mean square of the first method's runs,
    // the median of the last's.
    double grid_distance = 0.0;
    double rms_distance = 0.0;
    std::string unidentified;
    for (const std::string& method : group.methods) {
      const CalibrationSummary s = summarize_calibration(group.rows.at(method));
      if (method == group.methods.front()) rms_distance = s.rms_grid_distance;
      grid_distance = s.median_grid_distance;
      // Runs whose sigma is not identified (the likelihood's flat profiles) have no sigma;
      // `apf-exact` has no estimate where its consistent set is empty, which coverage_text()
      // counts, so it is not listed with the pooled fits' flags.
      const bool exact = method == "apf-exact";
      if (s.sigma_estimates < s.runs && !exact) {
        unidentified += (unidentified.empty() ? "" : ", ") + code_span(method) + ": " +
                        std::to_string(s.runs - s.sigma_estimates) + " of " +
                        std::to_string(s.runs);
      }
      const std::string runs =
          std::to_string(s.runs) + (s.sigma_estimates < s.runs
                                        ? " (" + std::to_string(s.sigma_estimates) +
                                              (exact ? " with a set)" : " with sigma)")
                                        : "");
      table.add_row({code_span(method), runs, format_fixed_or_na(s.bias_sigma, 3),
                     format_fixed_or_na(s.bias_alpha, 3), format_fixed_or_na(s.rmse_sigma, 3),
                     format_fixed_or_na(s.rmse_alpha, 3), coverage_cell(s.coverage50),
                     coverage_cell(s.coverage90), format_fixed(s.chi_square_sigma, 1),
                     format_fixed(s.chi_square_alpha, 1), format_fixed_or_na(s.median_w1_sigma, 3),
                     format_fixed_or_na(s.median_w1_alpha, 3), format_fixed_or_na(s.median_kl, 2)});
    }
    text += "#### " + demonstrator_title(group.demonstrator) + "\n\n" + table.render() + "\n";
    if (!unidentified.empty()) {
      text +=
          "Runs \"with sigma\": the pooled fit flags sigma not identified where its profile "
          "varies by less than 1.92 nats (docs/model.md 6); such a run has no sigma estimate "
          "and no Wald set, and counts in the alpha columns only (" +
          unidentified + ").\n\n";
    }
    text += "Distance from a truth to its nearest grid cell (in (sigma, alpha)): median " +
            format_fixed(grid_distance, 3) + ", root mean square " + format_fixed(rms_distance, 3) +
            ", the least joint RMSE a cell estimate could reach.\n\n";
  }
  return text;
}

// The rows of a per-method table of a fine-grid folder: the run, method and subset columns,
// then what `read_rest` reads.
template <typename Record, typename ReadRest>
std::vector<Record> read_method_rows(const CsvTable& table, ReadRest read_rest) {
  const std::size_t ai = table.column("ai"), set = table.column("set"),
                    method = table.column("method"), subset = table.column("subset");
  std::vector<Record> rows;
  for (const CsvRow& row : table.rows()) {
    Record record;
    record.ai = static_cast<int>(row.integer(ai));
    record.set = row.integer(set);
    record.method = row.text(method);
    record.subset = row.text(subset);
    read_rest(row, record);
    rows.push_back(std::move(record));
  }
  return rows;
}

std::vector<R2Record> read_r2_rows(const fs::path& folder) {
  const CsvTable table = read_run_tables(folder, "r2.csv");
  const std::size_t predictor = table.column("predictor"), r2 = table.column("r2");
  return read_method_rows<R2Record>(table, [&](const CsvRow& row, R2Record& record) {
    record.predictor = row.text(predictor);
    if (row.text(r2) != "n/a") record.r2 = row.number(r2);
  });
}

// What the grid comparison reads of an estimates.csv: the alpha estimates.
std::vector<EstimateRecord> read_estimate_rows(const fs::path& folder) {
  const CsvTable table = read_run_tables(folder, "estimates.csv");
  const std::size_t alpha = table.column("alpha");
  return read_method_rows<EstimateRecord>(table, [&](const CsvRow& row, EstimateRecord& record) {
    if (row.text(alpha) != "n/a") record.alpha = row.number(alpha);
  });
}

std::string sensitivity_tables(const ResultSet& results, const fs::path& folder) {
  // fine-grid-experimentK is compared with the study's experimentK on the same sets.
  const std::string name = folder.filename().string();
  const std::size_t digits = name.find_last_not_of("0123456789");
  const std::string study_name = "experiment" + name.substr(digits + 1);
  const auto study = std::find_if(results.experiments.begin(), results.experiments.end(),
                                  [&](const ExperimentResults& e) { return e.name == study_name; });
  if (study == results.experiments.end()) return "";
  const GridSensitivity grids =
      compare_grids(*study, read_r2_rows(folder), read_estimate_rows(folder));
  MarkdownTable table(
      {{"method"}, {"AI"}, {"study grid", Align::kRight}, {"fine grid", Align::kRight}});
  for (const GridSensitivity::Medians& row : grids.medians) {
    table.add_row({code_span(row.method), "AI " + std::to_string(row.ai),
                   format_fixed_or_na(row.study, 3), format_fixed_or_na(row.fine, 3)});
  }
  std::string set_list;
  for (const long long s : grids.sets) {
    set_list += (set_list.empty() ? "" : ", ") + std::to_string(s);
  }
  std::string summary = "AI 2 has the lowest median in " +
                        format_ratio(grids.ai2_lowest_study, grids.compared) +
                        " methods on the study's grid and " +
                        format_ratio(grids.ai2_lowest_fine, grids.compared) + " on the fine grid";
  if (grids.median_study && grids.median_fine) {
    summary += "; the median over AIs and methods is " + format_fixed(*grids.median_study, 3) +
               " on the study's grid and " + format_fixed(*grids.median_fine, 3) +
               " on the fine grid";
  }
  const auto pooled_alpha = [](const std::optional<double>& value) {
    return value ? format_fixed(*value, 3) : std::string("n/a");
  };
  summary += ". AI 2's pooled alpha (grid methods, all steps, median over runs and methods): " +
             pooled_alpha(grids.ai2_alpha_study) + " on the study's grid, " +
             pooled_alpha(grids.ai2_alpha_fine) + " on the fine grid (truth 0.98).";
  const std::string& subset = grids.subset;
  return "#### " + study_name + " against " + code_span(name) + " (" + subset +
         " controller's steps, obstacle sets " + set_list + ")\n\nMedian " +
         code_span(kMainPredictor) + " R-squared:\n\n" + table.render() + "\n" + summary + "\n\n";
}

// The typed descriptions of the methods a results folder's experiment.json lists (the
// calibration folder is not one of the results' experiments); empty for results written before
// sidecars described their methods.
std::vector<MethodDescription> folder_methods(const fs::path& folder) {
  const fs::path sidecar = folder / "experiment.json";
  const nlohmann::json json = nlohmann::json::parse(read_file(sidecar));
  if (!json.contains("method_descriptions")) return {};
  return read_method_descriptions(json["method_descriptions"].dump(), sidecar.string());
}

}  // namespace

std::vector<fs::path> folders_of_kind(const fs::path& root, const std::string& kind) {
  std::vector<fs::path> folders;
  if (!fs::is_directory(root)) return folders;
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const fs::path sidecar = entry.path() / "experiment.json";
    if (!entry.is_directory() || !fs::exists(sidecar)) continue;
    try {
      if (nlohmann::json::parse(read_file(sidecar)).at("kind") == kind) {
        folders.push_back(entry.path());
      }
    } catch (const nlohmann::json::exception&) {
      continue;  // not ours to judge: load_results() reports damaged sidecars
    }
  }
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  return folders;
}

std::string calibration_section(const ResultSet& results, const std::vector<Figure>& figures,
                                std::string& appendix) {
  const std::vector<fs::path> calibration = folders_of_kind(results.root, "calibration");
  const std::vector<fs::path> sensitivity = folders_of_kind(results.root, "sensitivity");
  if (calibration.empty() && sensitivity.empty()) return "";
  std::string text = "## 8. Calibration and off-grid truths\n\n";
  if (!calibration.empty()) {
    text +=
        "Truths (sigma, alpha) drawn from a continuous uniform prior (experiments/configs/"
        "calibration.json: the box the grid's cells cover), demonstrated by the APF controller "
        "and by the LMDP policy with beta drawn from a log-uniform prior, so that almost no "
        "truth sits on a cell. For "
        "each method its *run-level* posterior is compared with the truth: for the grid "
        "methods and `likelihood` the product of their per-step posteriors over all steps "
        "(the pooling whose argmax is the pooled estimate of section 6); for `smc` its "
        "weighted particles (a kernel density estimate of them on the fine grid); for `mle` the "
        "Wald normal of the pooled fit; `reference` is the "
        "LMDP likelihood's posterior with beta integrated out over the demonstrator's prior "
        "(Laplace in the weights, libs/likelihood/reference_posterior.h); `apf-exact` (APF runs) "
        "is the uniform posterior on the parameters whose APF controller reproduces every "
        "heading. All are binned on one fine grid (0.025 in "
        "sigma and alpha). Point estimates are those of estimates.csv (the pooled cell, the "
        "particle mean, the MLE; the reference's mean). A credible set is the highest-"
        "posterior bins up to the level (whole cells for grid methods; the Wald ellipse for "
        "`mle`); coverage is the share of runs whose truth lies in it, with Wilson 95% "
        "intervals; a calibrated method covers 50% and 90%. Ranks are the posterior CDF at "
        "the truth of each marginal (the normalised rank statistic of simulation-based "
        "calibration, Talts et al. 2018, in the limit of many posterior draws), binned in "
        "10; chi2 is Pearson's statistic against uniform ranks (16.9 is its 95% point). W1 "
        "and KL(reference || method) are medians over runs, on the fine grid (the method's "
        "mass mixed with 1e-6 of the uniform so KL stays finite), measured from `apf-exact` on "
        "the APF runs where its set is not empty and from `reference` elsewhere.\n\n";
    for (const fs::path& folder : calibration) {
      const std::vector<CalibrationRecord> records =
          read_calibration_table(read_run_tables(folder, "calibration.csv"));
      const std::vector<MethodDescription> descriptions = folder_methods(folder);
      const std::string name = code_span(folder.filename().string());
      text += "### " + name + "\n\n" + calibration_opening(descriptions, records) +
              demonstrator_comparison(descriptions, records) +
              section_helpers::to_appendix(
                  appendix, "Calibration per demonstrator: " + folder.filename().string(),
                  calibration_tables(records) + coverage_text(descriptions, records),
                  "Bias, RMSE, coverage at 50% and 90% and at every level, rank statistics and "
                  "distances per demonstrator and method");
      if (const Figure* curves = find_figure(figures, kCoverageFigure);
          curves && folder == calibration.front()) {
        text += "![" + curves->title + "](figures/" + curves->name + ".svg)\n\n*" +
                curves->caption + "*\n\n";
      }
    }
    const Figure* figure = find_figure(figures, kRankFigure);
    if (figure) {
      text += "![" + figure->title + "](figures/" + figure->name + ".svg)\n\n*" + figure->caption +
              "*\n\n";
    }
  }
  if (!sensitivity.empty()) {
    text +=
        "### Grid sensitivity\n\nThe grid methods on a finer grid (sigma and alpha in steps of "
        "0.05, alpha up to 1, so that AI 2's alpha 0.98 is 0.02 from a cell rather than 0.03 "
        "beyond the last one) against the study's grid, on the same runs: how much of claims "
        "1 (AI 2 hardest) and 5 (the alpha = 1 secondary hardest) comes from where the grid "
        "ends.\n\n";
    std::string tables;
    for (const fs::path& folder : sensitivity) tables += sensitivity_tables(results, folder);
    text += section_helpers::to_appendix(appendix, "Grid sensitivity per experiment", tables,
                                         "Median R-squared per method and AI on both grids, and "
                                         "AI 2's pooled alpha");
  }
  return text;
}

std::optional<Figure> calibration_coverage_figure(const ResultSet& results) {
  const std::vector<fs::path> calibration = folders_of_kind(results.root, "calibration");
  if (calibration.empty()) return std::nullopt;
  return coverage_figure(
      folder_methods(calibration.front()),
      read_calibration_table(read_run_tables(calibration.front(), "calibration.csv")));
}

namespace {

std::string num(double value) { return format_significant(value, 8); }

// Points at which Fig. 12 evaluates each empirical CDF of the ranks.
constexpr int kEcdfPoints = 100;

// F_n(u) - u of the ranks at u = k / kEcdfPoints: the ECDF-difference plot of simulation-based
// calibration (Saeilynoja et al. 2022), zero for perfectly uniform ranks.
std::vector<double> ecdf_difference(std::vector<double> ranks) {
  std::sort(ranks.begin(), ranks.end());
  std::vector<double> difference;
  std::size_t below = 0;
  for (int k = 0; k <= kEcdfPoints; ++k) {
    const double u = static_cast<double>(k) / kEcdfPoints;
    while (below < ranks.size() && ranks[below] <= u) ++below;
    difference.push_back(static_cast<double>(below) / static_cast<double>(ranks.size()) - u);
  }
  return difference;
}

// Every demonstrator's ECDF differences of the ranks of sigma and alpha, per method; the runs
// of each demonstrator; and the largest |difference| or 95% band, for one y range.
struct EcdfCurves {
  std::vector<std::array<std::vector<std::pair<std::string, std::vector<double>>>, 2>> curves;
  std::vector<int> runs;
  double extent = 0.05;
};

EcdfCurves ecdf_curves(const std::vector<CalibrationGroup>& groups) {
  EcdfCurves ecdf;
  for (const CalibrationGroup& group : groups) {
    std::array<std::vector<std::pair<std::string, std::vector<double>>>, 2> panel;
    int runs = 0;
    for (const std::string& method : group.methods) {
      for (int c = 0; c < 2; ++c) {
        std::vector<double> ranks;
        for (const CalibrationRow& row : group.rows.at(method)) {
          const Measured& rank = c == 0 ? row.rank_sigma : row.rank_alpha;
          if (rank.exists()) ranks.push_back(rank.value);
        }
        if (ranks.empty()) continue;
        runs = std::max(runs, static_cast<int>(ranks.size()));
        const std::vector<double> difference = ecdf_difference(ranks);
        for (const double d : difference) ecdf.extent = std::max(ecdf.extent, std::abs(d));
        panel[static_cast<std::size_t>(c)].push_back({method, difference});
      }
    }
    ecdf.extent = std::max(ecdf.extent, 1.358 / std::sqrt(std::max(runs, 1)));
    ecdf.curves.push_back(panel);
    ecdf.runs.push_back(runs);
  }
  return ecdf;
}

// Every method of the groups, in order of first appearance.
std::vector<std::string> calibration_methods(const std::vector<CalibrationGroup>& groups) {
  std::vector<std::string> methods;
  for (const CalibrationGroup& group : groups) {
    for (const std::string& method : group.methods) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
  }
  return methods;
}

// One panel of Fig. 12: row r (a demonstrator), column c (0 sigma, 1 alpha), the 95% band of
// `runs` uniform ranks behind one line per method; the lines' data go to `figure`.
void add_ecdf_panel(const std::vector<MethodDescription>& descriptions,
                    const CalibrationGroup& group, int r, int c, bool bottom, const Box& box,
                    double extent, int runs,
                    const std::vector<std::pair<std::string, std::vector<double>>>& curves,
                    Figure& figure) {
  // The band within which a uniform sample's ECDF stays with 95% probability (the
  // Kolmogorov-Smirnov bound 1.358 / sqrt(n)).
  const double band = 1.358 / std::sqrt(std::max(runs, 1));
  figure.script += "unset object\n" + place_panel(box);
  figure.script += "set object 1 rect from graph 0, first " + num(-band) + " to graph 1, first " +
                   num(band) + " fc rgb '#dddddd' fs solid 1.0 noborder behind\n";
  figure.script +=
      "set title " +
      gnuplot_quote(group.demonstrator + " demonstrator: rank of " + (c == 0 ? "sigma" : "alpha")) +
      " offset 0,-0.4\nset xrange [0:1]\nset yrange [" + num(-extent) + ":" + num(extent) + "]\n" +
      (bottom ? "set xlabel 'u (posterior CDF at the truth)'\n" : "unset xlabel\n") +
      (c == 0 ? "set ylabel 'ECDF(u) - u'\n" : "unset ylabel\n") + "unset key\n";
  std::vector<std::string> plots;
  for (const auto& [method, difference] : curves) {
    std::string data;
    for (int k = 0; k <= kEcdfPoints; ++k) {
      data += format_fixed(static_cast<double>(k) / kEcdfPoints, 2) + " " +
              num(difference[static_cast<std::size_t>(k)]) + "\n";
    }
    const std::string file = "ecdf-" + std::to_string(r) + "-" + std::to_string(c) + "-" +
                             std::to_string(plots.size()) + ".dat";
    figure.data.push_back({file, data});
    plots.push_back(gnuplot_quote(file) + " using 1:2 with lines lw 1.4 lc rgb " +
                    gnuplot_quote(method_color(method, find_method(descriptions, method))));
  }
  plots.push_back("0 with lines dt 2 lc rgb '#555555'");
  figure.script += "plot " + join(plots, ", ") + "\n";
}

// The legend of Fig. 12 inside the canvas, below the panels (screen height `legend_top`).
std::string calibration_legend(const std::vector<MethodDescription>& descriptions,
                               const std::vector<std::string>& methods, double legend_top) {
  std::string script =
      "unset object\nunset title\nunset xlabel\nunset ylabel\nunset border\n"
      "unset tics\n";
  script += place_panel(Box{0.02, 0.98, 0.0, legend_top});
  script +=
      "set xrange [0:1]\nset yrange [0:1]\nset key center center horizontal "
      "maxcols 4 samplen 2.5 width 2\n";
  std::vector<std::string> keys;
  for (const std::string& method : methods) {
    keys.push_back("NaN with lines lw 2 lc rgb " +
                   gnuplot_quote(method_color(method, find_method(descriptions, method))) +
                   " title " + gnuplot_quote(method_alias(descriptions, method)));
  }
  keys.push_back("NaN with boxes fs solid 1.0 lc rgb '#dddddd' title 'uniform ranks, 95% band'");
  return script + "plot " + join(keys, ", ") + "\nunset multiplot\n";
}

}  // namespace

std::optional<Figure> calibration_figure(const ResultSet& results) {
  const std::vector<fs::path> calibration = folders_of_kind(results.root, "calibration");
  if (calibration.empty()) return std::nullopt;
  const std::vector<CalibrationGroup> groups = calibration_groups(
      read_calibration_table(read_run_tables(calibration.front(), "calibration.csv")));
  if (groups.empty()) return std::nullopt;
  Figure figure;
  figure.name = kRankFigure;
  figure.title = "Fig. 12: calibration of the ranks (ECDF difference) per demonstrator";
  const std::vector<std::string> methods = calibration_methods(groups);
  const int rows = static_cast<int>(groups.size());
  const int legend_rows = (static_cast<int>(methods.size()) + 4) / 4;
  const int height = 60 + 220 * rows + 60 * (rows - 1) + 60 + 22 * legend_rows;
  const double legend_top = (22.0 * legend_rows + 16.0) / height;
  figure.script = svg_terminal(1000, height) + "set output " + gnuplot_quote(figure.name + ".svg") +
                  "\nset multiplot\n";
  const PanelGrid grid(rows, 2, Box{0.08, 0.98, legend_top + 50.0 / height, 1.0 - 50.0 / height},
                       0.07, 60.0 / height);
  const EcdfCurves ecdf = ecdf_curves(groups);
  const double extent = 1.08 * ecdf.extent;
  const std::vector<MethodDescription> descriptions = folder_methods(calibration.front());
  for (int r = 0; r < rows; ++r) {
    const auto row = static_cast<std::size_t>(r);
    for (int c = 0; c < 2; ++c) {
      add_ecdf_panel(descriptions, groups[row], r, c, r == rows - 1, grid.panel(r, c), extent,
                     ecdf.runs[row], ecdf.curves[row][static_cast<std::size_t>(c)], figure);
    }
  }
  figure.script += calibration_legend(descriptions, methods, legend_top);
  figure.caption =
      "Fig. 12. Calibration of the run-level posteriors: for each demonstrator (rows, named in "
      "the panel titles as in the tables above) and "
      "parameter (columns), the empirical CDF of the normalised ranks (the posterior CDF at the "
      "truth) over the calibration runs minus the uniform CDF, one line per method. Calibrated "
      "posteriors stay inside the grey band (where a uniform sample of that many ranks stays "
      "with 95% probability, Kolmogorov-Smirnov); a line above the band at small u and below "
      "it at large u is over-confidence, the reverse under-confidence, one sign throughout a "
      "bias. One y range for all panels.";
  return figure;
}

}  // namespace abcirl::report
