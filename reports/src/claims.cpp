#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/pooled_distributions.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/report/claims.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/statistics.h>

namespace abcirl::report {
namespace {

// Medians closer than this count as equal: the same posterior predictive mode gives
// bit-identical R-squared, anything else differs by far more.
constexpr double kTie = 1e-9;
// "Precise" for claim 6: at most 4 bits, as concentrated as a uniform posterior on 16 of the
// 140 cells.
constexpr double kPreciseBits = 4.0;

std::string fixed(double value, int decimals = 3) { return format_fixed(value, decimals); }

std::string out_of(int count, int total) {
  if (total == 0) return "0 of 0";
  return std::to_string(count) + " of " + std::to_string(total) + " (" +
         format_percent(static_cast<double>(count) / total, 0) + ")";
}

std::optional<double> median_of(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return median(values);
}

bool is_exponential(const std::string& method) {
  return kernel_of(method).rfind("exponential", 0) == 0;
}

bool is_literal_gaussian(const std::string& method) { return kernel_of(method) == "gaussian"; }

// Pairs of (exponential, literal gaussian) methods that share a scheme, in method order.
std::vector<std::pair<std::string, std::string>> kernel_pairs(const ResultSet& results) {
  std::vector<std::pair<std::string, std::string>> pairs;
  const std::vector<std::string> methods = posterior_methods(results);
  for (const std::string& exponential : methods) {
    if (!is_exponential(exponential)) continue;
    for (const std::string& gaussian : methods) {
      if (is_literal_gaussian(gaussian) && scheme_of(gaussian) == scheme_of(exponential)) {
        pairs.emplace_back(exponential, gaussian);
      }
    }
  }
  return pairs;
}

// All R-squared values of a method over every experiment and AI for one subset.
std::vector<double> pooled_r2(const std::string& method, const std::string& subset,
                              const std::string& predictor,
                              const std::vector<const ExperimentResults*>& experiments) {
  std::vector<double> values;
  for (const ExperimentResults* experiment : experiments) {
    const std::vector<double> part = r2_values_any_ai(*experiment, 0, method, subset, predictor);
    values.insert(values.end(), part.begin(), part.end());
  }
  return values;
}

std::vector<const ExperimentResults*> all_experiments(const ResultSet& results) {
  std::vector<const ExperimentResults*> list;
  for (const ExperimentResults& experiment : results.experiments) list.push_back(&experiment);
  return list;
}

std::vector<std::string> names_of(const std::vector<const ExperimentResults*>& experiments) {
  std::vector<std::string> names;
  for (const ExperimentResults* experiment : experiments) names.push_back(experiment->name);
  return names;
}

// The largest alpha and sigma of the prior grid, from the stored posteriors (snapshots.csv).
struct GridExtent {
  bool known = false;
  double max_sigma = 0.0;
  double max_alpha = 0.0;
};

GridExtent grid_extent(const ResultSet& results) {
  GridExtent extent;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const SnapshotRecord& row : experiment.snapshots) {
      extent.known = true;
      extent.max_sigma = std::max(extent.max_sigma, row.sigma);
      extent.max_alpha = std::max(extent.max_alpha, row.alpha);
    }
  }
  return extent;
}

std::optional<double> true_alpha_of(const ResultSet& results, int ai) {
  for (const ExperimentResults& experiment : results.experiments) {
    for (const RunRecord& run : experiment.runs) {
      if (run.ai == ai) return run.alpha;
    }
  }
  return std::nullopt;
}

Verdict from_two(bool first, bool second) {
  if (first && second) return Verdict::kReproduced;
  if (first || second) return Verdict::kPartly;
  return Verdict::kNotReproduced;
}

// For a claim made of `total` comparisons: reproduced when all of them agree with the study,
// partly when some do.
Verdict all_or_some(int agreeing, int total) {
  return agreeing == total ? Verdict::kReproduced
         : agreeing > 0    ? Verdict::kPartly
                           : Verdict::kNotReproduced;
}

// For a claim of the study about "all cases": reproduced when every comparison agrees,
// partly when most (more than half) do.
Verdict all_or_most(int agreeing, int total) {
  return agreeing == total      ? Verdict::kReproduced
         : 2 * agreeing > total ? Verdict::kPartly
                                : Verdict::kNotReproduced;
}

// R-squared values of one experiment and AI (0: every AI) for each method in turn.
std::vector<double> r2_over_methods(const ExperimentResults& experiment, int ai,
                                    const std::vector<std::string>& methods,
                                    const std::string& subset, const std::string& predictor) {
  std::vector<double> values;
  for (const std::string& method : methods) {
    const std::vector<double> part = r2_values_any_ai(experiment, ai, method, subset, predictor);
    values.insert(values.end(), part.begin(), part.end());
  }
  return values;
}

// Values keyed by whatever pairs two samples (set, method, ...): the paired median difference
// a - b over the keys both have, with its bootstrap 95% interval.
template <typename Key>
std::optional<PairedDifference> paired_by_key(const std::map<Key, double>& a,
                                              const std::map<Key, double>& b) {
  std::vector<double> first, second;
  for (const auto& [key, value] : a) {
    const auto other = b.find(key);
    if (other == b.end()) continue;
    first.push_back(value);
    second.push_back(other->second);
  }
  if (first.empty()) return std::nullopt;
  return paired_median_difference(first, second);
}

std::string interval_text(const std::optional<PairedDifference>& difference, int decimals) {
  if (!difference) return "n/a";
  return format_difference(*difference, decimals) + " (" + std::to_string(difference->pairs) +
         " pairs)";
}

