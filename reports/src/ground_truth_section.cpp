// Section 1: the ground-truth controllers and their behaviour.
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
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace section_helpers;

// ---- 1. Ground truth -------------------------------------------------------------------------

std::string ground_truth_section(const ResultSet& results, const std::vector<Figure>& figures) {
  std::string text = "## 1. Ground-truth controllers and their behaviour\n\n";
  text +=
      "The study's Table 1 (sigma, alpha per AI; runs.csv), and what the controllers did in "
      "each run: steps recorded (the run ends at N or after the sixth goal), goals "
      "collected, collisions (steps that start within 0.5 of an obstacle, docs/model.md 1) and "
      "the share of steps the primary controller made.\n\n";
  MarkdownTable table({{"experiment"},
                       {"AI"},
                       {"sigma", Align::kRight},
                       {"alpha", Align::kRight},
                       {"secondary alpha", Align::kRight},
                       {"runs", Align::kRight},
                       {"steps", Align::kRight},
                       {"goals collected", Align::kRight},
                       {"all 6 goals", Align::kRight},
                       {"collisions", Align::kRight},
                       {"primary share", Align::kRight}});
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : experiment.ais) {
      const std::vector<const RunRecord*> runs = run_rows(experiment, ai);
      std::vector<double> steps, goals, collisions, share;
      std::set<std::string> sigmas, alphas, secondaries;
      int finished = 0;
      for (const RunRecord* run : runs) {
        steps.push_back(run->steps);
        goals.push_back(run->goals_collected);
        collisions.push_back(run->collisions);
        share.push_back(run->primary_share);
        sigmas.insert(format_parameter(run->sigma));
        alphas.insert(format_parameter(run->alpha));
        secondaries.insert(run->secondary_alpha ? format_parameter(*run->secondary_alpha) : "n/a");
        if (run->goals_collected >= 6) ++finished;
      }
      table.add_row({experiment.name, ai_text(ai), join({sigmas.begin(), sigmas.end()}),
                     join({alphas.begin(), alphas.end()}),
                     join({secondaries.begin(), secondaries.end()}), std::to_string(runs.size()),
                     summary_cell(steps, 0), summary_cell(goals, 1),
                     format_ratio(finished, static_cast<int>(runs.size())),
                     summary_cell(collisions, 1), summary_cell(share, 3)});
    }
  }
  text += table.render() + "\n";
  return led_by(text,
                figure_block(figures, "fig01-fields") + figure_block(figures, "fig02-posteriors"));
}

}  // namespace abcirl::report
