// The claims of the study on the posteriors themselves (claims 6-8 of claims.h): their entropy
// (entropy.csv) and the angle epsilon between predicted and observed moves (epsilon.csv).
#include <algorithm>
#include <map>
#include <tuple>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

ImpreciseEvidence judge_imprecise(const ResultSet& results) {
  ImpreciseEvidence evidence;
  evidence.study = study_methods(results);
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
    const bool in_study =
        std::find(evidence.study.begin(), evidence.study.end(), method) != evidence.study.end();
    // Threshold: a study method is imprecise when under 10% of its steps are precise.
    if (in_study) {
      ++evidence.study_count;
      if (precise < 0.1) ++evidence.study_imprecise;
    }
    evidence.methods.push_back({method, median(medians), pooled_near_max_share(rows), precise});
  }
  if (evidence.study_count > 0) {
    evidence.verdict = verdict_all_or_some(evidence.study_imprecise, evidence.study_count);
  }
  return evidence;
}

EpsilonZeroEvidence judge_epsilon_zero(const ResultSet& results) {
  EpsilonZeroEvidence evidence;
  std::vector<double> ratios;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const int ai : experiment.ais) {
      for (const std::string& method : posterior_methods(experiment)) {
        const std::vector<double> pooled =
            pooled_epsilon(epsilon_rows(experiment, ai, method, "all"));
        if (pooled.size() < 2) continue;
        ++evidence.groups;
        const double runner_up = *std::max_element(pooled.begin() + 1, pooled.end());
        if (pooled[0] > runner_up) ++evidence.mode_zero;
        if (runner_up > 0.0) ratios.push_back(pooled[0] / runner_up);
        if (runner_up > 0.0 && pooled[0] >= kFarMore * runner_up) ++evidence.far_more;
      }
    }
  }
  if (evidence.groups == 0) return evidence;
  // Threshold for "far more": P(0) at least kFarMore times the next most probable angle's, in
  // every group (reproduced) or most (partly); the mode at 0 alone is not enough.
  evidence.verdict = verdict_all_or_most(evidence.far_more, evidence.groups);
  if (!ratios.empty()) {
    evidence.median_ratio = median(ratios);
    evidence.lowest_ratio = *std::min_element(ratios.begin(), ratios.end());
  }
  return evidence;
}

GaussianOppositeEvidence judge_gaussian_opposite(const ResultSet& results) {
  GaussianOppositeEvidence evidence;
  // P(epsilon > 90) of each run of one method (all steps), keyed by experiment, AI and set.
  using RunKey = std::tuple<std::string, int, long long>;
  // Runs that repeat another experiment's trajectory count once (docs/model.md 5).
  const std::vector<const ExperimentResults*> list = experiment_list(results);
  const auto repeated = repeated_runs(list);
  const auto opposite_by_run = [&](const std::string& method) {
    std::map<RunKey, double> values;
    for (std::size_t k = 0; k < list.size(); ++k) {
      for (const EpsilonRecord* row : epsilon_rows(*list[k], 0, method, "all")) {
        if (repeated.count({k, row->ai, row->set})) continue;
        values[{list[k]->name, row->ai, row->set}] = summarize_epsilon(row->probability).p_gt90;
      }
    }
    return values;
  };
  for (const auto& [exponential, gaussian] : kernel_pairs(results)) {
    OppositeMoves scheme;
    scheme.exponential = exponential;
    scheme.gaussian = gaussian;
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
        ++evidence.groups;
        if (summarize_epsilon(g).p_gt90 > summarize_epsilon(e).p_gt90) ++evidence.higher;
      }
    }
    scheme.paired = paired_by_key(opposite_by_run(gaussian), opposite_by_run(exponential),
                                  [](const RunKey& key) { return std::get<2>(key); });
    // Threshold: higher when the 95% interval of the per-run paired difference lies above 0,
    // in every scheme (reproduced) or some (partly).
    if (scheme.paired && scheme.paired->low > 0.0) ++evidence.schemes_higher;
    const auto e = pooled_epsilon(all_e);
    const auto g = pooled_epsilon(all_g);
    if (!e.empty() && !g.empty()) {
      scheme.pooled = true;
      scheme.gaussian_pooled = summarize_epsilon(g);
      scheme.exponential_pooled = summarize_epsilon(e);
    }
    evidence.schemes.push_back(std::move(scheme));
  }
  if (evidence.groups > 0) {
    evidence.verdict =
        verdict_all_or_some(evidence.schemes_higher, static_cast<int>(evidence.schemes.size()));
  }
  return evidence;
}

}  // namespace abcirl
