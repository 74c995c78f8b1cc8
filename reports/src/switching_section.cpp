#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/switching_section.h>
#include <abcirl/results/naming.h>
#include <abcirl/results/verified_files.h>
#include <abcirl/world/geometry.h>

namespace abcirl::report {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFigureName = "fig11-switching";
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// One row of attribution.csv, the columns the section uses; NaN for "n/a".
struct AttributionRow {
  int ai = 0;
  long long set = 0;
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

std::vector<AttributionRow> read_attribution(const fs::path& folder) {
  const CsvTable table = read_run_tables(folder, "attribution.csv");
  // abcirl writes a row for every run: a header alone is a table cut short or emptied.
  if (table.rows().empty()) {
    throw InputError(table.source() + ": no rows (a header only): expected one for every run");
  }
  std::vector<AttributionRow> rows;
  const auto column = [&](const char* name) { return table.column(name); };
  // One row a run is the run's fit; the others (candidate rules, ablations, baselines) are
  // the rule study's (rule_study_table).
  const bool roles =
      std::find(table.header().begin(), table.header().end(), "role") != table.header().end();
  for (const CsvRow& row : table.rows()) {
    if (roles && row.text(column("role")) != "fit") continue;
    AttributionRow r;
    r.ai = static_cast<int>(row.integer(column("ai")));
    r.set = row.integer(column("set"));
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
      if (!fs::exists(stored_file(steps_path)) || !fs::exists(stored_file(run / "switching.csv"))) {
        continue;
      }
      const CsvTable steps = read_verified_table(steps_path);
      const CsvTable switching = read_verified_table(run / "switching.csv");
      if (steps.rows().size() != switching.rows().size()) {
        throw InputError(stored_file(steps_path).string() + ": " +
                         std::to_string(steps.rows().size()) + " steps: expected " +
                         std::to_string(switching.rows().size()) + " as in switching.csv");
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

// Result folders under `root` of kind "switching" (a takeover rule unlike the study's,
// experiment4.json), in name order.
std::vector<fs::path> rule_study_folders(const fs::path& root) {
  std::vector<fs::path> folders;
  if (!fs::is_directory(root)) return folders;
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const fs::path sidecar = entry.path() / "experiment.json";
    if (!entry.is_directory() || !fs::exists(sidecar) ||
        !stores_run_tables(entry.path(), "attribution.csv")) {
      continue;
    }
    try {
      if (nlohmann::json::parse(read_file(sidecar)).at("kind") == "switching") {
        folders.push_back(entry.path());
      }
    } catch (const nlohmann::json::exception&) {
      continue;  // not ours to judge: load_results() reports damaged sidecars
    }
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// Per experiment x AI x row of attribution.csv (the fit, each candidate rule, the ablations
// and the baselines): the median [quartiles] of each score over the runs, and how often BIC
// chose each candidate.
std::string rule_study_table(const fs::path& folder) {
  const CsvTable table = read_run_tables(folder, "attribution.csv");
  const auto column = [&](const char* name) { return table.column(name); };
  struct Group {
    std::string experiment, role, model;
    int ai = 0;
    std::vector<double> auroc, f1, brier, recall;
    int chosen = 0, runs = 0;
  };
  std::vector<Group> groups;
  std::map<std::string, std::string> fit_rule;  // "ai,set" -> the rule the fit chose
  for (const CsvRow& row : table.rows()) {
    if (row.text(column("role")) == "fit") {
      fit_rule[row.text(column("ai")) + "," + row.text(column("set"))] = row.text(column("model"));
    }
  }
  for (const CsvRow& row : table.rows()) {
    const int ai = static_cast<int>(row.integer(column("ai")));
    const std::string role = row.text(column("role")), model = row.text(column("model"));
    auto found = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.ai == ai && g.role == role && g.model == model;
    });
    if (found == groups.end()) {
      groups.push_back({row.text(column("experiment")), role, model, ai, {}, {}, {}, {}, 0, 0});
      found = groups.end() - 1;
    }
    found->auroc.push_back(number_or_missing(row, column("auroc")));
    found->f1.push_back(number_or_missing(row, column("f1")));
    found->brier.push_back(number_or_missing(row, column("brier")));
    found->recall.push_back(number_or_missing(row, column("takeover_recall")));
    ++found->runs;
    if (role == "candidate" &&
        fit_rule[row.text(column("ai")) + "," + row.text(column("set"))] == model) {
      ++found->chosen;
    }
  }
  MarkdownTable out({{"experiment"},
                     {"AI"},
                     {"row"},
                     {"model"},
                     {"AUROC"},
                     {"F1"},
                     {"Brier"},
                     {"takeovers found"},
                     {"chosen by BIC", Align::kRight}});
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.ai < b.ai; });
  for (const Group& g : groups) {
    out.add_row(
        {g.experiment, "AI " + std::to_string(g.ai), g.role, "`" + g.model + "`",
         cell_of(g.auroc, 3), cell_of(g.f1, 3), cell_of(g.brier, 4), cell_of(g.recall, 3),
         g.role == "candidate" ? std::to_string(g.chosen) + "/" + std::to_string(g.runs) : ""});
  }
  return out.render() + "\n";
}

// The learned rules as fitted (the candidate rows): median dwell summary and hazard.
std::string learned_rule_table(const fs::path& folder) {
  const CsvTable table = read_run_tables(folder, "attribution.csv");
  const auto column = [&](const char* name) { return table.column(name); };
  std::map<std::pair<int, std::string>, std::vector<const CsvRow*>> rules;
  for (const CsvRow& row : table.rows()) {
    if (row.text(column("role")) != "candidate" || row.text(column("rule")) == "fixed") continue;
    rules[{static_cast<int>(row.integer(column("ai"))), row.text(column("rule"))}].push_back(&row);
  }
  if (rules.empty()) return "";
  MarkdownTable out({{"AI"},
                     {"dwell model"},
                     {"dwell mean"},
                     {"dwell sd"},
                     {"dwell 10% / 90%"},
                     {"hazard at distance 0.5 / 1 / 1.5"}});
  for (const auto& [key, rows] : rules) {
    std::vector<double> mean, sd, q10, q90, h05, h1, h15;
    for (const CsvRow* row : rows) {
      mean.push_back(number_or_missing(*row, column("dwell_mean")));
      sd.push_back(number_or_missing(*row, column("dwell_sd")));
      q10.push_back(number_or_missing(*row, column("dwell_q10")));
      q90.push_back(number_or_missing(*row, column("dwell_q90")));
      const double a = number_or_missing(*row, column("hazard_intercept"));
      const double b = number_or_missing(*row, column("hazard_slope"));
      const auto h = [&](double d) { return 1.0 / (1.0 + std::exp(-(a + b * d))); };
      h05.push_back(h(0.5));
      h1.push_back(h(1.0));
      h15.push_back(h(1.5));
    }
    out.add_row({"AI " + std::to_string(key.first), key.second, cell_of(mean, 1), cell_of(sd, 1),
                 cell_of(q10, 0) + " / " + cell_of(q90, 0),
                 cell_of(h05, 2) + " / " + cell_of(h1, 2) + " / " + cell_of(h15, 2)});
  }
  return out.render() + "\n";
}

// The rule study's part of the section: every folder of kind "switching".
std::string rule_study(const fs::path& root) {
  std::string text;
  for (const fs::path& folder : rule_study_folders(root)) {
    const std::string name = folder.filename().string();
    text += "### A takeover rule unlike the study's: " + name + "\n\n";
    text +=
        "The runs of `" + name +
        "` switch by a stochastic rule (its config's `secondary`, docs/model.md 3) that none of "
        "the switching fit's models is. Rows: `fit` is the run's fit (the candidate BIC "
        "chose), `candidate` each rule it compared, `ablation` the fixed rule with a wrong "
        "trigger (0.8, 1.2) or none, `baseline` the fixed rule's labels read off the "
        "trajectory with no controller model (`rule-only`) and the single-controller "
        "surprise (`naive`, a ranking only). Brier is the mean squared error of P(secondary); "
        "a takeover counts as found when at least half of its steps are labelled secondary. "
        "AUROC ranks steps and says nothing about the labels: where F1 is 0 it is not the "
        "headline. Cells: median [quartiles] over the runs.\n\n";
    try {
      const nlohmann::json rule =
          nlohmann::json::parse(read_file(folder / "experiment.json")).at("config").at("secondary");
      const auto dwell = rule.at("dwell");
      text += "The true rule: the secondary (alpha " + format_double(rule.at("alpha")) +
              ") takes over with probability " + format_double(rule.at("hazard")) +
              " at each free decision with an obstacle within " +
              format_double(rule.at("trigger_distance")) + ", for a dwell uniform on " +
              std::to_string(dwell.at(0).get<int>()) + ".." +
              std::to_string(dwell.at(1).get<int>()) + " decisions.\n\n";
    } catch (const nlohmann::json::exception&) {
      // A sidecar without the rule: the tables stand alone.
    }
    text += rule_study_table(folder);
    const std::string learned = learned_rule_table(folder);
    if (!learned.empty()) {
      text +=
          "The learned rules as fitted (candidate rows; medians [quartiles] over the "
          "runs; the hazard is P(takeover) at a free decision with the nearest obstacle "
          "at that distance):\n\n" +
          learned;
    }
  }
  return text;
}

}  // namespace

namespace {

// One run of Fig. 11: its experiment, AI and set, and the F1 of its inferred labels.
struct SwitchingExample {
  const ExperimentResults* experiment = nullptr;
  int ai = 0;
  long long set = 0;
  double f1 = 0.0;
  double auroc = 0.0;
};

// The path coloured by P(secondary) and the recorded takeovers of one run, as data files; the
// largest |x| or |y| of the path into `extent`.
bool example_data(const SwitchingExample& example, Figure& figure, int panel, double& extent) {
  const fs::path run =
      example.experiment->folder / "runs" / run_folder_name(example.ai, example.set);
  if (!fs::exists(stored_file(run / "switching.csv")) ||
      !fs::exists(stored_file(run / "trajectory.transitions.csv"))) {
    return false;
  }
  const CsvTable steps = read_verified_table(run / "switching.csv");
  const CsvTable transitions = read_verified_table(run / "trajectory.transitions.csv");
  if (steps.rows().size() != transitions.rows().size()) {
    throw InputError(stored_file(run / "switching.csv").string() + ": " +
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
    extent = std::max({extent, std::abs(step.number(x)), std::abs(step.number(y))});
    path += format_significant(step.number(x), 8) + " " + format_significant(step.number(y), 8) +
            " " + format_significant(fit.number(p), 6) + "\n";
    const bool secondary = fit.text(recorded) == "secondary";
    if (secondary && !previous_secondary) {
      onsets += format_significant(step.number(x), 8) + " " +
                format_significant(step.number(y), 8) + "\n";
    }
    previous_secondary = secondary;
  }
  figure.data.push_back({"path-" + std::to_string(panel) + ".dat", path});
  figure.data.push_back(
      {"onsets-" + std::to_string(panel) + ".dat", onsets.empty() ? "NaN NaN\n" : onsets});
  return true;
}

// Every run with recorded takeovers, ranked by how well its labels were inferred (F1, then
// AUROC): the typical one is the median, the hardest the lowest.
std::vector<SwitchingExample> ranked_examples(const ResultSet& results) {
  std::vector<SwitchingExample> examples;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.has_secondary() || !stores_run_tables(experiment.folder, "attribution.csv")) {
      continue;
    }
    for (const AttributionRow& row : read_attribution(experiment.folder)) {
      if (!(row.true_share > 0.0) || !std::isfinite(row.f1)) continue;
      examples.push_back(
          {&experiment, row.ai, row.set, row.f1, std::isfinite(row.auroc) ? row.auroc : 0.0});
    }
  }
  std::stable_sort(examples.begin(), examples.end(),
                   [](const SwitchingExample& a, const SwitchingExample& b) {
                     return a.f1 != b.f1 ? a.f1 < b.f1 : a.auroc < b.auroc;
                   });
  return examples;
}

// Panel c of Fig. 11: `which` run's path from its data files, the colour bar beside the last.
std::string example_panel(const char* which, const SwitchingExample& example, int c,
                          const Box& box) {
  std::string script = place_panel(box);
  script += "set title " +
            gnuplot_quote(std::string(which) + ": " + example.experiment->name + ", AI " +
                          std::to_string(example.ai) + ", set " + std::to_string(example.set) +
                          ", F1 " + format_significant(example.f1, 3)) +
            "\n" + (c == 0 ? "set ylabel 'y'\nunset colorbox\n" : "unset ylabel\n");
  if (c == 1) {
    script +=
        "set colorbox user origin screen 0.88, screen 0.16 size screen 0.015, screen "
        "0.74\nset cblabel 'P(secondary)'\n";
  }
  const std::string n = std::to_string(c);
  return script + "plot 'path-" + n +
         ".dat' using 1:2:3 with lines lc palette lw 1.6 notitle, 'onsets-" + n +
         ".dat' using 1:2 with points pt 6 ps 1.4 lc rgb 'black' notitle\n";
}

}  // namespace

