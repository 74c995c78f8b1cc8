#include <algorithm>
#include <cmath>

#include <abcirl/evaluation/metrics.h>
#include <abcirl/evaluation/scores.h>

namespace abcirl {

HeadingPredictive::HeadingPredictive(const Eigen::VectorXd& probability,
                                     std::span<const int> headings) {
  for (std::size_t i = 0; i < headings.size(); ++i) {
    mass_[static_cast<std::size_t>(headings[i])] += probability(static_cast<Eigen::Index>(i));
  }
}

HeadingPredictive HeadingPredictive::point(int heading) {
  HeadingPredictive predictive;
  predictive.mass_[static_cast<std::size_t>(heading)] = 1.0;
  return predictive;
}

int HeadingPredictive::mode() const {
  int best = 1;
  for (int h = 2; h <= kHeadingCount; ++h) {
    if (mass_[static_cast<std::size_t>(h)] > mass_[static_cast<std::size_t>(best)]) best = h;
  }
  return best;
}

double HeadingPredictive::log_score(int observed) const {
  const double q = mass_[static_cast<std::size_t>(observed)];
  return std::log((1.0 - kPredictiveFloor) * q + kPredictiveFloor / kHeadingCount);
}

}  // namespace abcirl
