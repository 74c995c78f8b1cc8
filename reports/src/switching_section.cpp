#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/switching_section.h>
#include <abcirl/results/naming.h>
#include <abcirl/world/geometry.h>

namespace abcirl::report {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFigureName = "fig11-switching";
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// One row of attribution.csv, the columns the section uses; NaN for "n/a".
struct AttributionRow {
  int ai = 0;
  double true_share = kMissing, inferred_share = kMissing, auroc = kMissing, naive_auroc = kMissing,
         f1 = kMissing, onset_error = kMissing, sigma = kMissing, primary_alpha = kMissing,
         secondary_alpha = kMissing, true_primary_alpha = kMissing, true_secondary_alpha = kMissing,
         labelled_primary_alpha = kMissing, labelled_secondary_alpha = kMissing,
         labelled_primary_sigma = kMissing;
  int inferred_onsets = 0;
  int controllers = 1;
  std::string model;
};

double number_or_missing(const CsvRow& row, std::size_t column) {
  return row.text(column) == "n/a" ? kMissing : row.number(column);
}

std::vector<AttributionRow> read_attribution(const fs::path& path) {
  const CsvTable table = CsvTable::read(path);
  std::vector<AttributionRow> rows;
  const auto column = [&](const char* name) { return table.column(name); };
  for (const CsvRow& row : table.rows()) {
    AttributionRow r;
    r.ai = static_cast<int>(row.integer(column("ai")));
    r.model = row.text(column("model"));
    r.true_share = number_or_missing(row, column("true_share"));
    r.inferred_share = number_or_missing(row, column("inferred_share"));
    r.auroc = number_or_missing(row, column("auroc"));
    r.naive_auroc = number_or_missing(row, column("naive_auroc"));
    r.f1 = number_or_missing(row, column("f1"));
    r.onset_error = number_or_missing(row, column("onset_error"));
    r.sigma = number_or_missing(row, column("sigma"));
    r.primary_alpha = number_or_missing(row, column("primary_alpha"));
    r.secondary_alpha = number_or_missing(row, column("secondary_alpha"));
    r.true_primary_alpha = number_or_missing(row, column("true_primary_alpha"));
    r.true_secondary_alpha = number_or_missing(row, column("true_secondary_alpha"));
    r.labelled_primary_alpha = number_or_missing(row, column("labelled_primary_alpha"));
    r.labelled_secondary_alpha = number_or_missing(row, column("labelled_secondary_alpha"));
    r.labelled_primary_sigma = number_or_missing(row, column("labelled_primary_sigma"));
    r.inferred_onsets = static_cast<int>(row.integer(column("inferred_onsets")));
    r.controllers = static_cast<int>(row.integer(column("controllers")));
    rows.push_back(std::move(r));
  }
  return rows;
}

// Median [quartiles] of the finite values, "n/a" without any.
std::string cell_of(const std::vector<double>& values, int decimals) {
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  return finite.empty() ? "n/a" : format_summary(summarize(finite), decimals);
}

template <typename Field>
std::vector<double> column_of(const std::vector<const AttributionRow*>& rows, Field field) {
  std::vector<double> values;
  for (const AttributionRow* row : rows) values.push_back(field(*row));
  return values;
}

// |estimate - truth| of the runs that prefer two controllers (the secondary's estimate means
// nothing otherwise).
std::vector<double> errors(const std::vector<const AttributionRow*>& rows, bool secondary,
                           bool labelled) {
  std::vector<double> values;
  for (const AttributionRow* row : rows) {
    if (secondary && row->controllers != 2) continue;
    const double estimate =
        labelled ? (secondary ? row->labelled_secondary_alpha : row->labelled_primary_alpha)
                 : (secondary ? row->secondary_alpha : row->primary_alpha);
    const double truth = secondary ? row->true_secondary_alpha : row->true_primary_alpha;
    values.push_back(std::abs(estimate - truth));
  }
  return values;
}

// R-squared of the MAP predictor on step vectors (docs/model.md 5) and the mean entropy over
// the steps of one label, from a run's per-step table, labelled by `labels`.
struct SubsetFit {
  double r2 = kMissing;
  double entropy = kMissing;
  int steps = 0;
};

SubsetFit subset_fit(const CsvTable& steps, const std::vector<bool>& labels, bool secondary) {
  const std::size_t observed = steps.column("observed_heading");
  const std::size_t map = steps.column("map_heading");
  const std::size_t entropy = steps.column("entropy");
  std::vector<Vec2> y, yhat;
  double entropy_sum = 0.0;
  for (std::size_t k = 0; k < steps.rows().size(); ++k) {
    if (labels[k] != secondary) continue;
    const CsvRow& row = steps.rows()[k];
    y.push_back(kStepLength * heading_vector(static_cast<int>(row.integer(observed))));
    yhat.push_back(kStepLength * heading_vector(static_cast<int>(row.integer(map))));
    entropy_sum += row.number(entropy);
  }
  SubsetFit fit;
  fit.steps = static_cast<int>(y.size());
  if (y.empty()) return fit;
  fit.entropy = entropy_sum / static_cast<double>(y.size());
  // The rule of r2.csv: n/a for fewer than 2 steps or observations without spread.
  const Measured r2 = r_squared(y, yhat);
  if (r2.exists()) fit.r2 = r2.value;
  return fit;
}

// Per-controller R-squared and entropy of the first method on recorded and on inferred labels,
// for the runs with per-step tables and switching.csv (set 1 of each AI by default).
std::string inferred_labels_table(const ResultSet& results) {
  if (results.methods.empty()) return "";
  const std::string& method = results.methods.front();
  MarkdownTable table({{"experiment"},
                       {"AI"},
                       {"controller"},
                       {"steps: recorded / inferred", Align::kRight},
                       {"R-squared (map): recorded / inferred", Align::kRight},
                       {"mean entropy (bits): recorded / inferred", Align::kRight}});
  int rows = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.has_secondary() || experiment.seeds.empty()) continue;
    for (const int ai : experiment.ais) {
      const fs::path run =
          experiment.folder / "runs" / run_folder_name(ai, experiment.seeds.front());
      const fs::path steps_path = run / "steps" / (method_slug(method) + ".csv");
      if (!fs::exists(steps_path) || !fs::exists(run / "switching.csv")) continue;
      const CsvTable steps = CsvTable::read(steps_path);
      const CsvTable switching = CsvTable::read(run / "switching.csv");
      if (steps.rows().size() != switching.rows().size()) {
        throw InputError(steps_path.string() + ": " + std::to_string(steps.rows().size()) +
                         " steps: expected " + std::to_string(switching.rows().size()) +
                         " as in switching.csv");
      }
      std::vector<bool> recorded, inferred;
      for (const CsvRow& row : switching.rows()) {
        recorded.push_back(row.text(switching.column("controller")) == "secondary");
        inferred.push_back(row.text(switching.column("inferred")) == "secondary");
      }
      for (const bool secondary : {false, true}) {
        const SubsetFit a = subset_fit(steps, recorded, secondary);
        const SubsetFit b = subset_fit(steps, inferred, secondary);
        table.add_row(
            {experiment.name, "AI " + std::to_string(ai), secondary ? "secondary" : "primary",
             std::to_string(a.steps) + " / " + std::to_string(b.steps),
             format_fixed_or_na(a.r2, 3) + " / " + format_fixed_or_na(b.r2, 3),
             format_fixed_or_na(a.entropy, 3) + " / " + format_fixed_or_na(b.entropy, 3)});
        ++rows;
      }
    }
  }
  if (rows == 0) return "";
  return "Per-controller results of `" + method +
         "` on the recorded and on the inferred labels (the Viterbi segmentation; set " +
         "1 of each AI, the runs with per-step tables):\n\n" + table.render() + "\n";
}

}  // namespace