// ---- Claim 1 -------------------------------------------------------------------------------

Claim claim_ai2_hardest(const ResultSet& results) {
  Claim claim;
  claim.title = "AI 2 is the hardest to learn";
  claim.study =
      "Section 3.1, Figs. 3-4: \"AI 2 is difficult to learn, showing mostly negative "
      "R^2 values\" for the primary controller; Conclusions: \"AI 2 was difficult to "
      "model in all cases\".";
  constexpr int kTarget = 2;
  if (std::find(results.ais.begin(), results.ais.end(), kTarget) == results.ais.end() ||
      results.ais.size() < 2) {
    claim.finding = "These results have no AI 2 (or only one AI), so there is nothing to compare.";
    return claim;
  }
  const std::vector<std::string> methods = study_methods(results);
  auto lowest_counts = [&](const std::string& predictor, int& cells, int& lowest) {
    cells = 0;
    lowest = 0;
    for (const ExperimentResults& experiment : results.experiments) {
      for (const std::string& method : methods) {
        std::map<int, double> medians;
        for (const int ai : experiment.ais) {
          if (auto m = median_of(r2_values(experiment, ai, method, "primary", predictor))) {
            medians[ai] = *m;
          }
        }
        if (medians.size() < 2 || !medians.count(kTarget)) continue;
        ++cells;
        const double minimum =
            std::min_element(medians.begin(), medians.end(), [](auto& a, auto& b) {
              return a.second < b.second;
            })->second;
        if (medians[kTarget] <= minimum + kTie) ++lowest;
      }
    }
  };
  int cells = 0, lowest = 0, map_cells = 0, map_lowest = 0;
  lowest_counts(kMainPredictor, cells, lowest);
  lowest_counts("map", map_cells, map_lowest);
  std::vector<std::string> per_ai;
  std::vector<double> target_values;
  for (const int ai : results.ais) {
    std::vector<double> values;
    for (const ExperimentResults& experiment : results.experiments) {
      const std::vector<double> part =
          r2_over_methods(experiment, ai, methods, "primary", kMainPredictor);
      values.insert(values.end(), part.begin(), part.end());
    }
    if (ai == kTarget) target_values = values;
    if (!values.empty()) {
      per_ai.push_back("AI " + std::to_string(ai) + " " + fixed(median(values)));
    }
  }
  // AI 2 against each other AI, runs paired by experiment, obstacle set and method.
  using RunKey = std::tuple<std::string, long long, std::string>;
  const auto keyed = [&](int ai) {
    std::map<RunKey, double> values;
    for (const ExperimentResults& experiment : results.experiments) {
      for (const std::string& method : methods) {
        for (const auto& [run, value] :
             metric_by_run(experiment, ai, method, "primary", Metric::kR2)) {
          values[{experiment.name, run.second, method}] = value;
        }
      }
    }
    return values;
  };
  const std::map<RunKey, double> target_keyed = keyed(kTarget);
  std::vector<std::string> versus;
  int below_every = 0, others = 0;
  for (const int ai : results.ais) {
    if (ai == kTarget) continue;
    const auto difference = paired_by_key(target_keyed, keyed(ai));
    if (!difference) continue;
    ++others;
    if (difference->high < 0.0) ++below_every;
    versus.push_back("AI " + std::to_string(ai) + " " + interval_text(difference, 3));
  }
  const int negative = static_cast<int>(
      std::count_if(target_values.begin(), target_values.end(), [](double v) { return v < 0.0; }));
  const int total = static_cast<int>(target_values.size());
  // Thresholds: "hardest" when AI 2's paired difference to every other AI has a 95% interval
  // below 0; "mostly negative" when more than half of its runs are below 0.
  const bool hardest = others > 0 && below_every == others;
  const bool mostly_negative = total > 0 && 2 * negative > total;
  claim.verdict = cells == 0 ? Verdict::kNotAssessable : from_two(hardest, mostly_negative);
  if (claim.verdict == Verdict::kPartly && hardest) claim.qualifier = "hardest, but not negative";
  claim.finding =
      "With the study's methods (" + code_span_list(methods) + ") and its measure (" +
      code_span(kMainPredictor) +
      " R-squared on the primary controller's steps), AI 2 has the "
      "lowest median of the AIs in " +
      out_of(lowest, cells) +
      " experiment x method groups. Medians over all experiments and these methods: " +
      join(per_ai) +
      ". AI 2 minus each other AI (median paired difference, runs paired by "
      "experiment, obstacle set and method, 95% bootstrap interval; threshold for "
      "\"hardest\": every interval below 0): " +
      join(versus) + ". " + out_of(negative, total) +
      " of AI 2's runs have a negative R-squared (the study: mostly negative; threshold: more "
      "than half). With the " +
      code_span("map") + " predictor AI 2 is lowest in " + out_of(map_lowest, map_cells) +
      " groups.";
  const GridExtent extent = grid_extent(results);
  const std::optional<double> alpha = true_alpha_of(results, kTarget);
  std::string off_grid;
  if (extent.known && alpha && *alpha > extent.max_alpha + kTie) {
    off_grid = "AI 2's alpha = " + format_parameter(*alpha) +
               " lies above the grid's largest alpha " + format_parameter(extent.max_alpha) +
               " (docs/model.md 4), so no cell holds the truth. ";
  }
  claim.explanation =
      off_grid +
      "With alpha near 1 AI 2 barely seeks the goal, so its heading is set by small differences "
      "of the repulsive field that many cells reproduce only roughly. R-squared is computed on "
      "step vectors (docs/model.md 5 [choice]); a negative value then means a prediction worse "
      "than "
      "the mean step. The study's sign pattern may come from its R-squared variant or from "
      "the literal reading of its printed field formula, which docs/model.md 2 replaces by the "
      "Gaussian density.";
  return claim;
}

