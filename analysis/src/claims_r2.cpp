// The claims of the study on R-squared (claims 1, 2, 3 and 5 of claims.h), judged on the
// study's measure (predictive-mode R-squared, docs/model.md 5).
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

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

// All R-squared values of a method over every experiment of `experiments` and every AI.
std::vector<double> pooled_r2(const std::string& method, const std::string& subset,
                              const std::vector<const ExperimentResults*>& experiments) {
  std::vector<double> values;
  for (const ExperimentResults* experiment : experiments) {
    const std::vector<double> part =
        r2_values_any_ai(*experiment, 0, method, subset, kMainPredictor);
    values.insert(values.end(), part.begin(), part.end());
  }
  return values;
}

// The study's measure per run of each of `methods` over `experiments` (AI 0: every AI), keyed
// by key_of(experiment, (AI, set), method): what decides which runs are paired.
template <typename KeyOf>
auto r2_by_key(const std::vector<const ExperimentResults*>& experiments, int ai,
               const std::vector<std::string>& methods, const std::string& subset, KeyOf key_of) {
  using Key = decltype(key_of(*experiments.front(), std::pair<int, long long>{}, methods.front()));
  // Runs that repeat another experiment's trajectory count once (docs/model.md 5).
  const auto repeated = repeated_runs(experiments);
  std::map<Key, double> values;
  for (std::size_t k = 0; k < experiments.size(); ++k) {
    for (const std::string& method : methods) {
      for (const auto& [run, value] :
           metric_by_run(*experiments[k], ai, method, subset, Metric::kR2)) {
        if (repeated.count({k, run.first, run.second})) continue;
        values[key_of(*experiments[k], run, method)] = value;
      }
    }
  }
  return values;
}

std::optional<double> true_alpha_of(const ResultSet& results, int ai) {
  for (const ExperimentResults& experiment : results.experiments) {
    for (const RunRecord& run : experiment.runs) {
      if (run.ai == ai) return run.alpha;
    }
  }
  return std::nullopt;
}

bool is_alpha_one(double alpha) { return std::abs(alpha - 1.0) <= kClaimTie; }

// The obstacle set of a run key (experiment or AI, set, method): the bootstrap's cluster.
constexpr auto set_of_key = [](const auto& key) -> long long { return std::get<1>(key); };

}  // namespace

