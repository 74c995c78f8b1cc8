#include <cmath>

#include <abcirl/analysis/pooled_distributions.h>

namespace abcirl {

EpsilonSummary summarize_epsilon(const std::vector<double>& probability) {
  EpsilonSummary summary;
  for (std::size_t eps = 0; eps < probability.size(); ++eps) {
    const double p = probability[eps];
    if (eps == 0) summary.p0 += p;
    if (eps <= 2) summary.p_le2 += p;
    if (eps > 90) summary.p_gt90 += p;
    summary.mean += static_cast<double>(eps) * p;
  }
  return summary;
}

std::vector<double> pooled_epsilon(const std::vector<const EpsilonRecord*>& rows) {
  double steps = 0.0;
  std::vector<double> pooled;
  for (const EpsilonRecord* row : rows) {
    if (pooled.empty()) pooled.assign(row->probability.size(), 0.0);
    const double weight = row->n_steps;
    for (std::size_t k = 0; k < pooled.size() && k < row->probability.size(); ++k) {
      pooled[k] += weight * row->probability[k];
    }
    steps += weight;
  }
  if (steps <= 0.0) return {};
  for (double& p : pooled) p /= steps;
  return pooled;
}

std::vector<double> pooled_entropy_histogram(const std::vector<const EntropyRecord*>& rows) {
  std::vector<double> histogram;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    if (histogram.empty()) histogram.assign(row->histogram.size(), 0.0);
    for (std::size_t k = 0; k < histogram.size() && k < row->histogram.size(); ++k) {
      histogram[k] += row->histogram[k];
      steps += row->histogram[k];
    }
  }
  if (steps <= 0.0) return {};
  for (double& share : histogram) share /= steps;
  return histogram;
}

double share_of_steps_below(const std::vector<const EntropyRecord*>& rows, double bits) {
  const auto bins = static_cast<std::size_t>(std::lround(bits * 10.0));
  double below = 0.0;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    for (std::size_t k = 0; k < row->histogram.size(); ++k) {
      if (k < bins) below += row->histogram[k];
      steps += row->histogram[k];
    }
  }
  return steps > 0.0 ? below / steps : 0.0;
}

double pooled_near_max_share(const std::vector<const EntropyRecord*>& rows) {
  double near = 0.0;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    near += row->near_max_share * row->n_steps;
    steps += row->n_steps;
  }
  return steps > 0.0 ? near / steps : 0.0;
}

}  // namespace abcirl