// ---- Claim 2 -------------------------------------------------------------------------------

// "+0.012 [-0.003, 0.020] (n runs)" for a pooled paired comparison, or "n/a".
std::string difference_text(const std::optional<PairedDifference>& difference, int decimals) {
  if (!difference) return "n/a";
  return format_difference(*difference, decimals) + " over " + std::to_string(difference->pairs) +
         " runs";
}

Claim claim_exponential_best(const ResultSet& results) {
  Claim claim;
  claim.title = "The Exponential kernel does best overall";
  claim.study =
      "Section 3.1: \"the Exponential 10 kernel seems to provide the best overall "
      "performance\"; for AI 1's secondary controller in Experiment 2 R^2 goes "
      "\"from almost entirely negative with the Gaussian kernel to primarily positive "
      "for the Exponential 10 kernel\".";
  const auto pairs = kernel_pairs(results);
  if (pairs.empty()) {
    claim.finding = "No scheme was run with both an exponential and the literal Gaussian kernel.";
    return claim;
  }
  // Threshold: the exponential kernel "does better" on a measure when the bootstrap 95%
  // interval of the median paired difference (exponential - Gaussian, runs paired by AI and
  // obstacle set, every experiment's primary steps) lies above 0 (below 0 for the angular
  // error); "tied" when it contains 0.
  const std::vector<const ExperimentResults*> experiments = all_experiments(results);
  std::vector<std::string> parts;
  int schemes_won = 0, schemes_lost = 0;
  std::vector<std::string> tied_schemes;
  for (const auto& [exponential, gaussian] : pairs) {
    const auto r2 = compare_methods(experiments, 0, exponential, gaussian, "primary", Metric::kR2);
    const auto score =
        compare_methods(experiments, 0, exponential, gaussian, "all", Metric::kLogScore);
    const auto held =
        compare_methods(experiments, 0, exponential, gaussian, "all", Metric::kHeldOutLogScore);
    const bool r2_better = r2 && r2->low > 0.0;
    const bool score_better = score && score->low > 0.0;
    const bool worse = (r2 && r2->high < 0.0) || (score && score->high < 0.0);
    if (r2_better && score_better) {
      ++schemes_won;
    } else if (worse) {
      ++schemes_lost;
    } else {
      tied_schemes.push_back(scheme_of(exponential));
    }
    parts.push_back("scheme " + code_span(scheme_of(exponential)) + ", " + code_span(exponential) +
                    " minus " + code_span(gaussian) + ": " + code_span(kMainPredictor) +
                    " R-squared (primary) " + difference_text(r2, 3) +
                    "; out-of-sample log score (all steps) " + difference_text(score, 4) +
                    "; held-out log score " + difference_text(held, 4));
  }
  // The study's example: AI 1's secondary controller in the alpha = 1 experiment, mostly
  // negative with the Gaussian kernel and mostly positive with the exponential one.
  std::string example;
  bool example_checked = false;
  bool example_reproduced = false;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.secondary_alpha || std::abs(*experiment.secondary_alpha - 1.0) > kTie) continue;
    const auto& [exponential, gaussian] = pairs.front();
    const std::vector<double> e =
        r2_values(experiment, 1, exponential, "secondary", kMainPredictor);
    const std::vector<double> g = r2_values(experiment, 1, gaussian, "secondary", kMainPredictor);
    if (e.empty() || g.empty()) continue;
    example_checked = true;
    example_reproduced = 2 * count_above(g, 0.0) < static_cast<int>(g.size()) &&
                         2 * count_above(e, 0.0) > static_cast<int>(e.size());
    example = " The study's example, AI 1's secondary controller in " + experiment.name +
              ": positive R-squared in " + out_of(count_above(g, 0.0), static_cast<int>(g.size())) +
              " runs with " + code_span(gaussian) + " and " +
              out_of(count_above(e, 0.0), static_cast<int>(e.size())) + " with " +
              code_span(exponential) +
              (example_reproduced ? ", as in the study (threshold: more than half)."
                                  : ": the study's contrast (more than half positive with the "
                                    "exponential kernel, fewer than half with the Gaussian) is "
                                    "not seen.");
    break;
  }
  const int scheme_count = static_cast<int>(pairs.size());
  Verdict verdict = all_or_some(schemes_won, scheme_count);
  if (example_checked && !example_reproduced && verdict == Verdict::kReproduced) {
    verdict = Verdict::kPartly;
  }
  if (example_checked && example_reproduced && verdict == Verdict::kNotReproduced) {
    verdict = Verdict::kPartly;
  }
  claim.verdict = verdict;
  std::vector<std::string> qualifiers;
  if (!tied_schemes.empty()) qualifiers.push_back("tied in " + join(tied_schemes));
  if (schemes_lost > 0) qualifiers.push_back("worse in " + std::to_string(schemes_lost));
  if (example_checked && !example_reproduced) qualifiers.push_back("AI 1 secondary example fails");
  claim.qualifier = join(qualifiers, "; ");
  claim.finding =
      "Threshold: the exponential kernel does better when the 95% bootstrap interval of the "
      "median paired difference (exponential minus literal Gaussian, runs paired by "
      "experiment, AI and obstacle set) excludes 0 on both the study's measure and the "
      "out-of-sample log score. " +
      join(parts, "; ") + "." + example + " Better in " + out_of(schemes_won, scheme_count) +
      " schemes.";
  std::string reasons;
  if (!tied_schemes.empty()) {
    reasons +=
        "Where the kernels tie, both posteriors are nearly flat (section 5: the exponential "
        "kernel's weights differ by at most exp(0.26 gamma) between cells), so their "
        "predictive modes coincide on most steps and the paired differences are near 0. ";
  }
  if (example_checked && !example_reproduced) {
    reasons +=
        "AI 1's secondary controller in the alpha = 1 experiment has alpha = 1 above the "
        "grid's largest alpha, so no cell reproduces it and neither kernel gets a positive "
        "R-squared. ";
  }
  reasons +=
      "The study's Gaussian kernel is read literally (docs/model.md 4: exp(-d^2/s), s the standard "
      "deviation of the distances, as its eq. 5 is printed).";
  claim.explanation = reasons;
  return claim;
}