Ai2HardestEvidence judge_ai2_hardest(const ResultSet& results) {
  Ai2HardestEvidence evidence;
  constexpr int kTarget = 2;
  if (std::find(results.ais.begin(), results.ais.end(), kTarget) == results.ais.end() ||
      results.ais.size() < 2) {
    return evidence;
  }
  evidence.comparable = true;
  evidence.methods = study_methods(results);
  const std::vector<std::string>& methods = evidence.methods;
  // Experiment x method groups in which AI 2's median is the lowest of the AIs' (within kTie).
  const auto lowest_counts = [&](const std::string& predictor, int& groups, int& lowest) {
    for (const ExperimentResults& experiment : results.experiments) {
      for (const std::string& method : methods) {
        std::map<int, double> medians;
        for (const int ai : experiment.ais) {
          if (auto m = median_or_none(r2_values(experiment, ai, method, "primary", predictor))) {
            medians[ai] = *m;
          }
        }
        if (medians.size() < 2 || !medians.count(kTarget)) continue;
        ++groups;
        const double minimum =
            std::min_element(medians.begin(), medians.end(), [](auto& a, auto& b) {
              return a.second < b.second;
            })->second;
        if (medians[kTarget] <= minimum + kClaimTie) ++lowest;
      }
    }
  };
  lowest_counts(kMainPredictor, evidence.groups, evidence.lowest);
  lowest_counts("map", evidence.map_groups, evidence.map_lowest);
  std::vector<double> target_values;
  for (const int ai : results.ais) {
    std::vector<double> values;
    for (const ExperimentResults& experiment : results.experiments) {
      const std::vector<double> part =
          r2_over_methods(experiment, ai, methods, "primary", kMainPredictor);
      values.insert(values.end(), part.begin(), part.end());
    }
    if (ai == kTarget) target_values = values;
    if (!values.empty()) evidence.median_by_ai.emplace_back(ai, median(values));
  }
  // AI 2 against each other AI, runs paired by experiment, obstacle set and method.
  const std::vector<const ExperimentResults*> experiments = experiment_list(results);
  const auto keyed = [&](int ai) {
    return r2_by_key(
        experiments, ai, methods, "primary",
        [](const ExperimentResults& experiment, const std::pair<int, long long>& run,
           const std::string& method) { return std::tuple(experiment.name, run.second, method); });
  };
  const auto target_keyed = keyed(kTarget);
  int below_every = 0;
  for (const int ai : results.ais) {
    if (ai == kTarget) continue;
    const auto difference = paired_by_key(target_keyed, keyed(ai), set_of_key);
    if (!difference) continue;
    if (difference->high < 0.0) ++below_every;
    evidence.versus.emplace_back(ai, *difference);
  }
  evidence.negative = static_cast<int>(
      std::count_if(target_values.begin(), target_values.end(), [](double v) { return v < 0.0; }));
  evidence.runs = static_cast<int>(target_values.size());
  // Thresholds: "hardest" when AI 2's paired difference to every other AI has a 95% interval
  // below 0; "mostly negative" when more than half of its runs are below 0.
  const int others = static_cast<int>(evidence.versus.size());
  evidence.hardest = others > 0 && below_every == others;
  evidence.mostly_negative = evidence.runs > 0 && 2 * evidence.negative > evidence.runs;
  evidence.verdict = evidence.groups == 0
                         ? Verdict::kNotAssessable
                         : verdict_of_two(evidence.hardest, evidence.mostly_negative);
  const GridExtent extent = grid_extent(results);
  const std::optional<double> alpha = true_alpha_of(results, kTarget);
  evidence.grid_max_alpha = extent.max_alpha;
  if (extent.known && alpha && *alpha > extent.max_alpha + kClaimTie) {
    evidence.off_grid_alpha = alpha;
  }
  return evidence;
}

ExponentialBestEvidence judge_exponential_best(const ResultSet& results) {
  ExponentialBestEvidence evidence;
  const auto pairs = kernel_pairs(results);
  if (pairs.empty()) return evidence;
  // Threshold: the exponential kernel "does better" on a measure when the bootstrap 95%
  // interval of the median paired difference (exponential - Gaussian, runs paired by AI and
  // obstacle set, every experiment's primary steps) lies above 0 (below 0 for the angular
  // error); "tied" when it contains 0.
  const std::vector<const ExperimentResults*> experiments = experiment_list(results);
  for (const auto& [exponential, gaussian] : pairs) {
    const MethodDescription& description = *results.describe(exponential);  // kernel_pairs
    KernelComparison scheme{exponential,  gaussian,     description.scheme_label,
                            std::nullopt, std::nullopt, std::nullopt};
    scheme.r2 = compare_methods(experiments, 0, exponential, gaussian, "primary", Metric::kR2);
    scheme.log_score =
        compare_methods(experiments, 0, exponential, gaussian, "all", Metric::kLogScore);
    scheme.held_out_log_score =
        compare_methods(experiments, 0, exponential, gaussian, "all", Metric::kHeldOutLogScore);
    const bool r2_better = scheme.r2 && scheme.r2->low > 0.0;
    const bool score_better = scheme.log_score && scheme.log_score->low > 0.0;
    const bool worse =
        (scheme.r2 && scheme.r2->high < 0.0) || (scheme.log_score && scheme.log_score->high < 0.0);
    if (r2_better && score_better) {
      ++evidence.won;
    } else if (worse) {
      ++evidence.lost;
    } else {
      evidence.tied.push_back(description.scheme_label);
    }
    if (description.scheme == "grid") {
      evidence.study_scheme_won = r2_better && score_better;
      evidence.study_scheme_lost = worse;
    }
    evidence.schemes.push_back(std::move(scheme));
  }
  // The study's example: AI 1's secondary controller in the alpha = 1 experiment, mostly
  // negative with the Gaussian kernel and mostly positive with the exponential one.
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.secondary_alpha || !is_alpha_one(*experiment.secondary_alpha)) continue;
    const auto& [exponential, gaussian] = pairs.front();
    const std::vector<double> e =
        r2_values(experiment, 1, exponential, "secondary", kMainPredictor);
    const std::vector<double> g = r2_values(experiment, 1, gaussian, "secondary", kMainPredictor);
    if (e.empty() || g.empty()) continue;
    evidence.example_checked = true;
    evidence.example_experiment = experiment.name;
    evidence.example_gaussian_positive = count_above(g, 0.0);
    evidence.example_gaussian_runs = static_cast<int>(g.size());
    evidence.example_exponential_positive = count_above(e, 0.0);
    evidence.example_exponential_runs = static_cast<int>(e.size());
    evidence.example_reproduced =
        2 * evidence.example_gaussian_positive < evidence.example_gaussian_runs &&
        2 * evidence.example_exponential_positive > evidence.example_exponential_runs;
    break;
  }
  // The verdict rests on the study's own scheme (grid) and its example; the windowed scheme,
  // which the study never ran, is reported beside it as an extension.
  const bool has_grid = std::any_of(pairs.begin(), pairs.end(), [&](const auto& pair) {
    return results.describe(pair.first)->scheme == "grid";
  });
  if (!has_grid) {
    evidence.verdict = Verdict::kNotAssessable;
    return evidence;
  }
  // Without the example the scheme's comparison alone decides.
  evidence.verdict =
      evidence.example_checked
          ? verdict_of_two(evidence.study_scheme_won, evidence.example_reproduced)
          : (evidence.study_scheme_won ? Verdict::kReproduced : Verdict::kNotReproduced);
  return evidence;
}

