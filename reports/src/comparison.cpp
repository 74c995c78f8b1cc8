// Section 2: every method scored out of sample, per experiment and controller, with paired
// differences to the study's own method.
#include <algorithm>
#include <cmath>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using section_helpers::to_appendix;

namespace {

// The median over runs of a method's forecast temperature (scores.csv or held_out.csv), with
// its name, e.g. "gamma 10"; "n/a" without one.
std::string temperature_cell(const ExperimentResults& experiment, const std::string& method,
                             const std::string& subset, bool held) {
  std::vector<double> values;
  std::string name;
  const auto add = [&](const ForecastScoreRecord& row) {
    if (row.method != method || row.subset != subset || !row.temperature) return;
    values.push_back(*row.temperature);
    name = row.temperature_name;
  };
  if (held) {
    for (const HeldOutRecord& row : experiment.held_out) add(row);
  } else {
    for (const ScoreRecord& row : experiment.scores) add(row);
  }
  if (values.empty()) return "n/a";
  return name + " " + format_significant(median(values), 3);
}

// "= alias" when every held-out row of `method` copies another method's forecast.
std::string identical_note(const ResultSet& results, const ExperimentResults& experiment,
                           const std::string& method) {
  std::string origin;
  for (const HeldOutRecord& row : experiment.held_out) {
    if (row.method != method) continue;
    if (row.identical_to.empty()) return "";
    origin = row.identical_to;
  }
  return origin.empty() ? "" : " (= " + method_alias(results, origin) + ")";
}

// What the section's tables show: the scores, the temperature, the held-out fit, the baselines
// and, with a study method, the paired difference to it.
std::string comparison_intro(const ResultSet& results, const std::string& reference) {
  std::string text =
      "Every method forecasts the heading of step t as a distribution over the 360 headings "
      "before it sees the step, from its posterior after step t - 1 and its own observation "
      "model (docs/model.md 5, \"Forecasts\"), and is scored on the heading observed, on "
      "every step (scores.csv, held_out.csv; docs/formats.md):\n\n"
      "- **log score**: the mean of log q_t(h_t) in nats (higher is better; the uniform "
      "distribution scores log(1/360) = " +
      format_fixed(-std::log(360.0), 3) +
      "); no floor is mixed in;\n"
      "- **CRPS**: the circular continuous ranked probability score in degrees, E d(H, h_t) - "
      "E d(H, H') / 2 with d the angle between headings (lower is better; 45 for the uniform "
      "distribution); **spread** is its second term E d(H, H'), the forecast's sharpness;\n"
      "- **temperature**: what sets the forecast's sharpness, the median over runs of the "
      "kernel's gamma, a Gaussian kernel's scale s (of the previous step) or the policy's beta;\n"
      "- **mode error**, a point forecast's score: the angle between the forecast's most "
      "probable heading and the observed one;\n"
      "- **held-out**: fitted on the first half of an AI's obstacle sets (theta: the median "
      "pooled estimate; the temperature: the median of the training runs'), then forecast on "
      "every step of the other half; methods that forecast identically by construction are "
      "marked `(= ...)`;\n"
      "- baselines: `U` 1/360 for every heading; `PP` the uniform grid prior through the "
      "study's kernel (what grid ABC forecasts before it has seen a step); `OR` the LMDP policy "
      "at the true theta with beta fitted on earlier steps (what the methods' model does with "
      "the truth plugged in, not a ceiling); `TC` the APF controller that made the data with an "
      "exponential noise model fitted on earlier steps, an upper reference (the data are "
      "deterministic given it).\n\n";
  if (!reference.empty()) {
    text += "`vs " + method_alias(results, reference) +
            "`: the median paired difference of the log score (runs paired by AI and obstacle "
            "set) to the study's " +
            code_span(reference) +
            " with its 95% interval from a cluster bootstrap over obstacle sets (2000 "
            "resamples, fixed seed; docs/model.md 5, \"Intervals\"); an interval that excludes "
            "0 is a difference.\n\n";
  }
  return text;
}

// The methods scored in `experiment`, in table order: held-out-only methods (the pooled MLE)
// go before the baselines.
std::vector<std::string> compared_methods(const ExperimentResults& experiment) {
  std::vector<std::string> methods = scored_methods(experiment, Metric::kLogScore);
  for (const std::string& method : scored_methods(experiment, Metric::kHeldOutLogScore)) {
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) continue;
    const auto baseline =
        std::find_if(methods.begin(), methods.end(), [](const auto& m) { return is_baseline(m); });
    methods.insert(baseline, method);
  }
  return methods;
}