std::optional<Figure> switching_figure(const ResultSet& results) {
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.has_secondary() || experiment.seeds.empty() || experiment.ais.empty()) {
      continue;
    }
    const int ai = experiment.ais.front();
    const long long set = experiment.seeds.front();
    const fs::path run = experiment.folder / "runs" / run_folder_name(ai, set);
    if (!fs::exists(run / "switching.csv") || !fs::exists(run / "trajectory.transitions.csv")) {
      continue;
    }
    const CsvTable steps = CsvTable::read(run / "switching.csv");
    const CsvTable transitions = CsvTable::read(run / "trajectory.transitions.csv");
    if (steps.rows().size() != transitions.rows().size()) {
      throw InputError((run / "switching.csv").string() + ": " +
                       std::to_string(steps.rows().size()) + " steps: expected " +
                       std::to_string(transitions.rows().size()) +
                       ", one per row of trajectory.transitions.csv");
    }
    const std::size_t x = transitions.column("x"), y = transitions.column("y");
    const std::size_t p = steps.column("p_secondary"), recorded = steps.column("controller");
    std::string path, onsets;
    bool previous_secondary = false;
    for (std::size_t k = 0; k < steps.rows().size(); ++k) {
      const CsvRow& step = transitions.rows()[k];
      const CsvRow& fit = steps.rows()[k];
      path += format_significant(step.number(x), 8) + " " + format_significant(step.number(y), 8) +
              " " + format_significant(fit.number(p), 6) + "\n";
      const bool secondary = fit.text(recorded) == "secondary";
      if (secondary && !previous_secondary) {
        onsets += format_significant(step.number(x), 8) + " " +
                  format_significant(step.number(y), 8) + "\n";
      }
      previous_secondary = secondary;
    }
    Figure figure;
    figure.name = kFigureName;
    figure.title = "Fig. 11: P(secondary) along one run";
    figure.caption = "Fig. 11. " + experiment.name + ", AI " + std::to_string(ai) +
                     ", obstacle set " + std::to_string(set) +
                     ": the robot's path coloured by the switching fit's P(secondary | "
                     "trajectory), inferred without the labels; circles mark the recorded "
                     "takeovers (docs/switching.md).";
    figure.data = {{"path.dat", path}, {"onsets.dat", onsets.empty() ? "NaN NaN\n" : onsets}};
    figure.script = svg_terminal(760, 680) + "set output " + gnuplot_quote(figure.name + ".svg") +
                    "\nset datafile missing 'NaN'\n"
                    "set title " +
                    gnuplot_quote(experiment.name + ", AI " + std::to_string(ai) + ", set " +
                                  std::to_string(set) + ": P(secondary) inferred without labels") +
                    "\nset size ratio -1\nset xlabel 'x'\nset ylabel 'y'\n"
                    "set cbrange [0:1]\nset cblabel 'P(secondary)'\n"
                    "set palette defined (0 '#0072B2', 0.5 '#CC79A7', 1 '#D55E00')\n"
                    "set key top left box opaque\n"
                    "plot 'path.dat' using 1:2:3 with lines lc palette lw 1.6 title 'path', \\\n"
                    "     'onsets.dat' using 1:2 with points pt 6 ps 1.4 lc rgb 'black' "
                    "title 'recorded takeover'\n";
    return figure;
  }
  return std::nullopt;
}