// ---- Claim 3 -------------------------------------------------------------------------------

Claim claim_half_variance(const ResultSet& results) {
  Claim claim;
  claim.title = "Experiments 1 and 3 mostly explain more than half the variance";
  claim.study =
      "Conclusions, with Fig. 4: \"Experiments 1 and 3 consistently have greater than "
      "50% of variance explained\".";
  std::vector<const ExperimentResults*> targets;
  std::vector<const ExperimentResults*> others;
  for (const ExperimentResults& experiment : results.experiments) {
    const bool goal_or_none = !experiment.secondary_alpha || *experiment.secondary_alpha < 0.5;
    (goal_or_none ? targets : others).push_back(&experiment);
  }
  if (targets.empty()) {
    claim.finding = "No experiment without a secondary controller or with a goal-seeking one.";
    return claim;
  }
  const std::vector<std::string> methods = study_methods(results);
  std::vector<std::string> parts;
  std::vector<std::string> weak_names;
  int mostly = 0;
  int every_ai_above = 0;
  for (const ExperimentResults* experiment : targets) {
    std::vector<double> values;
    std::vector<double> map_values;
    std::vector<std::string> weak;
    for (const int ai : experiment->ais) {
      const std::vector<double> ai_values =
          r2_over_methods(*experiment, ai, methods, "primary", kMainPredictor);
      const std::vector<double> map_part =
          r2_over_methods(*experiment, ai, methods, "primary", "map");
      map_values.insert(map_values.end(), map_part.begin(), map_part.end());
      if (!ai_values.empty() && median(ai_values) <= 0.5) {
        const std::vector<double> half(ai_values.size(), 0.5);
        const PairedDifference interval = paired_median_difference(ai_values, half);
        weak.push_back("AI " + std::to_string(ai) + " (median " + fixed(median(ai_values)) + " [" +
                       fixed(interval.low + 0.5) + ", " + fixed(interval.high + 0.5) + "])");
        const std::string name = "AI " + std::to_string(ai);
        if (std::find(weak_names.begin(), weak_names.end(), name) == weak_names.end()) {
          weak_names.push_back(name);
        }
      }
      values.insert(values.end(), ai_values.begin(), ai_values.end());
    }
    const int above = count_above(values, 0.5);
    const int total = static_cast<int>(values.size());
    if (total > 0 && 2 * above > total) ++mostly;
    if (total > 0 && weak.empty()) ++every_ai_above;
    parts.push_back(
        experiment_title(*experiment) + ": " + out_of(above, total) + " primary runs above 0.5" +
        (weak.empty() ? ", every AI's median above 0.5" : "; at or below 0.5: " + join(weak)) +
        " (" + code_span("map") + ": " +
        out_of(count_above(map_values, 0.5), static_cast<int>(map_values.size())) + ")");
  }
  std::string contrast;
  for (const ExperimentResults* experiment : others) {
    const std::vector<double> values =
        r2_over_methods(*experiment, 0, methods, "primary", kMainPredictor);
    contrast += " For comparison, " + experiment_title(*experiment) + ": " +
                out_of(count_above(values, 0.5), static_cast<int>(values.size())) + ".";
  }
  // Threshold for "consistently": every AI's median R-squared above 0.5 in every target
  // experiment (reproduced); most runs above 0.5 but some AI's median at or below it (partly).
  const int target_count = static_cast<int>(targets.size());
  claim.verdict = every_ai_above == target_count ? Verdict::kReproduced
                  : mostly > 0                   ? Verdict::kPartly
                                                 : Verdict::kNotReproduced;
  if (claim.verdict == Verdict::kPartly) claim.qualifier = join(weak_names, ", ") + " below";
  claim.finding =
      "Threshold: \"consistently\" means every AI's median above 0.5 in each experiment (the "
      "bracket is the bootstrap 95% interval of that median). Experiments without a "
      "secondary controller or with a goal-seeking one (secondary alpha < 0.5): " +
      join(names_of(targets)) + ". " + code_span(kMainPredictor) +
      " R-squared with the study's methods: " + join(parts, "; ") + "." + contrast;
  claim.explanation =
      weak_names.empty()
          ? std::string()
          : join(weak_names, ", ") +
                " fall short: for AI 2 alpha = 0.98 lies above the grid's largest alpha, and "
                "with alpha near 1 its heading is set by small differences of the repulsive "
                "field that the flat per-step posteriors (section 5) do not resolve.";
  return claim;
}