// The median paired log-score difference of `method` to `reference`; "n/a" for the reference
// itself, without a reference, or without paired runs.
std::string versus_cell(const std::vector<const ExperimentResults*>& one, const std::string& method,
                        const std::string& reference, const std::string& subset) {
  if (reference.empty() || method == reference) return "n/a";
  const auto d = compare_methods(one, 0, method, reference, subset, Metric::kLogScore);
  return d ? format_difference(*d, 4) : "n/a";
}

// One experiment's table for one controller subset; `legend` collects every method shown.
MarkdownTable comparison_table(const ResultSet& results, const ExperimentResults& experiment,
                               const std::string& subset, const std::string& reference,
                               std::vector<std::string>& legend) {
  MarkdownTable table({{"method"},
                       {"runs", Align::kRight},
                       {"temperature", Align::kRight},
                       {"log score", Align::kRight},
                       {"vs " + method_alias(results, reference), Align::kRight},
                       {"CRPS", Align::kRight},
                       {"spread", Align::kRight},
                       {"mode error", Align::kRight},
                       {"held-out temperature", Align::kRight},
                       {"held-out log score", Align::kRight},
                       {"held-out CRPS", Align::kRight}});
  const std::vector<const ExperimentResults*> one = {&experiment};
  for (const std::string& method : compared_methods(experiment)) {
    if (std::find(legend.begin(), legend.end(), method) == legend.end()) legend.push_back(method);
    const auto values = [&](Metric metric) {
      return metric_values(one, 0, method, subset, metric);
    };
    const std::vector<double> scores = values(Metric::kLogScore);
    const std::vector<double> held = values(Metric::kHeldOutLogScore);
    if (scores.empty() && held.empty()) continue;
    std::vector<double> spread;
    for (const ScoreRecord& row : experiment.scores) {
      if (row.method == method && row.subset == subset && row.spread) {
        spread.push_back(*row.spread);
      }
    }
    table.add_row(
        {code_span(method_alias(results, method)),
         std::to_string(std::max(scores.size(), held.size())),
         temperature_cell(experiment, method, subset, false), format_summary(summarize(scores), 3),
         versus_cell(one, method, reference, subset),
         format_summary(summarize(values(Metric::kCrps)), 2), format_summary(summarize(spread), 1),
         format_summary(summarize(values(Metric::kModeError)), 2),
         temperature_cell(experiment, method, subset, true),
         format_summary(summarize(held), 3) + identical_note(results, experiment, method),
         format_summary(summarize(values(Metric::kHeldOutCrps)), 2)});
  }
  return table;
}

}  // namespace

std::string comparison_section(const ResultSet& results, std::string& appendix) {
  const std::vector<std::string> study = study_methods(results);
  const std::string reference = study.empty() ? std::string() : study.front();
  std::string text =
      "## Out-of-sample comparison of the methods\n\n" + comparison_intro(results, reference);
  std::vector<std::string> legend;
  std::string tables;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const std::string& subset : controller_subsets(experiment)) {
      tables += "### " + experiment_title(experiment) + ", " + subset + " controller\n\n" +
                comparison_table(results, experiment, subset, reference, legend).render() + "\n";
    }
  }
  if (tables.empty()) return text;
  text += to_appendix(appendix, "Out-of-sample comparison per experiment and controller",
                      "Aliases: " + method_legend(results, legend) + ".\n\n" + tables,
                      "Every method per experiment and controller, with its temperature, spread, "
                      "mode error and paired difference to the study's method");
  return text;
}

}  // namespace abcirl::report
