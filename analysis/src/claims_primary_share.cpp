// The study's claim on who is in control (claim 4 of claims.h), from runs.csv.
#include <algorithm>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

PrimaryShareEvidence judge_primary_share(const ResultSet& results) {
  PrimaryShareEvidence evidence;
  int typical = 0;
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.has_secondary()) continue;
    PrimaryShareExperiment entry;
    entry.experiment = &experiment;
    std::vector<double> shares;
    for (const RunRecord& run : experiment.runs) shares.push_back(run.primary_share);
    entry.above = count_above(shares, 0.9);
    entry.runs = static_cast<int>(shares.size());
    entry.median = median(shares);
    entry.lowest = *std::min_element(shares.begin(), shares.end());
    if (entry.median > 0.9 && 2 * entry.above > entry.runs) ++typical;
    double widest = -1.0;
    for (const int ai : experiment.ais) {
      std::vector<double> ai_shares;
      for (const RunRecord* run : run_rows(experiment, ai)) ai_shares.push_back(run->primary_share);
      const auto summary = summarize(ai_shares);
      if (summary && summary->upper_quartile - summary->lower_quartile > widest + kClaimTie) {
        widest = summary->upper_quartile - summary->lower_quartile;
        entry.widest_ai = ai;
      }
    }
    entry.widest_iqr = widest;
    if (entry.widest_ai == 3) ++evidence.ai3_widest;
    evidence.experiments.push_back(entry);
  }
  if (evidence.experiments.empty()) return evidence;
  // Two sub-claims: "typically > 90%" (median above 90% and most runs above it, in every
  // experiment with a secondary) and "AI 3 disperses most" (the widest IQR of the shares).
  const int targets = static_cast<int>(evidence.experiments.size());
  const Verdict share_verdict = verdict_all_or_some(typical, targets);
  evidence.typical_everywhere = share_verdict == Verdict::kReproduced;
  evidence.dispersion = evidence.ai3_widest == targets;
  evidence.verdict =
      evidence.typical_everywhere && !evidence.dispersion ? Verdict::kPartly : share_verdict;
  return evidence;
}

}  // namespace abcirl