// ---- Claim 4 -------------------------------------------------------------------------------

Claim claim_primary_share(const ResultSet& results) {
  Claim claim;
  claim.title = "The primary controller makes over 90% of the steps";
  claim.study =
      "Section 3.1, Fig. 5: \"the primary controller produces the vast majority of "
      "data (i.e., typically greater than 90%)\", with AI 3 showing \"significantly "
      "greater dispersion\".";
  std::vector<std::string> parts;
  int targets = 0;
  int typical = 0;
  int ai3_widest = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.has_secondary()) continue;
    ++targets;
    std::vector<double> shares;
    for (const RunRecord& run : experiment.runs) shares.push_back(run.primary_share);
    const int above = count_above(shares, 0.9);
    const int total = static_cast<int>(shares.size());
    const double middle = median(shares);
    if (middle > 0.9 && 2 * above > total) ++typical;
    int widest_ai = 0;
    double widest = -1.0;
    for (const int ai : experiment.ais) {
      std::vector<double> ai_shares;
      for (const RunRecord* run : run_rows(experiment, ai)) ai_shares.push_back(run->primary_share);
      const auto summary = summarize(ai_shares);
      if (summary && summary->upper_quartile - summary->lower_quartile > widest + kTie) {
        widest = summary->upper_quartile - summary->lower_quartile;
        widest_ai = ai;
      }
    }
    if (widest_ai == 3) ++ai3_widest;
    parts.push_back(experiment_title(experiment) + ": median " + format_percent(middle, 1) + ", " +
                    out_of(above, total) + " runs above 90%, lowest " +
                    format_percent(*std::min_element(shares.begin(), shares.end()), 1) +
                    "; widest spread AI " + std::to_string(widest_ai) + " (IQR " +
                    format_fixed(100.0 * widest, 1) + " points)");
  }
  if (targets == 0) {
    claim.finding = "No experiment has a secondary controller.";
    return claim;
  }
  // Two sub-claims: "typically > 90%" (median above 90% and most runs above it, in every
  // experiment with a secondary) and "AI 3 disperses most" (the widest IQR of the shares).
  const Verdict share_verdict = all_or_some(typical, targets);
  const bool dispersion = ai3_widest == targets;
  claim.verdict =
      share_verdict == Verdict::kReproduced && !dispersion ? Verdict::kPartly : share_verdict;
  if (share_verdict == Verdict::kReproduced && !dispersion) {
    claim.qualifier =
        "AI 3 widest in " + std::to_string(ai3_widest) + " of " + std::to_string(targets);
  }
  claim.finding =
      "Thresholds: median share above 90% with most runs above 90%; AI 3 the "
      "widest interquartile range. Share of steps made by the primary controller "
      "(runs.csv): " +
      join(parts, "; ") + ". AI 3 has the widest spread in " + out_of(ai3_widest, targets) +
      " experiments.";
  claim.explanation =
      dispersion
          ? std::string()
          : "The spread of the share depends on how often each AI passes within the "
            "trigger distance of an obstacle, which follows from the field (docs/model.md 2 "
            "reading) and the obstacle wrap rule (docs/model.md 1 [choice]); with 10 runs per "
            "AI the interquartile ranges differ by less than their sampling error.";
  return claim;
}

// ---- Claim 5 -------------------------------------------------------------------------------

