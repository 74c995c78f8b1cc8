#pragma once

#include <vector>

#include <Eigen/Core>

namespace abcirl {

/// Area under the ROC curve of `scores` for the positives `labels` (true = secondary): the
/// Mann-Whitney probability that a positive outscores a negative, ties counted one half. NaN
/// when either class is empty.
double auroc(const Eigen::VectorXd& scores, const std::vector<bool>& labels);

/// How a predicted segmentation matches the true one (positives = secondary steps).
struct SegmentationScore {
  double precision = 0.0;  ///< NaN when nothing is predicted positive
  double recall = 0.0;     ///< NaN when there are no positives
  double f1 = 0.0;         ///< NaN when both are NaN; 0 when one is 0
  int true_onsets = 0;     ///< takeovers in the truth (a secondary step after a primary one,
                           ///< or at t = 0)
  int predicted_onsets = 0;
  /// Mean over true onsets of the distance in steps to the nearest predicted onset; NaN
  /// without true or predicted onsets.
  double onset_error = 0.0;
  double predicted_share = 0.0;  ///< share of steps predicted secondary
  /// Share of the true takeovers (runs of secondary steps) found: at least half of a
  /// takeover's steps predicted secondary. NaN without true takeovers.
  double takeover_recall = 0.0;
};

/// Scores `predicted` against `truth` (same length, std::invalid_argument otherwise).
SegmentationScore score_segmentation(const std::vector<bool>& predicted,
                                     const std::vector<bool>& truth);

/// Steps t where a run of true values starts (t = 0 included).
std::vector<int> onsets(const std::vector<bool>& labels);

/// The Brier score of the probabilities `p` of the positives `labels`: the mean of
/// (p_t - label_t)^2 over the steps (0 is perfect, 0.25 a constant one half). NaN without
/// steps; std::invalid_argument for lengths that differ.
double brier_score(const Eigen::VectorXd& p, const std::vector<bool>& labels);

/// A takeover rule applied to the trajectory with no controller model (a baseline): at every
/// free decision whose nearest obstacle (`distance`) is nearer than `trigger`, the next `dwell`
/// decisions are labelled secondary (docs/model.md 3's rule, read as labels).
std::vector<bool> rule_labels(const Eigen::VectorXd& distance, double trigger, int dwell);

}  // namespace abcirl