std::optional<Figure> switching_figure(const ResultSet& results) {
  const std::vector<SwitchingExample> examples = ranked_examples(results);
  if (examples.empty()) return std::nullopt;
  const std::array<std::pair<const char*, SwitchingExample>, 2> shown = {
      std::pair{"typical", examples[examples.size() / 2]}, std::pair{"hardest", examples.front()}};
  Figure figure;
  figure.name = kFigureName;
  figure.title = "Fig. 11: P(secondary) along a typical and the hardest run";
  // One square range for both panels that holds both paths.
  double extent = 30.0;
  for (int c = 0; c < 2; ++c) {
    if (!example_data(shown[static_cast<std::size_t>(c)].second, figure, c, extent)) {
      return std::nullopt;
    }
  }
  const std::string range = "[" + format_significant(-std::ceil(extent + 2.0), 6) + ":" +
                            format_significant(std::ceil(extent + 2.0), 6) + "]";
  std::string script = svg_terminal(1100, 620) + "set output " +
                       gnuplot_quote(figure.name + ".svg") +
                       "\nset datafile missing 'NaN'\nset multiplot\n"
                       "set cbrange [0:1]\nset palette defined (0 '#0072B2', 0.5 '#CC79A7', 1 "
                       "'#D55E00')\nset size ratio -1\nset xrange " +
                       range + "\nset yrange " + range + "\nset xlabel 'x'\n";
  const PanelGrid grid(1, 2, {0.06, 0.86, 0.16, 0.9}, 0.06, 0.0);
  std::string caption;
  for (int c = 0; c < 2; ++c) {
    const auto& [which, example] = shown[static_cast<std::size_t>(c)];
    script += example_panel(which, example, c, grid.panel(0, c));
    caption += std::string(c ? "; the hardest, " : "the typical run, ") + example.experiment->name +
               ", AI " + std::to_string(example.ai) + ", obstacle set " +
               std::to_string(example.set) + " (F1 " + format_significant(example.f1, 3) + ")";
  }
  // The legend inside the canvas, under the panels.
  script +=
      "unset title\nunset xlabel\nunset ylabel\nunset border\nunset tics\nunset colorbox\n"
      "set size noratio\n" +
      place_panel({0.06, 0.86, 0.01, 0.08}) +
      "set xrange [0:1]\nset yrange [0:1]\nset key center center horizontal\n"
      "plot NaN with lines lw 2 lc rgb '#CC79A7' title 'path, coloured by P(secondary)', "
      "NaN with points pt 6 ps 1.4 lc rgb 'black' title 'recorded takeover'\n"
      "unset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 11. The robot's path coloured by the switching fit's P(secondary | "
      "trajectory), inferred without the labels, on " +
      caption + ": of " + std::to_string(examples.size()) +
      " runs with recorded takeovers, ranked by the F1 of the inferred labels, the "
      "median and the lowest. Circles mark the recorded takeovers "
      "(docs/switching.md); one scale on both panels.";
  return figure;
}

