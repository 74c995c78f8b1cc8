// The report's first page: what was found, the verdicts, where this reproduction departs
// from the study, and the methods at a glance on out-of-sample scores.
#include <algorithm>
#include <cmath>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/analysis/grid_extent.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
namespace {

using Column = MarkdownTable::Column;

std::string summary_bullets(const ResultSet& results, const std::vector<Claim>& claims) {
  const std::vector<const ExperimentResults*> experiments = experiment_list(results);
  const std::vector<std::string> methods = posterior_methods(results);
  const std::vector<std::string> study = study_methods(results);
  std::string text;
  const auto bullet = [&](const std::string& line) { text += "- " + line + "\n"; };

  int reproduced = 0, partly = 0, not_reproduced = 0;
  for (const Claim& claim : claims) {
    if (claim.verdict == Verdict::kReproduced) ++reproduced;
    if (claim.verdict == Verdict::kPartly) ++partly;
    if (claim.verdict == Verdict::kNotReproduced) ++not_reproduced;
  }
  bullet("Of the study's " + std::to_string(claims.size()) + " claims checked here, " +
         std::to_string(reproduced) + " are reproduced, " + std::to_string(partly) +
         " partly and " + std::to_string(not_reproduced) + " not (table below).");

  // Every method against the flat posterior, out of sample.
  const DirectionCounts versus_uniform =
      count_directions(experiments, methods, kUniformBaseline, "all", Metric::kLogScore);
  const std::string best = best_method(experiments, methods, "all", Metric::kLogScore);
  if (!best.empty()) {
    const auto vs_uniform =
        compare_methods(experiments, 0, best, kUniformBaseline, "all", Metric::kLogScore);
    std::string line =
        "Out of sample (the log score of the observed heading under the forecast "
        "from the steps before it, all experiments and steps), " +
        std::to_string(versus_uniform.higher) + " of " + std::to_string(methods.size()) +
        " methods beat the uniform prior, " + std::to_string(versus_uniform.no_difference) +
        " tie with it and " + std::to_string(versus_uniform.lower) +
        " do worse (95% bootstrap interval of the median paired difference). "
        "The best is " +
        code_span(best);
    if (vs_uniform) line += ", " + format_difference(*vs_uniform, 4) + " nats a step above it";
    if (!study.empty() && study.front() != best) {
      const auto vs_study =
          compare_methods(experiments, 0, best, study.front(), "all", Metric::kLogScore);
      if (vs_study) {
        line += " and " + format_difference(*vs_study, 4) + " above the study's " +
                code_span(study.front());
      }
    }
    bullet(line + ".");
  }
  // In-sample inflation: the same score with the posterior of the scored step itself.
  if (!study.empty()) {
    std::vector<double> in_sample =
        metric_values(experiments, 0, study.front(), "all", Metric::kInSampleLogScore);
    std::vector<double> out_of_sample =
        metric_values(experiments, 0, study.front(), "all", Metric::kLogScore);
    if (!in_sample.empty() && in_sample.size() == out_of_sample.size()) {
      const PairedDifference gap = paired_median_difference(in_sample, out_of_sample);
      bullet("In-sample scores flatter: for " + code_span(study.front()) +
             " the log score of a step under its own posterior exceeds the out-of-sample "
             "score by " +
             format_difference(gap, 4) +
             " nats; the study's R-squared, epsilon and entropy are all in-sample measures "
             "of this kind.");
    }
  }
  // Held out, a point forecast's log score mostly counts exact hits (section "Out-of-sample
  // comparison"), so the methods are ranked by their angular error there.
  std::vector<std::string> held_methods;
  for (const std::string& method :
       scored_methods(results.experiments.front(), Metric::kHeldOutAngularError)) {
    if (method != kUniformBaseline && method != kTruthBaseline) held_methods.push_back(method);
  }
  const std::string held_best =
      best_method(experiments, held_methods, "primary", Metric::kHeldOutAngularError);
  if (!held_best.empty()) {
    const auto held_error = median_or_none(
        metric_values(experiments, 0, held_best, "primary", Metric::kHeldOutAngularError));
    const auto uniform_error = median_or_none(
        metric_values(experiments, 0, kUniformBaseline, "primary", Metric::kHeldOutAngularError));
    std::string line =
        "Fitted on the first half of the obstacle sets and scored on the rest (primary "
        "controller), the smallest angular error is " +
        code_span(held_best) + "'s, " + (held_error ? format_fixed(*held_error, 2) : "n/a") +
        " degrees a step (median over runs; the uniform prior's forecast: " +
        (uniform_error ? format_fixed(*uniform_error, 2) : "n/a") + ")";
    if (!study.empty() && held_best != study.front()) {
      if (const auto d = compare_methods(experiments, 0, held_best, study.front(), "primary",
                                         Metric::kHeldOutAngularError)) {
        line += "; against the study's " + code_span(study.front()) + " " +
                format_difference(*d, 2) + " degrees";
      }
    }
    bullet(line + ".");
  }
  const auto truth_error = median_or_none(
      metric_values(experiments, 0, kTruthBaseline, "primary", Metric::kAngularError));
  if (truth_error) {
    bullet(
        "Even the RL controller at the true parameters misses the APF controller's heading "
        "by " +
        format_fixed(*truth_error, 2) +
        " degrees a step (median over runs, primary controller): the one-step LMDP model "
        "that every method fits is not the controller that made the data (a fitted theta "
        "can come closer than the true one).");
  }
  return text + "\n";
}

std::string deviations(const ResultSet& results) {
  int runs = 0, finished = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const RunRecord& run : experiment.runs) {
      ++runs;
      if (run.goals_collected >= 6) ++finished;
    }
  }
  const GridExtent extent = grid_extent(results);
  std::vector<std::string> above;
  for (const TruthAboveGrid& truth : truths_above_grid(results, extent)) {
    above.push_back(truth.experiment.empty()
                        ? "AI " + std::to_string(truth.ai) +
                              " (alpha = " + format_parameter(truth.alpha) + ")"
                        : "the secondary controller of " + truth.experiment +
                              " (alpha = " + format_parameter(truth.alpha) + ")");
  }
  std::string text =
      "**Where this reproduction departs from the study** (docs/model.md fixes each; its last "
      "section lists every difference):\n\n";
  text +=
      "- R-squared is computed on step vectors x' - x (docs/model.md 5). On positions, the study's "
      "printed variant, it is near 1 for any predictor that stays within a step (the "
      "`r2_positions` column), so it cannot separate methods.\n"
      "- The study's \"maximum posterior predictive\" is read as the `predictive-mode` "
      "predictor (the heading with the largest posterior mass); `map` and `one-step-ahead` "
      "are reported beside it.\n"
      "- The Gaussian kernel is read literally, exp(-d^2 / s) with s the standard deviation of "
      "the step's distances (eq. 5 as printed); the textbook exp(-d^2 / (2 s^2)) is the extra "
      "kernel `gaussian-variance`.\n"
      "- The repulsive field is the Gaussian density, not the printed "
      "1/sqrt(2 pi sigma^2) - exp(u^2 / 2 sigma^2), under which a field cannot repel "
      "(docs/model.md 2).\n";
  if (extent.known) {
    text += "- The prior grid's alpha ends at " + format_parameter(extent.max_alpha) +
            (above.empty() ? "; every true alpha lies on or inside it.\n"
                           : ", so no cell holds the truth of " + join(above) + ".\n");
  }
  if (runs > 0) {
    text += finished == 0 ? "- No run reaches the sixth goal within N = " +
                                std::to_string(results.experiments.front().max_transitions) +
                                " transitions (0 of " + std::to_string(runs) +
                                " runs), so every run is cut at N.\n"
                          : "- " + std::to_string(finished) + " of " + std::to_string(runs) +
                                " runs collect all six goals before N.\n";
  }
  return text + "\n";
}

