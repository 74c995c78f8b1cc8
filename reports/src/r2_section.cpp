// Sections 2-3: R-squared of the three predictors, and against the share of primary control.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/format.h>
#include <abcirl/core/version.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace section_helpers;

namespace {

// ---- 2. R-squared ----------------------------------------------------------------------------

std::vector<std::string> predictors_of(const ResultSet& results) {
  std::vector<std::string> predictors;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const R2Record& row : experiment.r2) {
      if (std::find(predictors.begin(), predictors.end(), row.predictor) == predictors.end()) {
        predictors.push_back(row.predictor);
      }
    }
  }
  // The study's measure first.
  const auto main = std::find(predictors.begin(), predictors.end(), kMainPredictor);
  if (main != predictors.end()) std::rotate(predictors.begin(), main, main + 1);
  return predictors;
}

std::vector<double> subset_steps(const ExperimentResults& experiment, int ai,
                                 const std::string& method, const std::string& subset,
                                 const std::string& predictor) {
  std::vector<double> steps;
  for (const R2Record& row : experiment.r2) {
    if (row.ai == ai && row.method == method && row.subset == subset &&
        row.predictor == predictor && row.n_steps > 0) {
      steps.push_back(row.n_steps);
    }
  }
  return steps;
}

}  // namespace

std::string r2_section(const ResultSet& results, const std::vector<Figure>& figures,
                       std::string& appendix) {
  std::string text = "## 2. R-squared of the three predictors\n\n";
  const std::vector<std::string> predictors = predictors_of(results);
  text += "R-squared (r2.csv, column `r2`, step vectors) per run, for " +
          code_span_list(predictors) +
          "; `> 0` and `> 0.5` count the runs above 0 (better than the mean step) and above 0.5 "
          "(the study's Figs. 3-4). `steps` is the median number of the controller's steps per "
          "run.\n\n";
  std::vector<Column> columns = {{"AI"}, {"method"}, {"controller"}, {"steps", Align::kRight}};
  for (const std::string& predictor : predictors) {
    columns.push_back({predictor, Align::kRight});
    columns.push_back({"> 0", Align::kRight});
    columns.push_back({"> 0.5", Align::kRight});
  }
  text += "Per-AI tables: [APPENDIX.md](APPENDIX.md#r-squared-per-ai).\n\n";
  appendix +=
      "## R-squared per AI\n\n" +
      text.substr(text.find("\n\n") + 2, text.rfind("Per-AI tables") - text.find("\n\n") - 2);
  appendix += experiment_tables(
      results, columns, [&](const ExperimentResults& experiment, MarkdownTable& table) {
        for_each_group(experiment, posterior_methods(experiment), controller_subsets(experiment),
                       [&](int ai, const std::string& method, const std::string& subset) {
                         const std::vector<double> steps =
                             subset_steps(experiment, ai, method, subset, predictors.front());
                         if (steps.empty()) return;
                         std::vector<std::string> row = {ai_text(ai), method, subset,
                                                         format_fixed(median(steps), 0)};
                         for (const std::string& predictor : predictors) {
                           const std::vector<double> values =
                               r2_values(experiment, ai, method, subset, predictor);
                           const int n = static_cast<int>(values.size());
                           row.push_back(summary_cell(values, 3));
                           row.push_back(format_ratio(count_above(values, 0.0), n));
                           row.push_back(format_ratio(count_above(values, 0.5), n));
                         }
                         table.add_row(row);
                       });
      });
  // The absolute-position variant, compactly: it says almost nothing.
  MarkdownTable positions({{"experiment"},
                           {"predictor"},
                           {"runs", Align::kRight},
                           {"r2_positions", Align::kRight},
                           {"lowest", Align::kRight}});
  std::vector<double> every_position;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const std::string& predictor : predictors) {
      std::vector<double> values;
      for (const std::string& method : posterior_methods(experiment)) {
        const auto part = r2_position_values(experiment, method, "primary", predictor);
        values.insert(values.end(), part.begin(), part.end());
      }
      if (values.empty()) continue;
      every_position.insert(every_position.end(), values.begin(), values.end());
      positions.add_row({experiment.name, predictor, std::to_string(values.size()),
                         summary_cell(values, 5),
                         format_fixed(*std::min_element(values.begin(), values.end()), 5)});
    }
  }
  if (!every_position.empty()) {
    text +=
        "**R-squared on absolute positions** (column `r2_positions`, the study's variant as "
        "printed; docs/model.md 5) is near 1 for any predictor that stays within a step of "
        "the truth, so it does not separate methods: over " +
        std::to_string(every_position.size()) +
        " runs x methods x predictors (primary controller) its lowest value is " +
        format_fixed(*std::min_element(every_position.begin(), every_position.end()), 5) + ".\n\n";
    text += to_appendix(appendix, "R-squared on absolute positions", positions.render() + "\n",
                        "Per experiment and predictor");
  }
  std::string lead;
  for (const std::string name :
       {"fig03-r2", "fig04-r2-positive", "fig03-r2-map", "fig03-r2-one-step-ahead"}) {
    lead += figure_block(figures, name);
  }
  return led_by(text, lead);
}

// ---- 3. R-squared against primary share --------------------------------------------------------

std::string share_section(const ResultSet& results, const std::vector<Figure>& figures,
                          std::string& appendix) {
  std::string text = "## 3. R-squared against the share of primary control\n\n";
  text += "Per run, R-squared (`" + std::string(kMainPredictor) +
          "`, all steps) against the share of steps made by the primary controller (the "
          "study's Fig. 5), and their Pearson correlation over the runs of each group (`n/a` "
          "when either has no spread, e.g. without a secondary controller).\n\n";
  const std::vector<Column> columns = {{"AI"},
                                       {"method"},
                                       {"runs", Align::kRight},
                                       {"primary share", Align::kRight},
                                       {"R-squared (all steps)", Align::kRight},
                                       {"Pearson r", Align::kRight}};
  text +=
      "Per-AI tables: "
      "[APPENDIX.md](APPENDIX.md#r-squared-against-the-share-of-primary-control-per-ai).\n\n";
  appendix +=
      "## R-squared against the share of primary control, per AI\n\n" +
      text.substr(text.find("\n\n") + 2, text.rfind("Per-AI tables") - text.find("\n\n") - 2);
  appendix += experiment_tables(
      results, columns, [](const ExperimentResults& experiment, MarkdownTable& table) {
        for (const int ai : experiment.ais) {
          for (const std::string& method : posterior_methods(experiment)) {
            const SharePoints points =
                r2_against_share(experiment, ai, method, "all", kMainPredictor);
            if (points.share.empty()) continue;
            table.add_row({ai_text(ai), method, std::to_string(points.share.size()),
                           summary_cell(points.share, 3), summary_cell(points.r2, 3),
                           format_fixed_or_na(pearson_correlation(points.share, points.r2), 2)});
          }
        }
      });
  return led_by(text, figure_block(figures, "fig05-r2-vs-primary-share"));
}

}  // namespace abcirl::report