std::string switching_section(const ResultSet& results, const std::vector<Figure>& figures) {
  std::map<std::string, std::vector<AttributionRow>> tables;
  std::string model;
  for (const ExperimentResults& experiment : results.experiments) {
    const fs::path path = experiment.folder / "attribution.csv";
    if (!fs::exists(path)) continue;
    tables[experiment.name] = read_attribution(path);
    if (!tables[experiment.name].empty()) model = tables[experiment.name].front().model;
  }
  if (tables.empty()) return "";
  std::string text = "## 10. Who is in control: switches inferred without labels\n\n";
  text +=
      "Every run is refitted as two controllers taking turns, without the recorded `controller` "
      "labels (docs/switching.md; model `" +
      model +
      "`), then scored against them (attribution.csv, docs/formats.md). Cells: median "
      "[quartiles] over the runs. AUROC and F1 are over the runs with recorded secondary steps; "
      "naive AUROC scores the single-controller fit's per-step surprise. The false-switch rate "
      "is the inferred share of steps on runs without a secondary; \"2 controllers\" counts the "
      "runs where BIC prefers two. Alpha errors are |estimate - truth|, the labelled MLE "
      "(estimates.csv, `mle`) beside them as the bound; the secondary's only on runs that "
      "prefer two controllers.\n\n";
  MarkdownTable table({{"experiment"},
                       {"AI"},
                       {"runs with secondary", Align::kRight},
                       {"AUROC"},
                       {"naive AUROC"},
                       {"F1"},
                       {"onset error (steps)"},
                       {"inferred share (true)"},
                       {"invented takeovers", Align::kRight},
                       {"2 controllers", Align::kRight},
                       {"primary alpha error (labelled)"},
                       {"secondary alpha error (labelled)"}});
  for (const ExperimentResults& experiment : results.experiments) {
    const auto found = tables.find(experiment.name);
    if (found == tables.end()) continue;
    for (const int ai : experiment.ais) {
      std::vector<const AttributionRow*> rows, with_secondary;
      int invented = 0, two = 0;
      for (const AttributionRow& row : found->second) {
        if (row.ai != ai) continue;
        rows.push_back(&row);
        if (row.true_share > 0.0) with_secondary.push_back(&row);
        if (!(row.true_share > 0.0)) invented += row.inferred_onsets;
        two += row.controllers == 2 ? 1 : 0;
      }
      if (rows.empty()) continue;
      const auto field = [](double AttributionRow::*member) {
        return [member](const AttributionRow& row) { return row.*member; };
      };
      const std::string share =
          cell_of(column_of(rows, field(&AttributionRow::inferred_share)), 3) + " (" +
          cell_of(column_of(rows, field(&AttributionRow::true_share)), 3) + ")";
      table.add_row({experiment.name, "AI " + std::to_string(ai),
                     std::to_string(with_secondary.size()) + "/" + std::to_string(rows.size()),
                     cell_of(column_of(with_secondary, field(&AttributionRow::auroc)), 3),
                     cell_of(column_of(with_secondary, field(&AttributionRow::naive_auroc)), 3),
                     cell_of(column_of(with_secondary, field(&AttributionRow::f1)), 3),
                     cell_of(column_of(with_secondary, field(&AttributionRow::onset_error)), 2),
                     share, std::to_string(invented),
                     std::to_string(two) + "/" + std::to_string(rows.size()),
                     cell_of(errors(rows, false, false), 3) + " (" +
                         cell_of(errors(rows, false, true), 3) + ")",
                     experiment.has_secondary() ? cell_of(errors(rows, true, false), 3) + " (" +
                                                      cell_of(errors(rows, true, true), 3) + ")"
                                                : "n/a"});
    }
  }
  text += table.render() + "\n";
  text += inferred_labels_table(results);
  const Figure* figure = find_figure(figures, kFigureName);
  if (figure != nullptr) {
    text += "![" + figure->title + "](" + std::string(kFiguresFolder) + "/" + figure->name +
            ".svg)\n\n*" + figure->caption + "*\n\n";
  }
  return text;
}

}  // namespace abcirl::report
