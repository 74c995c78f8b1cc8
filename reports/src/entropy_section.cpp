// Section 5: posterior entropy.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <abcirl/analysis/pooled_distributions.h>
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

// ---- 5. Entropy ------------------------------------------------------------------------------

namespace {

// Two sentences from the table's own numbers: the methods with the lowest and the highest
// median of the runs' mean entropy (every experiment, the primary controller), and the median
// share of steps within 0.01 bit of the maximum.
std::string entropy_finding(const ResultSet& results) {
  std::optional<std::pair<std::string, double>> low, high;
  std::vector<double> near;
  for (const std::string& method : results.methods) {
    std::vector<double> means;
    for (const ExperimentResults& experiment : results.experiments) {
      for (const EntropyRecord* row : entropy_rows(experiment, 0, method, "primary")) {
        means.push_back(row->mean);
        near.push_back(row->near_max_share);
      }
    }
    if (means.empty()) continue;
    const double m = median(means);
    if (!low || m < low->second) low = std::make_pair(method, m);
    if (!high || m > high->second) high = std::make_pair(method, m);
  }
  if (!low) return "";
  return "Over every experiment's primary controller the lowest median of the runs' mean "
         "entropy is " +
         code_span(method_alias(results, low->first)) + "'s, " + format_fixed(low->second, 3) +
         " bits, and the highest " + code_span(method_alias(results, high->first)) + "'s, " +
         format_fixed(high->second, 3) + " bits, of a maximum 7.129. The median run has " +
         format_percent(median(near), 1) +
         " of its steps within 0.01 bit of the maximum, a posterior still nearly uniform.\n\n";
}

}  // namespace

std::string entropy_section(const ResultSet& results, const std::vector<Figure>& figures,
                            std::string& appendix) {
  std::string text = "## 5. Posterior entropy\n\n";
  text +=
      "Entropy of each step's posterior in bits (entropy.csv; the maximum, a uniform "
      "posterior on 140 cells, is log2 140 = 7.129). Per run: the mean and the median over "
      "the controller's steps, and the share of steps within 0.01 bit of the maximum; "
      "`below 4 bits` is the share of all the group's steps under 4 bits (from the "
      "histograms).\n\n";
  const std::vector<Column> columns = {{"AI"},
                                       {"method"},
                                       {"controller"},
                                       {"runs", Align::kRight},
                                       {"mean", Align::kRight},
                                       {"median", Align::kRight},
                                       {"near maximum", Align::kRight},
                                       {"below 4 bits", Align::kRight}};
  text += "Per-AI tables: [APPENDIX.md](APPENDIX.md#posterior-entropy-per-ai).\n\n";
  const std::string finding = entropy_finding(results);
  appendix +=
      "## Posterior entropy, per AI\n\n" +
      text.substr(text.find("\n\n") + 2, text.rfind("Per-AI tables") - text.find("\n\n") - 2);
  appendix += experiment_tables(
      results, columns, [](const ExperimentResults& experiment, MarkdownTable& table) {
        for_each_group(experiment, posterior_methods(experiment), controller_subsets(experiment),
                       [&](int ai, const std::string& method, const std::string& subset) {
                         const std::vector<const EntropyRecord*> rows =
                             entropy_rows(experiment, ai, method, subset);
                         if (rows.empty()) return;
                         std::vector<double> means, medians, near;
                         for (const EntropyRecord* row : rows) {
                           means.push_back(row->mean);
                           medians.push_back(row->median);
                           near.push_back(row->near_max_share);
                         }
                         table.add_row({ai_text(ai), method, subset, std::to_string(rows.size()),
                                        summary_cell(means, 3), summary_cell(medians, 3),
                                        summary_cell(near, 3),
                                        format_percent(share_of_steps_below(rows, 4.0), 1)});
                       });
      });
  return led_by(text, figure_block(figures, "fig08-entropy-histograms") +
                          figure_block(figures, "fig09-entropy-series") + finding);
}

}  // namespace abcirl::report
