// Section 4: the posterior predictive over epsilon.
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

// ---- 4. Epsilon ------------------------------------------------------------------------------

std::string epsilon_section(const ResultSet& results, const std::vector<Figure>& figures,
                            std::string& appendix) {
  std::string text = "## 4. Posterior predictive over epsilon\n\n";
  text +=
      "epsilon is the angle between the observed step and the step a posterior draw "
      "predicts (epsilon.csv, docs/model.md 5). Per run: P(eps = 0), P(eps <= 2), the mean angle "
      "in degrees and P(eps > 90) (nearly opposite moves); medians over the runs.\n\n";
  const std::vector<Column> columns = {{"AI"},
                                       {"method"},
                                       {"controller"},
                                       {"runs", Align::kRight},
                                       {"P(eps = 0)", Align::kRight},
                                       {"P(eps <= 2)", Align::kRight},
                                       {"mean eps", Align::kRight},
                                       {"P(eps > 90)", Align::kRight}};
  text += "Per-AI tables: [APPENDIX.md](APPENDIX.md#posterior-predictive-over-epsilon-per-ai).\n\n";
  appendix +=
      "## Posterior predictive over epsilon, per AI\n\n" +
      text.substr(text.find("\n\n") + 2, text.rfind("Per-AI tables") - text.find("\n\n") - 2);
  appendix += experiment_tables(
      results, columns, [](const ExperimentResults& experiment, MarkdownTable& table) {
        for_each_group(experiment, posterior_methods(experiment), controller_subsets(experiment),
                       [&](int ai, const std::string& method, const std::string& subset) {
                         const std::vector<const EpsilonRecord*> rows =
                             epsilon_rows(experiment, ai, method, subset);
                         if (rows.empty()) return;
                         std::vector<double> p0, p2, mean_eps, p90;
                         for (const EpsilonRecord* row : rows) {
                           const EpsilonSummary summary = summarize_epsilon(row->probability);
                           p0.push_back(summary.p0);
                           p2.push_back(summary.p_le2);
                           mean_eps.push_back(summary.mean);
                           p90.push_back(summary.p_gt90);
                         }
                         table.add_row({ai_text(ai), method, subset, std::to_string(rows.size()),
                                        summary_cell(p0, 3), summary_cell(p2, 3),
                                        summary_cell(mean_eps, 1), summary_cell(p90, 4)});
                       });
      });
  return led_by(text, figure_block(figures, "fig06-epsilon-log") +
                          figure_block(figures, "fig07-epsilon-first-bins"));
}

}  // namespace abcirl::report