// One row per method: out-of-sample and held-out scores over all steps, and the paired
// difference to the uniform prior.
std::string at_a_glance(const ResultSet& results) {
  std::string text =
      "**The methods at a glance** (all steps; median [Q1, Q3] over runs; `vs U` is the median "
      "paired difference of the log score to the uniform prior with its bootstrap 95% "
      "interval; higher log scores and lower angular errors are better; the out-of-sample "
      "section defines the scores):\n\n";
  std::vector<std::string> legend_methods;
  for (const ExperimentResults& experiment : results.experiments) {
    const std::vector<const ExperimentResults*> one = {&experiment};
    std::vector<std::string> methods = posterior_methods(experiment);
    for (const std::string& method : scored_methods(experiment, Metric::kHeldOutLogScore)) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
    MarkdownTable table({{"method"},
                         {"log score", Align::kRight},
                         {"vs U", Align::kRight},
                         {"angular error", Align::kRight},
                         {"held-out log score", Align::kRight},
                         {"held-out angular error", Align::kRight}});
    for (const std::string& method : methods) {
      if (std::find(legend_methods.begin(), legend_methods.end(), method) == legend_methods.end()) {
        legend_methods.push_back(method);
      }
      const auto cell = [&](Metric metric, int decimals) {
        return format_summary(summarize(metric_values(one, 0, method, "all", metric)), decimals);
      };
      std::string versus = "n/a";
      if (method != kUniformBaseline) {
        if (const auto d =
                compare_methods(one, 0, method, kUniformBaseline, "all", Metric::kLogScore)) {
          versus = format_difference(*d, 4);
        }
      }
      table.add_row({code_span(method_alias(method)), cell(Metric::kLogScore, 3), versus,
                     cell(Metric::kAngularError, 2), cell(Metric::kHeldOutLogScore, 3),
                     cell(Metric::kHeldOutAngularError, 2)});
    }
    text += std::string("*") + experiment_title(experiment) + "*\n\n";
    text += table.render() + "\n";
  }
  text += "Aliases: " + method_legend(legend_methods) + ".\n\n";
  return text;
}

}  // namespace

std::string summary_section(const ResultSet& results, const std::vector<Claim>& claims) {
  std::string text = "## Summary\n\n";
  text += summary_bullets(results, claims);
  MarkdownTable table({{"#", Align::kRight}, {"claim of the study"}, {"verdict"}});
  for (std::size_t k = 0; k < claims.size(); ++k) {
    table.add_row({std::to_string(k + 1), claims[k].title,
                   "**" + to_string(claims[k].verdict) + "**" +
                       (claims[k].qualifier.empty() ? "" : " (" + claims[k].qualifier + ")")});
  }
  text += table.render() + "\n";
  text += deviations(results);
  text += at_a_glance(results);
  return text;
}

}  // namespace abcirl::report
