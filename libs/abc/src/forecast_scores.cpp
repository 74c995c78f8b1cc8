#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

#include <abcirl/abc/forecast_scores.h>

namespace abcirl {

int angular_distance(int a, int b) {
  const int d = std::abs(a - b) % kHeadingCount;
  return std::min(d, kHeadingCount - d);
}

int signed_offset(int from, int to) {
  // ((to - from) mod 360) in 0..359, then 180..359 folded down to -180..-1, with +180 kept.
  int d = (to - from) % kHeadingCount;
  if (d < 0) d += kHeadingCount;
  return d > kHeadingCount / 2 ? d - kHeadingCount : d;
}

double log_score(const HeadingForecast& forecast, int heading) {
  return forecast.log_probability(heading);
}

CrpsTerms circular_crps_terms(const std::array<double, kHeadingCount>& q, int heading) {
  constexpr int n = kHeadingCount;
  constexpr int half = kHeadingCount / 2;
  // D(0) and W(0) directly (index k is heading k + 1).
  double d = 0.0;
  double w = 0.0;
  double total = 0.0;
  for (int b = 0; b < n; ++b) {
    const auto k = static_cast<std::size_t>(b);
    d += q[k] * std::min(b, n - b);
    if (b >= 1 && b <= half) w += q[k];
    total += q[k];
  }
  double expected_pair = 0.0;  // sum_a q(a) D(a)
  double at_heading = 0.0;
  for (int a = 0; a < n; ++a) {
    expected_pair += q[static_cast<std::size_t>(a)] * d;
    if (a + 1 == heading) at_heading = d;
    d += total - 2.0 * w;
    w += q[static_cast<std::size_t>((a + half + 1) % n)] - q[static_cast<std::size_t>((a + 1) % n)];
  }
  return {at_heading - 0.5 * expected_pair, expected_pair};
}

double circular_crps(const std::array<double, kHeadingCount>& probability, int heading) {
  return circular_crps_terms(probability, heading).crps;
}

double circular_crps(const HeadingForecast& forecast, int heading) {
  return circular_crps(forecast.probabilities(), heading);
}

double randomised_pit(const HeadingForecast& forecast, int heading, double v) {
  const int mode = forecast.mode();
  const int error = signed_offset(mode, heading);
  double below = 0.0;
  for (int e = -(kHeadingCount / 2 - 1); e < error; ++e) {
    const int h = ((mode - 1 + e) % kHeadingCount + kHeadingCount) % kHeadingCount + 1;
    below += forecast.probability(h);
  }
  return std::clamp(below + v * forecast.probability(heading), 0.0, 1.0);
}

void PitHistogram::add(double u) {
  const int bin = std::clamp(static_cast<int>(std::floor(u * kPitBins)), 0, kPitBins - 1);
  ++counts[static_cast<std::size_t>(bin)];
}

void PitHistogram::add(const PitHistogram& other) {
  for (std::size_t b = 0; b < counts.size(); ++b) counts[b] += other.counts[b];
}

int PitHistogram::total() const {
  int sum = 0;
  for (const int c : counts) sum += c;
  return sum;
}

void ForecastScoreSums::add(const HeadingForecast& forecast, int heading, double v) {
  ++n;
  log_score += abcirl::log_score(forecast, heading);
  const CrpsTerms terms = circular_crps_terms(forecast.probabilities(), heading);
  crps += terms.crps;
  spread += terms.spread;
  mode_error += angular_distance(forecast.mode(), heading);
  pit.add(randomised_pit(forecast, heading, v));
}

void ForecastScoreSums::add(const ForecastScoreSums& other) {
  n += other.n;
  log_score += other.log_score;
  crps += other.crps;
  spread += other.spread;
  mode_error += other.mode_error;
  pit.add(other.pit);
}

}  // namespace abcirl