HalfVarianceEvidence judge_half_variance(const ResultSet& results) {
  HalfVarianceEvidence evidence;
  std::vector<const ExperimentResults*> targets;
  std::vector<const ExperimentResults*> others;
  for (const ExperimentResults& experiment : results.experiments) {
    const bool goal_or_none = !experiment.secondary_alpha || *experiment.secondary_alpha < 0.5;
    (goal_or_none ? targets : others).push_back(&experiment);
  }
  if (targets.empty()) return evidence;
  evidence.methods = study_methods(results);
  const std::vector<std::string>& methods = evidence.methods;
  int every_ai_above = 0;
  for (const ExperimentResults* experiment : targets) {
    HalfVarianceExperiment target;
    target.experiment = experiment;
    std::vector<double> values;
    std::vector<double> map_values;
    for (const int ai : experiment->ais) {
      const std::vector<double> ai_values =
          r2_over_methods(*experiment, ai, methods, "primary", kMainPredictor);
      const std::vector<double> map_part =
          r2_over_methods(*experiment, ai, methods, "primary", "map");
      map_values.insert(map_values.end(), map_part.begin(), map_part.end());
      if (!ai_values.empty() && median(ai_values) <= 0.5) {
        // The bootstrap interval of the median: that of the paired difference to 0.5, shifted,
        // resampling obstacle sets.
        const auto keyed = r2_by_key(
            {experiment}, ai, methods, "primary",
            [](const ExperimentResults&, const std::pair<int, long long>& run,
               const std::string& method) { return std::tuple(run.first, run.second, method); });
        auto half = keyed;
        for (auto& [key, value] : half) value = 0.5;
        const std::optional<PairedDifference> interval = paired_by_key(keyed, half, set_of_key);
        if (interval) {
          target.weak.push_back({ai, median(ai_values), interval->low + 0.5, interval->high + 0.5});
        }
        if (std::find(evidence.weak_ais.begin(), evidence.weak_ais.end(), ai) ==
            evidence.weak_ais.end()) {
          evidence.weak_ais.push_back(ai);
        }
      }
      values.insert(values.end(), ai_values.begin(), ai_values.end());
    }
    target.above = count_above(values, 0.5);
    target.runs = static_cast<int>(values.size());
    target.map_above = count_above(map_values, 0.5);
    target.map_runs = static_cast<int>(map_values.size());
    if (target.runs > 0 && target.weak.empty()) ++every_ai_above;
    evidence.targets.push_back(std::move(target));
  }
  for (const ExperimentResults* experiment : others) {
    const std::vector<double> values =
        r2_over_methods(*experiment, 0, methods, "primary", kMainPredictor);
    HalfVarianceExperiment other;
    other.experiment = experiment;
    other.above = count_above(values, 0.5);
    other.runs = static_cast<int>(values.size());
    evidence.others.push_back(std::move(other));
  }
  // Threshold for "consistently": every AI's median R-squared above 0.5 in every target
  // experiment; no fallback to a share of runs.
  const int target_count = static_cast<int>(targets.size());
  evidence.verdict =
      every_ai_above == target_count ? Verdict::kReproduced : Verdict::kNotReproduced;
  return evidence;
}

