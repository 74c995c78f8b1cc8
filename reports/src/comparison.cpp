// Section 2: every method scored out of sample, per experiment and controller, with paired
// differences to the study's own method.
#include <algorithm>
#include <cmath>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {

std::string comparison_section(const ResultSet& results) {
  std::string text = "## Out-of-sample comparison of the methods\n\n";
  const std::vector<std::string> study = study_methods(results);
  const std::string reference = study.empty() ? std::string() : study.front();
  text +=
      "Every method forecasts the heading of step t from what it knew before t, and is scored "
      "on the heading observed (scores.csv, held_out.csv; docs/formats.md):\n\n"
      "- **log score**: the mean over a run's steps (t >= 1) of log q_t(h_t), in nats, where "
      "q_t(h) = sum_i p_{t-1,i} [h*_{t,i} = h] is the posterior of step t - 1 pushed through "
      "step t's RL headings (a windowed scheme: its window ending at t - 1), mixed with a "
      "uniform distribution of weight " +
      format_fixed(kPredictiveFloor, 2) + " over the 360 headings so that a miss costs log(" +
      format_fixed(kPredictiveFloor, 2) +
      "/360) = " + format_fixed(std::log(kPredictiveFloor / 360.0), 2) +
      " rather than minus infinity; the uniform distribution itself scores log(1/360) = " +
      format_fixed(-std::log(360.0), 2) +
      ";\n"
      "- **angular error**: the mean angle in degrees between the forecast's most probable "
      "heading and the observed one;\n"
      "- **in-sample log score**: the same score under the posterior of step t itself, for "
      "contrast (what the study's measures reward);\n"
      "- **held-out**: fitted on the first half of an AI's obstacle sets (the pooled estimate "
      "of estimates.csv, median over those runs: a grid cell, or the `mle` fit) and scored "
      "as a point forecast, smoothed the same way, on every step of the other half;\n"
      "- baselines: `U` (uniform-prior), the flat posterior's forecast, and `T` (true-theta), "
      "the RL controller at the run's true parameters, whose angular error measures the misfit "
      "between the APF controller that made the data and the one-step LMDP controller every "
      "method fits (a fitted theta can come closer). A point forecast scores "
      "-0.01 on a hit and -10.5 on a miss, so `T` and the held-out fits can have a worse log "
      "score than a spread-out forecast with fewer exact hits.\n\n";
  if (!reference.empty()) {
    text += "`vs " + method_alias(reference) +
            "`: the median paired difference of the log score (runs paired by AI and obstacle "
            "set) to the study's " +
            code_span(reference) +
            " with its bootstrap 95% interval (2000 resamples, fixed seed); an interval that "
            "excludes 0 is a difference.\n\n";
  }
  std::vector<std::string> legend;
  for (const ExperimentResults& experiment : results.experiments) {
    const std::vector<const ExperimentResults*> one = {&experiment};
    for (const std::string& subset : controller_subsets(experiment)) {
      MarkdownTable table({{"method"},
                           {"runs", Align::kRight},
                           {"log score", Align::kRight},
                           {"vs " + method_alias(reference), Align::kRight},
                           {"angular error", Align::kRight},
                           {"in-sample log score", Align::kRight},
                           {"held-out log score", Align::kRight},
                           {"held-out angular error", Align::kRight}});
      std::vector<std::string> methods = scored_methods(experiment, Metric::kLogScore);
      for (const std::string& method : scored_methods(experiment, Metric::kHeldOutLogScore)) {
        if (std::find(methods.begin(), methods.end(), method) != methods.end()) continue;
        // Held-out-only methods (the pooled MLE) go before the baselines.
        const auto baseline = std::find_if(methods.begin(), methods.end(), [](const auto& m) {
          return m == kUniformBaseline || m == kTruthBaseline;
        });
        methods.insert(baseline, method);
      }
      for (const std::string& method : methods) {
        if (std::find(legend.begin(), legend.end(), method) == legend.end())
          legend.push_back(method);
        const auto values = [&](Metric metric) {
          return metric_values(one, 0, method, subset, metric);
        };
        const std::vector<double> scores = values(Metric::kLogScore);
        const std::vector<double> held = values(Metric::kHeldOutLogScore);
        if (scores.empty() && held.empty()) continue;
        std::string versus = "n/a";
        if (!reference.empty() && method != reference) {
          if (const auto d =
                  compare_methods(one, 0, method, reference, subset, Metric::kLogScore)) {
            versus = format_difference(*d, 4);
          }
        }
        table.add_row({code_span(method_alias(method)),
                       std::to_string(std::max(scores.size(), held.size())),
                       format_summary(summarize(scores), 3), versus,
                       format_summary(summarize(values(Metric::kAngularError)), 2),
                       format_summary(summarize(values(Metric::kInSampleLogScore)), 3),
                       format_summary(summarize(held), 3),
                       format_summary(summarize(values(Metric::kHeldOutAngularError)), 2)});
      }
      text += "### " + experiment_title(experiment) + ", " + subset + " controller\n\n" +
              table.render() + "\n";
    }
  }
  text += "Aliases: " + method_legend(legend) + ".\n\n";
  return text;
}

}  // namespace abcirl::report
