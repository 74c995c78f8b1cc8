#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <abcirl/abc/inference.h>
#include <abcirl/abc/prior.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/switching/switching_fit.h>

namespace abcirl {

/// The per-run switching fit of an experiment or an `infer` run (docs/switching.md): collects
/// the shared evidence of every step during inference, then fits without the labels.
class SwitchingAnalysis : public EvidenceObserver {
 public:
  SwitchingAnalysis(const Trajectory& trajectory, const std::vector<FieldParameters>& support,
                    SwitchingFitOptions options = {});
  void observe(const StepEvidence& evidence) override;
  /// Fits once all steps are observed; later calls return the same result.
  const SwitchingResult& finish();
  /// Wall-clock seconds of observe() and the fit.
  double seconds() const { return seconds_; }
  const SwitchingFitOptions& options() const { return options_; }
  const Trajectory& trajectory() const { return evidence_.trajectory(); }
  /// Another fit of the same evidence (an ablation); not counted in seconds().
  SwitchingResult refit(const SwitchingFitOptions& options) const;

 private:
  SwitchingFitOptions options_;
  SwitchingEvidence evidence_;
  std::optional<SwitchingResult> result_;
  double seconds_ = 0.0;
};

/// A copy of `trajectory` whose controller labels are the switching fit's Viterbi labels
/// (an evidence-only inference pass on `prior`'s support with `evaluation`, then the fit with
/// `options`).
Trajectory relabelled_by_switching(const Trajectory& trajectory, const GridPrior& prior,
                                   FieldEvaluation field_evaluation,
                                   const SwitchingFitOptions& options);

/// The model's label in result rows, e.g. "engaged:dwell=10:trigger=1/kernel".
std::string switching_model_label(const SwitchingFitOptions& options);

/// The label of one takeover rule in result rows: the fixed rule's switching_model_label, or
/// e.g. "semi-markov:dwell=negative-binomial:cap=40:hazard=logistic/kernel".
std::string switching_rule_label(const SwitchingFitOptions& options, TakeoverModel model);

/// One row of attribution.csv: a labelling of the run's steps and where it comes from.
struct AttributionEntry {
  std::string role;       ///< "fit", "candidate", "ablation" or "baseline" (docs/formats.md)
  std::string model;      ///< the `model` column
  std::string rule_name;  ///< the `rule` column
  /// A whole fit (the run's, or an ablation's): its thetas and its one-controller comparison.
  const SwitchingResult* result = nullptr;
  const RuleFit* rule = nullptr;  ///< the rule behind the row, when there is one
  Eigen::VectorXd p;              ///< the score ranked by auroc: P(secondary), or a surprise
  std::vector<bool> labels;       ///< the labels scored by f1; empty for a ranking only
  bool probability = true;        ///< `p` is a probability (Brier score)
};

/// The run's fit (role "fit": the rule BIC chose, with refined thetas) and every rule it
/// compared (role "candidate").
std::vector<AttributionEntry> attribution_entries(const SwitchingResult& result,
                                                  const SwitchingFitOptions& options);

/// The report's ablations and baselines of a run (docs/switching.md), as attribution rows:
/// the fixed rule with the trigger at 0.8 and 1.2 and switched off (kernel stage only), the
/// fixed rule's labels read off the trajectory with no controller model (trigger 1, dwell
/// 10), and the single-controller surprise. `entries` point into `fits`.
struct Ablations {
  std::vector<SwitchingResult> fits;
  std::vector<AttributionEntry> entries;
};
Ablations ablation_entries(const SwitchingAnalysis& analysis, const SwitchingResult& result);

/// attribution.csv (docs/formats.md): the header, then one row an entry, scored against the
/// recorded labels when the trajectory has them. `result` is the run's fit (its single-
/// controller baseline fills the naive columns); `mle` holds the pooled MLE rows of the run.
void write_attribution_table(std::ostream& out, const RunLabel& label,
                             const std::optional<RunTruth>& truth, const Trajectory& trajectory,
                             const SwitchingResult& result,
                             const std::vector<AttributionEntry>& entries,
                             const std::vector<EstimateRow>& mle, bool header);

/// switching.csv of a run folder: per step the recorded controller (or "unknown"),
/// P(secondary) and the Viterbi label.
void write_switching_steps(std::ostream& out, const Trajectory& trajectory,
                           const SwitchingResult& result);

}  // namespace abcirl