namespace {

// What the attribution table shows, for the switching fit's `model`.
std::string attribution_intro(const std::string& model) {
  return "Every run is refitted as two controllers taking turns, without the recorded "
         "`controller` labels (docs/switching.md; model `" +
         model +
         "`), then scored against them (attribution.csv, docs/formats.md). Cells: median "
         "[quartiles] over the runs. AUROC and F1 are over the runs with recorded secondary "
         "steps; naive AUROC scores the single-controller fit's per-step surprise. The "
         "false-switch rate is the inferred share of steps on runs without a secondary; \"2 "
         "controllers\" counts the runs where BIC prefers two. Alpha errors are |estimate - "
         "truth|, the labelled MLE (estimates.csv, `mle`) beside them as the bound; the "
         "secondary's only on runs that prefer two controllers.\n\n";
}

// The attribution table's row of one AI of `experiment` from its attribution.csv rows; none
// when the AI has no rows.
std::optional<std::vector<std::string>> attribution_row(const ExperimentResults& experiment, int ai,
                                                        const std::vector<AttributionRow>& table) {
  std::vector<const AttributionRow*> rows, with_secondary;
  int invented = 0, two = 0;
  for (const AttributionRow& row : table) {
    if (row.ai != ai) continue;
    rows.push_back(&row);
    if (row.true_share > 0.0) with_secondary.push_back(&row);
    if (!(row.true_share > 0.0)) invented += row.inferred_onsets;
    two += row.controllers == 2 ? 1 : 0;
  }
  if (rows.empty()) return std::nullopt;
  const auto field = [](double AttributionRow::*member) {
    return [member](const AttributionRow& row) { return row.*member; };
  };
  const std::string share = cell_of(column_of(rows, field(&AttributionRow::inferred_share)), 3) +
                            " (" + cell_of(column_of(rows, field(&AttributionRow::true_share)), 3) +
                            ")";
  return std::vector<std::string>{
      experiment.name,
      "AI " + std::to_string(ai),
      std::to_string(with_secondary.size()) + "/" + std::to_string(rows.size()),
      cell_of(column_of(with_secondary, field(&AttributionRow::auroc)), 3),
      cell_of(column_of(with_secondary, field(&AttributionRow::naive_auroc)), 3),
      cell_of(column_of(with_secondary, field(&AttributionRow::f1)), 3),
      cell_of(column_of(with_secondary, field(&AttributionRow::onset_error)), 2),
      share,
      std::to_string(invented),
      std::to_string(two) + "/" + std::to_string(rows.size()),
      cell_of(errors(rows, false, false), 3) + " (" + cell_of(errors(rows, false, true), 3) + ")",
      experiment.has_secondary() ? cell_of(errors(rows, true, false), 3) + " (" +
                                       cell_of(errors(rows, true, true), 3) + ")"
                                 : "n/a"};
}

}  // namespace