Claim claim_avoidance_secondary(const ResultSet& results) {
  Claim claim;
  claim.title = "The alpha = 1 secondary controller (Experiment 2) is the hardest";
  claim.study =
      "Sections 3.1 and 4: the secondary controller lowers R^2, \"particularly in "
      "Experiment 2 where R^2 values become negative in many cases\"; a positive "
      "correlation of R^2 with the share of primary control suggests the obstacle-only "
      "secondary is \"much harder to learn\".";
  std::vector<const ExperimentResults*> avoid;
  std::vector<const ExperimentResults*> others;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.secondary_alpha) continue;
    (std::abs(*experiment.secondary_alpha - 1.0) <= kTie ? avoid : others).push_back(&experiment);
  }
  if (avoid.empty() || others.empty()) {
    claim.finding =
        "Needs an experiment with an alpha = 1 secondary controller and another "
        "with a different secondary; these results do not have both.";
    return claim;
  }
  const std::vector<std::string> methods = study_methods(results);
  int lower = 0, compared = 0;
  std::vector<std::string> medians;
  for (const std::string& method : methods) {
    const auto a = median_of(pooled_r2(method, "secondary", kMainPredictor, avoid));
    const auto o = median_of(pooled_r2(method, "secondary", kMainPredictor, others));
    if (!a || !o) continue;
    ++compared;
    if (*a < *o - kTie) ++lower;
    medians.push_back(code_span(method) + " " + fixed(*a) + " against " + fixed(*o));
  }
  auto negative_share = [&](const std::vector<const ExperimentResults*>& group, int& negative,
                            int& total) {
    negative = total = 0;
    for (const std::string& method : methods) {
      for (const double v : pooled_r2(method, "secondary", kMainPredictor, group)) {
        ++total;
        if (v < 0.0) ++negative;
      }
    }
  };
  int avoid_negative = 0, avoid_total = 0, other_negative = 0, other_total = 0;
  negative_share(avoid, avoid_negative, avoid_total);
  negative_share(others, other_negative, other_total);
  // Correlation of R-squared (all steps) with the share of primary control, per AI x method.
  auto positive_correlations = [&](const std::vector<const ExperimentResults*>& group,
                                   int& positive, int& defined) {
    positive = defined = 0;
    for (const ExperimentResults* experiment : group) {
      for (const int ai : experiment->ais) {
        for (const std::string& method : methods) {
          const SharePoints points =
              r2_against_share(*experiment, ai, method, "all", kMainPredictor);
          if (auto r = pearson_correlation(points.share, points.r2)) {
            ++defined;
            if (*r > 0.0) ++positive;
          }
        }
      }
    }
  };
  int avoid_positive = 0, avoid_defined = 0, other_positive = 0, other_defined = 0;
  positive_correlations(avoid, avoid_positive, avoid_defined);
  positive_correlations(others, other_positive, other_defined);
  // Paired by AI, obstacle set and method: the alpha = 1 experiment minus the others.
  using RunKey = std::tuple<int, long long, std::string>;
  const auto keyed = [&](const std::vector<const ExperimentResults*>& group) {
    std::map<RunKey, double> values;
    for (const ExperimentResults* experiment : group) {
      for (const std::string& method : methods) {
        for (const auto& [run, value] :
             metric_by_run(*experiment, 0, method, "secondary", Metric::kR2)) {
          values[{run.first, run.second, method}] = value;
        }
      }
    }
    return values;
  };
  const auto paired = paired_by_key(keyed(avoid), keyed(others));
  const bool lowest = paired ? paired->high < 0.0 : compared > 0 && 2 * lower > compared;
  const bool more_negative = avoid_total > 0 && other_total > 0 &&
                             static_cast<double>(avoid_negative) / avoid_total >
                                 static_cast<double>(other_negative) / other_total;
  claim.verdict = compared == 0 ? Verdict::kNotAssessable : from_two(lowest, more_negative);
  claim.finding =
      "Secondary-controller " + code_span(kMainPredictor) + " R-squared, " + join(names_of(avoid)) +
      " (secondary alpha = 1) against " + join(names_of(others)) +
      ", pooled medians: " + join(medians) + ": lower in " + out_of(lower, compared) +
      " methods; paired by AI, obstacle set and method, the median difference is " +
      interval_text(paired, 3) +
      " (threshold for \"hardest\": the 95% bootstrap interval below 0). Negative R-squared: " +
      out_of(avoid_negative, avoid_total) + " secondary runs against " +
      out_of(other_negative, other_total) +
      ". Pearson correlation of R-squared (all steps) with the primary share is positive in " +
      out_of(avoid_positive, avoid_defined) + " AI x method groups of " + join(names_of(avoid)) +
      " and " + out_of(other_positive, other_defined) + " of " + join(names_of(others)) + ".";
  const GridExtent extent = grid_extent(results);
  claim.explanation =
      std::string(extent.known && 1.0 > extent.max_alpha + kTie
                      ? "alpha = 1 lies above the grid's largest alpha " +
                            format_parameter(extent.max_alpha) +
                            " (docs/model.md 4), so the secondary's truth is off the grid. "
                      : "") +
      "The secondary controller's steps are few (10 per engagement) and all happen next to "
      "obstacles, where the heading depends on the whole repulsive field; the obstacle-only "
      "controller ignores the goal, so every cell with alpha < 1 mixes in a goal pull it "
      "does not have.";
  return claim;
}

// ---- Claim 6 -------------------------------------------------------------------------------

Claim claim_imprecise(const ResultSet& results) {
  Claim claim;
  claim.title = "Posteriors are rarely precise";
  claim.study =
      "Section 3.3, Figs. 8-9: \"the method does not appear to regularly provide "
      "precise answers\" (entropy near its maximum of 7.129 bits).";
  const std::vector<std::string> study = study_methods(results);
  std::vector<std::string> parts;
  int study_imprecise = 0, study_count = 0;
  for (const std::string& method : posterior_methods(results)) {
    std::vector<const EntropyRecord*> rows;
    std::vector<double> medians;
    for (const ExperimentResults& experiment : results.experiments) {
      for (const EntropyRecord* row : entropy_rows(experiment, 0, method, "all")) {
        rows.push_back(row);
        medians.push_back(row->median);
      }
    }
    if (rows.empty()) continue;
    const double precise = share_of_steps_below(rows, kPreciseBits);
    const bool in_study = std::find(study.begin(), study.end(), method) != study.end();
    if (in_study) {
      ++study_count;
      if (precise < 0.1) ++study_imprecise;
    }
    parts.push_back(code_span(method) + ": median entropy " + fixed(median(medians), 2) +
                    " bits, " + format_percent(pooled_near_max_share(rows), 1) +
                    " of steps within 0.01 bit "
                    "of the maximum, " +
                    format_percent(precise, 1) + " below " + format_fixed(kPreciseBits, 0) +
                    " bits");
  }
  if (study_count == 0) {
    claim.finding = "No entropy rows.";
    return claim;
  }
  claim.verdict = all_or_some(study_imprecise, study_count);
  claim.finding =
      "Posterior entropy over all steps (entropy.csv; \"precise\" here means at most " +
      format_fixed(kPreciseBits, 0) +
      " bits, as concentrated as a uniform posterior on 16 of 140 cells): " + join(parts, "; ") +
      ". Verdict on the study's methods (" + code_span_list(study) + "): below " +
      format_fixed(kPreciseBits, 0) + " bits in under 10% of steps for " +
      out_of(study_imprecise, study_count) + ".";
  claim.explanation =
      "A step moves the robot 0.13, so the distances d between predicted and observed next "
      "positions lie in [0, 0.26]; with the exponential kernel (gamma = 10, docs/model.md 4) the "
      "weights of two cells then differ by a factor of at most exp(2.6) = 13.5, which keeps the "
      "posterior close to uniform by construction. The literal Gaussian's exponent d^2 / s "
      "(s the standard deviation of the step's distances) is small unless that spread is "
      "tiny, so it too stays near uniform on most steps; the textbook " +
      code_span("gaussian-variance") +
      " divides by 2 s^2, far smaller, and sharpens. "
      "Posteriors are per step (no information shared between steps), as in the study; the " +
      code_span("windowed") + " schemes and the " + code_span("likelihood") +
      " posterior, where present, show how much pooling or a calibrated temperature changes this.";
  return claim;
}

