#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <abcirl/switching/attribution.h>

namespace abcirl {
namespace {

// Share of the runs of true values of `truth` at least half of whose steps are predicted.
double takeover_recall(const std::vector<bool>& predicted, const std::vector<bool>& truth) {
  int takeovers = 0, found = 0;
  for (std::size_t t = 0; t < truth.size();) {
    if (!truth[t]) {
      ++t;
      continue;
    }
    std::size_t end = t;
    int hit = 0;
    for (; end < truth.size() && truth[end]; ++end) hit += predicted[end] ? 1 : 0;
    ++takeovers;
    if (2 * hit >= static_cast<int>(end - t)) ++found;
    t = end;
  }
  return takeovers == 0 ? std::numeric_limits<double>::quiet_NaN()
                        : static_cast<double>(found) / takeovers;
}

}  // namespace

double auroc(const Eigen::VectorXd& scores, const std::vector<bool>& labels) {
  if (static_cast<std::size_t>(scores.size()) != labels.size()) {
    throw std::invalid_argument("auroc: one label per score");
  }
  const std::size_t n = labels.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return scores(static_cast<Eigen::Index>(a)) < scores(static_cast<Eigen::Index>(b));
  });
  // Sum of the positives' ranks (1-based, ties averaged).
  double positive_rank_sum = 0.0;
  double positives = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && scores(static_cast<Eigen::Index>(order[j])) ==
                        scores(static_cast<Eigen::Index>(order[i]))) {
      ++j;
    }
    const double rank = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) {
      if (labels[order[k]]) {
        positive_rank_sum += rank;
        positives += 1.0;
      }
    }
    i = j;
  }
  const double negatives = static_cast<double>(n) - positives;
  if (positives == 0.0 || negatives == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (positive_rank_sum - positives * (positives + 1.0) / 2.0) / (positives * negatives);
}

std::vector<int> onsets(const std::vector<bool>& labels) {
  std::vector<int> result;
  for (std::size_t t = 0; t < labels.size(); ++t) {
    if (labels[t] && (t == 0 || !labels[t - 1])) result.push_back(static_cast<int>(t));
  }
  return result;
}

double brier_score(const Eigen::VectorXd& p, const std::vector<bool>& labels) {
  if (static_cast<std::size_t>(p.size()) != labels.size()) {
    throw std::invalid_argument("brier_score: one label per probability");
  }
  if (labels.empty()) return std::numeric_limits<double>::quiet_NaN();
  double total = 0.0;
  for (std::size_t t = 0; t < labels.size(); ++t) {
    const double miss = p(static_cast<Eigen::Index>(t)) - (labels[t] ? 1.0 : 0.0);
    total += miss * miss;
  }
  return total / static_cast<double>(labels.size());
}

std::vector<bool> rule_labels(const Eigen::VectorXd& distance, double trigger, int dwell) {
  std::vector<bool> labels(static_cast<std::size_t>(distance.size()), false);
  int remaining = 0;
  for (Eigen::Index t = 0; t < distance.size(); ++t) {
    if (remaining == 0 && distance(t) < trigger) remaining = dwell;
    if (remaining > 0) {
      labels[static_cast<std::size_t>(t)] = true;
      --remaining;
    }
  }
  return labels;
}

SegmentationScore score_segmentation(const std::vector<bool>& predicted,
                                     const std::vector<bool>& truth) {
  if (predicted.size() != truth.size()) {
    throw std::invalid_argument("score_segmentation: sequences of different lengths");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double true_positive = 0, predicted_positive = 0, positive = 0;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    true_positive += predicted[t] && truth[t] ? 1 : 0;
    predicted_positive += predicted[t] ? 1 : 0;
    positive += truth[t] ? 1 : 0;
  }
  SegmentationScore score;
  score.precision = predicted_positive > 0 ? true_positive / predicted_positive : nan;
  score.recall = positive > 0 ? true_positive / positive : nan;
  if (std::isnan(score.precision) && std::isnan(score.recall)) {
    score.f1 = nan;
  } else if (std::isnan(score.precision) || std::isnan(score.recall) ||
             score.precision + score.recall == 0.0) {
    score.f1 = 0.0;
  } else {
    score.f1 = 2.0 * score.precision * score.recall / (score.precision + score.recall);
  }
  score.predicted_share =
      truth.empty() ? nan : predicted_positive / static_cast<double>(truth.size());
  score.takeover_recall = takeover_recall(predicted, truth);
  const std::vector<int> true_onsets = onsets(truth);
  const std::vector<int> predicted_onsets = onsets(predicted);
  score.true_onsets = static_cast<int>(true_onsets.size());
  score.predicted_onsets = static_cast<int>(predicted_onsets.size());
  if (true_onsets.empty() || predicted_onsets.empty()) {
    score.onset_error = nan;
  } else {
    double total = 0.0;
    for (const int onset : true_onsets) {
      const auto next = std::lower_bound(predicted_onsets.begin(), predicted_onsets.end(), onset);
      int nearest = std::numeric_limits<int>::max();
      if (next != predicted_onsets.end()) nearest = *next - onset;
      if (next != predicted_onsets.begin()) nearest = std::min(nearest, onset - *(next - 1));
      total += nearest;
    }
    score.onset_error = total / static_cast<double>(true_onsets.size());
  }
  return score;
}

}  // namespace abcirl