std::string switching_section(const ResultSet& results, const std::vector<Figure>& figures,
                              std::string& appendix) {
  std::map<std::string, std::vector<AttributionRow>> tables;
  std::string model;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!stores_run_tables(experiment.folder, "attribution.csv")) continue;
    tables[experiment.name] = read_attribution(experiment.folder);
    if (!tables[experiment.name].empty()) model = tables[experiment.name].front().model;
  }
  if (tables.empty()) return "";
  std::string text = "## 10. Who is in control: switches inferred without labels\n\n";
  if (const Figure* figure = find_figure(figures, kFigureName)) {
    text += "![" + figure->title + "](" + std::string(kFiguresFolder) + "/" + figure->name +
            ".svg)\n\n*" + figure->caption + "*\n\n";
  }
  text += attribution_intro(model);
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
      if (auto row = attribution_row(experiment, ai, found->second)) table.add_row(std::move(*row));
    }
  }
  text += table.render() + "\n";
  text += section_helpers::to_appendix(
      appendix, "Who is in control: per controller, and a takeover rule unlike the study's",
      inferred_labels_table(results) + rule_study(results.root),
      "Per-controller results on the recorded and the inferred labels, and the switching fit on "
      "a stochastic takeover rule (its rule study and learned rules)");
  return text;
}

}  // namespace abcirl::report