// ---- Claims 7-8 (section 3.2) ----------------------------------------------------------------

Claim claim_eps_zero(const ResultSet& results) {
  Claim claim;
  claim.title = "epsilon = 0 gets far more probability than any other angle";
  claim.study =
      "Section 3.2, Figs. 6-7: \"a value of epsilon = 0 is given far higher "
      "probability in the posterior predictive distributions than other values of "
      "epsilon in all cases\".";
  int groups = 0, mode_zero = 0;
  std::vector<double> ratios;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : experiment.ais) {
      for (const std::string& method : posterior_methods(experiment)) {
        const std::vector<double> pooled =
            pooled_epsilon(epsilon_rows(experiment, ai, method, "all"));
        if (pooled.size() < 2) continue;
        ++groups;
        const double runner_up = *std::max_element(pooled.begin() + 1, pooled.end());
        if (pooled[0] > runner_up) ++mode_zero;
        if (runner_up > 0.0) ratios.push_back(pooled[0] / runner_up);
      }
    }
  }
  if (groups == 0) {
    claim.finding = "No epsilon rows.";
    return claim;
  }
  claim.verdict = all_or_most(mode_zero, groups);
  claim.finding =
      "In " + out_of(mode_zero, groups) +
      " experiment x AI x method groups (all steps pooled) epsilon = 0 is the most "
      "probable angle" +
      (ratios.empty()
           ? std::string(".")
           : "; P(0) over the next most probable angle: median " + fixed(median(ratios), 1) +
                 ", lowest " + fixed(*std::min_element(ratios.begin(), ratios.end()), 1) + ".");
  claim.explanation =
      "Headings are integers (docs/model.md 3 [choice]), so a cell that reproduces the observed "
      "heading exactly lands in the epsilon = 0 bin; with continuous headings the mass would "
      "spread over the first few degrees.";
  return claim;
}

Claim claim_gaussian_opposite(const ResultSet& results) {
  Claim claim;
  claim.title = "The Gaussian kernel puts more probability on large epsilon";
  claim.study =
      "Section 3.2: \"the Gaussian kernel tends to assign higher probability to higher "
      "values of epsilon\", even to nearly opposite moves.";
  const auto pairs = kernel_pairs(results);
  if (pairs.empty()) {
    claim.finding = "No scheme was run with both an exponential and the literal Gaussian kernel.";
    return claim;
  }
  int groups = 0, higher = 0, schemes = 0, schemes_higher = 0;
  std::vector<std::string> pooled_text, paired_text;
  for (const auto& [exponential, gaussian] : pairs) {
    std::vector<const EpsilonRecord*> all_e, all_g;
    for (const ExperimentResults& experiment : results.experiments) {
      for (const int ai : experiment.ais) {
        const auto e_rows = epsilon_rows(experiment, ai, exponential, "all");
        const auto g_rows = epsilon_rows(experiment, ai, gaussian, "all");
        all_e.insert(all_e.end(), e_rows.begin(), e_rows.end());
        all_g.insert(all_g.end(), g_rows.begin(), g_rows.end());
        const auto e = pooled_epsilon(e_rows);
        const auto g = pooled_epsilon(g_rows);
        if (e.empty() || g.empty()) continue;
        ++groups;
        if (summarize_epsilon(g).p_gt90 > summarize_epsilon(e).p_gt90) ++higher;
      }
    }
    // Paired by run: the Gaussian's P(epsilon > 90) minus the exponential's.
    using RunKey = std::tuple<std::string, int, long long>;
    const auto keyed = [&](const std::string& method) {
      std::map<RunKey, double> values;
      for (const ExperimentResults& experiment : results.experiments) {
        for (const EpsilonRecord& row : experiment.epsilon) {
          if (row.method == method && row.subset == "all" && row.n_steps > 0) {
            values[{experiment.name, row.ai, row.set}] = summarize_epsilon(row.probability).p_gt90;
          }
        }
      }
      return values;
    };
    const auto paired = paired_by_key(keyed(gaussian), keyed(exponential));
    if (paired && paired->low > 0.0) ++schemes_higher;
    ++schemes;
    paired_text.push_back(code_span(gaussian) + " minus " + code_span(exponential) + " " +
                          interval_text(paired, 4));
    const auto e = pooled_epsilon(all_e);
    const auto g = pooled_epsilon(all_g);
    if (!e.empty() && !g.empty()) {
      pooled_text.push_back(code_span(gaussian) + " " + fixed(summarize_epsilon(g).p_gt90, 4) +
                            " against " + code_span(exponential) + " " +
                            fixed(summarize_epsilon(e).p_gt90, 4) + "; mean epsilon " +
                            fixed(summarize_epsilon(g).mean, 1) + " against " +
                            fixed(summarize_epsilon(e).mean, 1) + " degrees");
    }
  }
  // Threshold: higher when the 95% interval of the per-run paired difference lies above 0,
  // in every scheme (reproduced) or some (partly).
  claim.verdict = groups == 0 ? Verdict::kNotAssessable : all_or_some(schemes_higher, schemes);
  claim.finding =
      "Threshold: the Gaussian's P(epsilon > 90) minus the exponential kernel's, paired by run "
      "(all steps), has a 95% bootstrap interval above 0. Median paired differences: " +
      join(paired_text, "; ") + ". Higher in " + out_of(higher, groups) +
      " experiment x AI groups. Pooled over everything: " + join(pooled_text, "; ") + ".";
  claim.explanation =
      "The literal Gaussian (docs/model.md 4) scales d^2 by the spread of the step's distances: "
      "when every cell predicts almost the same step the spread is tiny and the posterior "
      "sharpens on small differences, and when the spread is large it flattens; the "
      "exponential kernel uses a fixed scale. A different reading of eq. 5 changes this "
      "behaviour.";
  return claim;
}