AvoidanceSecondaryEvidence judge_avoidance_secondary(const ResultSet& results) {
  AvoidanceSecondaryEvidence evidence;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.secondary_alpha) continue;
    (is_alpha_one(*experiment.secondary_alpha) ? evidence.alpha_one : evidence.others)
        .push_back(&experiment);
  }
  if (evidence.alpha_one.empty() || evidence.others.empty()) return evidence;
  const std::vector<std::string> methods = study_methods(results);
  for (const std::string& method : methods) {
    const auto a = median_or_none(pooled_r2(method, "secondary", evidence.alpha_one));
    const auto o = median_or_none(pooled_r2(method, "secondary", evidence.others));
    if (!a || !o) continue;
    if (*a < *o - kClaimTie) ++evidence.lower;
    evidence.medians.push_back({method, *a, *o});
  }
  const auto negative_share = [&](const std::vector<const ExperimentResults*>& group, int& negative,
                                  int& total) {
    for (const std::string& method : methods) {
      for (const double v : pooled_r2(method, "secondary", group)) {
        ++total;
        if (v < 0.0) ++negative;
      }
    }
  };
  negative_share(evidence.alpha_one, evidence.alpha_one_negative, evidence.alpha_one_runs);
  negative_share(evidence.others, evidence.others_negative, evidence.others_runs);
  // Correlation of R-squared (all steps) with the share of primary control, per AI x method.
  const auto positive_correlations = [&](const std::vector<const ExperimentResults*>& group,
                                         int& positive, int& defined) {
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
  positive_correlations(evidence.alpha_one, evidence.alpha_one_positive,
                        evidence.alpha_one_defined);
  positive_correlations(evidence.others, evidence.others_positive, evidence.others_defined);
  // Paired by AI, obstacle set and method: the alpha = 1 experiments minus the others.
  const auto keyed = [&](const std::vector<const ExperimentResults*>& group) {
    return r2_by_key(
        group, 0, methods, "secondary",
        [](const ExperimentResults&, const std::pair<int, long long>& run,
           const std::string& method) { return std::tuple(run.first, run.second, method); });
  };
  evidence.paired = paired_by_key(keyed(evidence.alpha_one), keyed(evidence.others), set_of_key);
  const int compared = static_cast<int>(evidence.medians.size());
  const bool lowest =
      evidence.paired ? evidence.paired->high < 0.0 : compared > 0 && 2 * evidence.lower > compared;
  const bool more_negative =
      evidence.alpha_one_runs > 0 && evidence.others_runs > 0 &&
      static_cast<double>(evidence.alpha_one_negative) / evidence.alpha_one_runs >
          static_cast<double>(evidence.others_negative) / evidence.others_runs;
  evidence.verdict =
      compared == 0 ? Verdict::kNotAssessable : verdict_of_two(lowest, more_negative);
  const GridExtent extent = grid_extent(results);
  evidence.grid_max_alpha = extent.max_alpha;
  evidence.secondary_off_grid = extent.known && 1.0 > extent.max_alpha + kClaimTie;
  return evidence;
}

}  // namespace abcirl
