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
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
namespace {

using Column = MarkdownTable::Column;

// "X [low, high]" of `method` minus `reference` on `metric`, or "n/a".
std::string gain(const std::vector<const ExperimentResults*>& experiments,
                 const std::string& method, const std::string& reference, Metric metric,
                 int decimals) {
  const auto d = compare_methods(experiments, 0, method, reference, "all", metric);
  return d ? format_difference(*d, decimals) : std::string("n/a");
}

// Methods of `methods` whose paired difference to `reference` on `metric` lies wholly on the
// worse side of 0.
std::vector<std::string> losing_to(const ResultSet& results,
                                   const std::vector<const ExperimentResults*>& experiments,
                                   const std::vector<std::string>& methods,
                                   const std::string& reference, Metric metric) {
  std::vector<std::string> losers;
  for (const std::string& method : methods) {
    const auto d = compare_methods(experiments, 0, method, reference, "all", metric);
    if (!d) continue;
    const bool worse = higher_is_better(metric) ? d->high < 0.0 : d->low > 0.0;
    if (worse) losers.push_back(code_span(method_alias(results, method)));
  }
  return losers;
}

std::string scores_line(const ResultSet& results,
                        const std::vector<const ExperimentResults*>& experiments,
                        const std::vector<std::string>& methods, const std::string& label,
                        Metric log_metric, Metric crps_metric) {
  const std::string best = best_method(experiments, methods, "all", log_metric);
  if (best.empty()) return "";
  std::string line = label + ", the best log score is " + code_span(method_alias(results, best)) +
                     "'s: " + gain(experiments, best, kUniformBaseline, log_metric, 3) +
                     " nats a step above `U` and " +
                     gain(experiments, best, kPriorPredictiveBaseline, log_metric, 3) +
                     " above `PP`; its CRPS differs from theirs by " +
                     gain(experiments, best, kUniformBaseline, crps_metric, 2) + " and " +
                     gain(experiments, best, kPriorPredictiveBaseline, crps_metric, 2) +
                     " degrees (negative is better)";
  const std::vector<std::string> below_u =
      losing_to(results, experiments, methods, kUniformBaseline, log_metric);
  const std::vector<std::string> below_pp =
      losing_to(results, experiments, methods, kPriorPredictiveBaseline, log_metric);
  const auto named = [](const std::vector<std::string>& list) {
    return list.empty() ? std::string("none") : join(list);
  };
  line += ". Methods whose log score is below `U`'s: " + named(below_u) +
          "; below `PP`'s: " + named(below_pp);
  const std::vector<std::string> below_crps =
      losing_to(results, experiments, methods, kUniformBaseline, crps_metric);
  line += "; whose CRPS is worse than `U`'s: " + named(below_crps);
  const std::vector<std::string> below_oracle =
      losing_to(results, experiments, methods, kOracleBaseline, log_metric);
  if (!below_oracle.empty()) {
    line += "; whose log score is below `OR`'s: " + std::to_string(below_oracle.size()) + " of " +
            std::to_string(methods.size());
  }
  return line + ".";
}

std::string summary_bullets(const ResultSet& results, const std::vector<Claim>& claims) {
  const std::vector<const ExperimentResults*> experiments = experiment_list(results);
  const std::vector<std::string> methods = posterior_methods(results);
  const std::vector<std::string> study = study_methods(results);
  std::string text;
  const auto bullet = [&](const std::string& line) {
    if (!line.empty()) text += "- " + line + "\n";
  };

  int reproduced = 0, partly = 0, not_reproduced = 0;
  for (const Claim& claim : claims) {
    if (claim.verdict == Verdict::kReproduced) ++reproduced;
    if (claim.verdict == Verdict::kPartly) ++partly;
    if (claim.verdict == Verdict::kNotReproduced) ++not_reproduced;
  }
  bullet("Of the study's " + std::to_string(claims.size()) + " claims checked here, " +
         std::to_string(reproduced) + " are reproduced, " + std::to_string(partly) +
         " partly and " + std::to_string(not_reproduced) + " not (table below).");
  bullet(
      "Every method is scored by its own forecast of each heading, a distribution over the 360 "
      "headings made before the step (log score in nats, circular CRPS in degrees; all "
      "experiments, all steps; median paired differences with 95% cluster-bootstrap intervals "
      "over obstacle sets). The baselines: `U` 1/360 for every heading; `PP` the uniform grid "
      "prior through the study's kernel; `OR` the LMDP policy at the true theta with a fitted "
      "beta, which a fitted theta can beat; `TC` the APF controller that made the data with a "
      "fitted noise model, an upper reference.");
  bullet(scores_line(results, experiments, methods, "Forecasting along each run (sequential)",
                     Metric::kLogScore, Metric::kCrps));
  std::vector<std::string> held_methods;
  for (const std::string& method :
       scored_methods(results.experiments.front(), Metric::kHeldOutLogScore)) {
    if (!is_baseline(method)) held_methods.push_back(method);
  }
  bullet(scores_line(results, experiments, held_methods,
                     "Fitted on the first half of the obstacle sets and forecast on the rest "
                     "(held out)",
                     Metric::kHeldOutLogScore, Metric::kHeldOutCrps));
  // Sharpness against theta: the study's grid methods share one pooled cell, so their
  // held-out differences come from their kernels' temperatures alone; the mle and the oracle
  // share the policy family and a fitted beta, so theirs come from theta.
  if (study.size() >= 2) {
    const auto d =
        compare_methods(experiments, 0, study[0], study[1], "all", Metric::kHeldOutLogScore);
    if (identical_by_construction(experiments, study[0], study[1])) {
      bullet("Held out, " + code_span(method_alias(results, study[0])) + " and " +
             code_span(method_alias(results, study[1])) + " forecast identically by construction.");
    } else if (d) {
      bullet("Sharpness: held out, " + code_span(method_alias(results, study[0])) + " and " +
             code_span(method_alias(results, study[1])) +
             " differ only in their kernels' temperature (one grid cell), by " +
             format_difference(*d, 3) + " nats a step.");
    }
  }
  if (const auto d = compare_methods(experiments, 0, "mle", kOracleBaseline, "all",
                                     Metric::kHeldOutLogScore)) {
    bullet(
        "Theta: held out, the pooled likelihood fit (`MLE`, its own theta and beta) against "
        "the LMDP at the true theta with a fitted beta (`OR`): " +
        format_difference(*d, 3) + " nats a step; " +
        gain(experiments, kTrueControllerBaseline, "mle", Metric::kHeldOutLogScore, 3) +
        " is what the true controller (`TC`) adds over `MLE`.");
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

// The methods and baselines of `experiment` in the order of the tables: the posterior methods,
// then those scored held out only and the baselines.
std::vector<std::string> glance_methods_of(const ExperimentResults& experiment) {
  std::vector<std::string> methods = posterior_methods(experiment);
  for (const std::string& method : scored_methods(experiment, Metric::kHeldOutLogScore)) {
    if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
      methods.push_back(method);
    }
  }
  return methods;
}

// The aliases of every method and baseline the report's tables name, defined before any table.
std::string legend_of(const ResultSet& results) {
  const std::vector<std::string> methods = glance_methods(results);
  if (methods.empty()) return "";
  return "**Aliases** (every table names methods by them): " + method_legend(results, methods) +
         ".\n\n";
}

// One row per method: out-of-sample and held-out scores over all steps of `experiments`, and
// the paired difference to the uniform prior (runs paired by experiment, AI and set).
std::string glance_table(const ResultSet& results,
                         const std::vector<const ExperimentResults*>& experiments,
                         const std::vector<std::string>& methods) {
  MarkdownTable table({{"method"},
                       {"log score", Align::kRight},
                       {"vs U", Align::kRight},
                       {"CRPS", Align::kRight},
                       {"held-out log score", Align::kRight},
                       {"held-out CRPS", Align::kRight}});
  for (const std::string& method : methods) {
    const auto cell = [&](Metric metric, int decimals) {
      return format_summary(summarize(metric_values(experiments, 0, method, "all", metric)),
                            decimals);
    };
    std::string versus = "n/a";
    if (method != kUniformBaseline) {
      if (const auto d =
              compare_methods(experiments, 0, method, kUniformBaseline, "all", Metric::kLogScore)) {
        versus = format_difference(*d, 4);
      }
    }
    table.add_row({code_span(method_alias(results, method)), cell(Metric::kLogScore, 3), versus,
                   cell(Metric::kCrps, 2), cell(Metric::kHeldOutLogScore, 3),
                   cell(Metric::kHeldOutCrps, 2)});
  }
  return table.render();
}

// The methods compared over every experiment in the report, per experiment in the appendix.
std::string at_a_glance(const ResultSet& results, std::string& appendix) {
  std::string text =
      "**The methods at a glance** (all steps of every experiment; median [Q1, Q3] over runs; "
      "`vs U` is the median paired difference of the log score to the uniform heading "
      "distribution with its cluster-bootstrap 95% interval; higher log scores and lower CRPS "
      "are better; the forecasts section defines the scores):\n\n";
  std::vector<const ExperimentResults*> all;
  std::vector<std::string> methods;
  std::string per_experiment;
  for (const ExperimentResults& experiment : results.experiments) {
    all.push_back(&experiment);
    const std::vector<std::string> own = glance_methods_of(experiment);
    for (const std::string& method : own) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
    per_experiment += "### " + experiment_title(experiment) + "\n\n" +
                      glance_table(results, {&experiment}, own) + "\n";
  }
  if (all.empty()) return "";
  text += glance_table(results, all, methods) + "\n";
  text += section_helpers::to_appendix(appendix, "The methods at a glance, per experiment",
                                       per_experiment, "The same table per experiment");
  return text;
}

}  // namespace

std::vector<std::string> glance_methods(const ResultSet& results) {
  std::vector<std::string> methods;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const std::string& method : glance_methods_of(experiment)) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
        methods.push_back(method);
      }
    }
  }
  return methods;
}

std::string summary_section(const ResultSet& results, const std::vector<Claim>& claims,
                            const std::vector<Figure>& figures, std::string& appendix) {
  std::string text = "## Summary\n\n";
  text += legend_of(results);
  text += summary_bullets(results, claims);
  text += section_helpers::figure_block(figures, "fig00-summary");
  MarkdownTable table({{"#", Align::kRight}, {"claim of the study"}, {"verdict"}});
  for (std::size_t k = 0; k < claims.size(); ++k) {
    table.add_row({std::to_string(k + 1), claims[k].title,
                   "**" + to_string(claims[k].verdict) + "**" +
                       (claims[k].qualifier.empty() ? "" : " (" + claims[k].qualifier + ")")});
  }
  text += table.render() + "\n";
  text += deviations(results);
  text += at_a_glance(results, appendix);
  return text;
}

std::string alias_legend(const ResultSet& results) { return legend_of(results); }

}  // namespace abcirl::report