// ---- Claim 9 -------------------------------------------------------------------------------

Claim claim_likelihood_underflow(const ResultSet& results) {
  Claim claim;
  claim.title = "Likelihood IRL fails by arithmetic underflow";
  claim.study =
      "Section 2.3: the likelihood-based IRL of Dvijotham and Todorov (2010) \"produced poor "
      "performance, due seemingly to arithmetic underflow issues\", which is why the study "
      "uses ABC.";
  int fits = 0, finite = 0, converged = 0;
  std::vector<double> sigma_errors;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const EstimateRecord& row : experiment.estimates) {
      if (row.method != "mle" || row.subset != "primary") continue;
      ++fits;
      if (row.nll && std::isfinite(*row.nll) && row.sigma && row.alpha) ++finite;
      if (row.status.find("FAILURE") == std::string::npos &&
          row.status.find("ERROR") == std::string::npos && row.sigma) {
        ++converged;
      }
      if (row.sigma && row.true_sigma)
        sigma_errors.push_back(std::abs(*row.sigma - *row.true_sigma));
    }
  }
  if (fits == 0) {
    claim.finding = "No pooled maximum-likelihood fit (`mle`) is in these tables.";
    return claim;
  }
  const std::vector<const ExperimentResults*> experiments = all_experiments(results);
  const std::vector<std::string> study = study_methods(results);
  std::string comparison;
  if (!study.empty()) {
    const auto held =
        compare_methods(experiments, 0, "mle", study.front(), "primary", Metric::kHeldOutLogScore);
    if (held) {
      comparison =
          " Held-out log score on the primary controller's steps (fit on the first "
          "half of the obstacle sets), `mle` minus " +
          code_span(study.front()) + ": " + difference_text(held, 3) + ".";
    }
  }
  // Threshold: the study's failure is reproduced when most fits are not finite or do not
  // converge; with every fit finite and converged it is not.
  const bool fails = 2 * finite <= fits;
  claim.verdict = fails                                 ? Verdict::kReproduced
                  : finite == fits && converged == fits ? Verdict::kNotReproduced
                                                        : Verdict::kPartly;
  claim.finding =
      "Threshold: reproduced when at most half of the pooled fits (`mle`, primary controller) "
      "have a finite negative log-likelihood. " +
      out_of(finite, fits) + " fits have a finite NLL and estimates, " + out_of(converged, fits) +
      " end with an NLopt success status" +
      (sigma_errors.empty()
           ? std::string(".")
           : "; median |sigma - true sigma| " + format_fixed(median(sigma_errors), 3) + ".") +
      comparison;
  claim.explanation =
      fails
          ? std::string()
          : "The NLL is computed in log space with log-sum-exp (docs/model.md 6), so the policy's "
            "small probabilities (1/360 = 0.003 for a uniform policy) never underflow; the "
            "study's failure is a property of evaluating the likelihood as a product of "
            "probabilities, not of the method.";
  return claim;
}

}  // namespace

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kPartly:
      return "partly reproduced";
    case Verdict::kNotReproduced:
      return "not reproduced";
    case Verdict::kNotAssessable:
      return "not assessable";
  }
  return "not assessable";
}

std::vector<std::string> study_methods(const ResultSet& results) {
  std::vector<std::string> methods;
  const std::vector<std::string> all = posterior_methods(results);
  for (const std::string& method : all) {
    if (scheme_of(method) == "grid" && (is_exponential(method) || is_literal_gaussian(method))) {
      methods.push_back(method);
    }
  }
  return methods.empty() ? all : methods;
}

std::vector<Claim> evaluate_claims(const ResultSet& results) {
  std::vector<Claim> claims = {claim_ai2_hardest(results),
                               claim_exponential_best(results),
                               claim_half_variance(results),
                               claim_primary_share(results),
                               claim_avoidance_secondary(results),
                               claim_imprecise(results),
                               claim_eps_zero(results),
                               claim_gaussian_opposite(results),
                               claim_likelihood_underflow(results)};
  // A "possible reasons" paragraph explains a difference from the study: none is needed where
  // the claim is reproduced.
  for (Claim& claim : claims) {
    if (claim.verdict == Verdict::kReproduced) claim.explanation.clear();
  }
  return claims;
}

}  // namespace abcirl::report
