#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include <abcirl/analysis/grid_sensitivity.h>
#include <abcirl/analysis/method_labels.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/calibration_curves.h>
#include <abcirl/report/calibration_section.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRankFigure = "fig12-calibration-ranks";

// Result folders under `root` whose sidecar has kind `kind`, in natural order.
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

std::string coverage_cell(const Proportion& p) {
  if (p.total == 0) return "n/a";
  return format_percent(p.share, 0) + " [" + format_percent(p.low, 0) + ", " +
         format_percent(p.high, 0) + "]";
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

std::vector<R2Record> read_r2_rows(const fs::path& path) {
  const CsvTable table = CsvTable::read(path);
  const std::size_t predictor = table.column("predictor"), r2 = table.column("r2");
  return read_method_rows<R2Record>(table, [&](const CsvRow& row, R2Record& record) {
    record.predictor = row.text(predictor);
    if (row.text(r2) != "n/a") record.r2 = row.number(r2);
  });
}

// What the grid comparison reads of an estimates.csv: the alpha estimates.
std::vector<EstimateRecord> read_estimate_rows(const fs::path& path) {
  const CsvTable table = CsvTable::read(path);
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
  const GridSensitivity grids = compare_grids(*study, read_r2_rows(folder / "r2.csv"),
                                              read_estimate_rows(folder / "estimates.csv"));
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

}  // namespace

std::string calibration_section(const ResultSet& results, const std::vector<Figure>& figures) {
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
          read_calibration_table(folder / "calibration.csv");
      text += "### " + code_span(folder.filename().string()) + "\n\n" +
              calibration_opening(records) + calibration_tables(records) + coverage_text(records);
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
    for (const fs::path& folder : sensitivity) text += sensitivity_tables(results, folder);
  }
  return text;
}

std::optional<Figure> calibration_coverage_figure(const ResultSet& results) {
  const std::vector<fs::path> calibration = folders_of_kind(results.root, "calibration");
  if (calibration.empty()) return std::nullopt;
  return coverage_figure(read_calibration_table(calibration.front() / "calibration.csv"));
}

std::optional<Figure> calibration_figure(const ResultSet& results) {
  const std::vector<fs::path> calibration = folders_of_kind(results.root, "calibration");
  if (calibration.empty()) return std::nullopt;
  const std::vector<CalibrationGroup> groups =
      calibration_groups(read_calibration_table(calibration.front() / "calibration.csv"));
  if (groups.empty()) return std::nullopt;
  Figure figure;
  figure.name = kRankFigure;
  figure.title = "Fig. 12: rank histograms of the calibration experiment";
  const int rows = static_cast<int>(groups.size());
  figure.script = svg_terminal(1000, 300 * rows + 60) + "set output " +
                  gnuplot_quote(figure.name + ".svg") + "\nset multiplot\n";
  const PanelGrid grid(rows, 2, Box{0.07, 0.7, 0.08, 0.93}, 0.07, 0.16);
  std::vector<std::string> methods;
  for (const CalibrationGroup& group : groups) {
    for (const std::string& method : group.methods) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 2; ++c) {
      const CalibrationGroup& group = groups[static_cast<std::size_t>(r)];
      figure.script += place_panel(grid.panel(r, c));
      figure.script +=
          "set title " +
          gnuplot_quote(group.demonstrator + ": rank of " + (c == 0 ? "sigma" : "alpha")) +
          "\nset xrange [0:1]\nset yrange [0:*]\nset xlabel 'posterior CDF at the "
          "truth'\nset ylabel 'runs'\nunset key\n";
      std::vector<std::string> plots;
      for (const std::string& method : group.methods) {
        const CalibrationSummary s = summarize_calibration(group.rows.at(method));
        const auto& counts = c == 0 ? s.ranks_sigma : s.ranks_alpha;
        std::string data;
        for (int b = 0; b < kRankBins; ++b) {
          data += format_fixed((b + 0.5) / kRankBins, 2) + " " +
                  std::to_string(counts[static_cast<std::size_t>(b)]) + "\n";
        }
        const std::size_t colour = static_cast<std::size_t>(
            std::find(methods.begin(), methods.end(), method) - methods.begin());
        const std::string file = "ranks-" + std::to_string(r) + "-" + std::to_string(c) + "-" +
                                 std::to_string(colour) + ".dat";
        figure.data.push_back({file, data});
        plots.push_back(gnuplot_quote(file) + " using 1:2 with histeps lw 1.5 lc rgb " +
                        gnuplot_quote(method_color(colour)));
      }
      figure.script += "plot " + join(plots, ", ") + "\n";
    }
  }
  // The legend: one line per method, right of the panels.
  figure.script += "unset title\nunset xlabel\nunset ylabel\nunset border\nunset tics\n";
  figure.script += place_panel(Box{0.72, 0.99, 0.08, 0.93});
  figure.script += "set xrange [0:1]\nset yrange [0:1]\nset key left top reverse Left\n";
  std::vector<std::string> keys;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    keys.push_back("NaN with lines lw 2 lc rgb " + gnuplot_quote(method_color(k)) + " title " +
                   gnuplot_quote(short_method_label(methods[k])));
  }
  figure.script += "plot " + join(keys, ", ") + "\nunset multiplot\n";
  figure.caption =
      "Fig. 12. Histograms of the normalised ranks (posterior CDF at the truth) of sigma "
      "(left) and alpha (right) over the calibration runs, one line per method and one row "
      "per demonstrator. Calibrated posteriors give flat histograms at runs/10; a U shape is "
      "over-confidence, a hump under-confidence, a slope bias.";
  return figure;
}

}  // namespace abcirl::report
