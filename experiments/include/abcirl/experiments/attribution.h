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

 private:
  SwitchingFitOptions options_;
  SwitchingEvidence evidence_;
  std::optional<SwitchingResult> result_;
  double seconds_ = 0.0;
};

/// A copy of `trajectory` whose controller labels are the switching fit's Viterbi labels
/// (an evidence-only inference pass on `prior`'s support with `evaluation`, then the fit with
/// default options).
Trajectory relabelled_by_switching(const Trajectory& trajectory, const GridPrior& prior,
                                   FieldEvaluation evaluation);

/// The model's label in result rows, e.g. "engaged:dwell=10:trigger=1/kernel".
std::string switching_model_label(const SwitchingFitOptions& options);

/// attribution.csv (docs/formats.md): one row a run, scored against the recorded labels when
/// the trajectory has them. `mle` holds the pooled MLE rows of the run (the labelled fits of
/// the primary and secondary subsets, when present).
void write_attribution_table(std::ostream& out, const RunLabel& label,
                             const std::optional<RunTruth>& truth, const Trajectory& trajectory,
                             const SwitchingAnalysis& analysis, const SwitchingResult& result,
                             const std::vector<EstimateRow>& mle, bool header);

/// switching.csv of a run folder: per step the recorded controller (or "unknown"),
/// P(secondary) and the Viterbi label.
void write_switching_steps(std::ostream& out, const Trajectory& trajectory,
                           const SwitchingResult& result);

}  // namespace abcirl
