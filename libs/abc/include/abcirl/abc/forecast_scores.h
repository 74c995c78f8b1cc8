#pragma once

#include <array>

#include <abcirl/abc/forecast.h>

namespace abcirl {

// Proper scores of a heading forecast against the heading observed (docs/model.md 5,
// "Scores"). Each is computed in O(360) per step.

/// The geodesic angle between two integer headings, in degrees (0..180).
int angular_distance(int a, int b);

/// The signed angle from heading `from` to heading `to`, in degrees, in -179..180
/// (counter-clockwise positive; the antipode is +180).
int signed_offset(int from, int to);

/// log q(h) in nats (higher is better).
double log_score(const HeadingForecast& forecast, int heading);

/// The circular continuous ranked probability score of `forecast` at `heading`, in degrees
/// (lower is better): CRPS = E d(H, h) - E d(H, H') / 2, H and H' independent draws from the
/// forecast and d the geodesic angle. With D(a) = sum_b q(b) d(a, b) it is D(h) - sum_a q(a)
/// D(a) / 2, and D follows round the circle by D(a + 1) = D(a) + 1 - 2 W(a), W(a) the mass
/// of the 180 headings a + 1 .. a + 180, so the whole costs O(360).
double circular_crps(const std::array<double, kHeadingCount>& probability, int heading);
double circular_crps(const HeadingForecast& forecast, int heading);

/// The CRPS with its second term: `spread` = E d(H, H'), the forecast's mean angle between two
/// draws in degrees (0 for a point mass, 90 for the uniform distribution), a measure of its
/// sharpness that needs no observation.
struct CrpsTerms {
  double crps = 0.0;
  double spread = 0.0;
};
CrpsTerms circular_crps_terms(const std::array<double, kHeadingCount>& probability, int heading);

/// The randomised probability integral transform of the signed angular error of `heading`
/// from the forecast's mode m: the circle is cut opposite m, the errors e = -179 .. 180 are
/// ordered, and u = F(e-) + v q(m + e) with F(e-) the forecast's mass of the errors below e and
/// v in [0, 1) a uniform draw. For a calibrated forecast u is uniform on [0, 1].
double randomised_pit(const HeadingForecast& forecast, int heading, double v);

/// Number of bins of a PIT histogram (each 0.05 wide).
inline constexpr int kPitBins = 20;

/// Counts of PIT values in kPitBins equal bins of [0, 1].
struct PitHistogram {
  std::array<int, kPitBins> counts{};
  void add(double u);
  void add(const PitHistogram& other);
  int total() const;
};

/// Sums over a set of steps of the scores of the forecasts (docs/formats.md, scores.csv).
struct ForecastScoreSums {
  int n = 0;
  double log_score = 0.0;   ///< sum of log q_t(h_t), nats
  double crps = 0.0;        ///< sum of the circular CRPS, degrees
  double spread = 0.0;      ///< sum of E d(H, H') (CrpsTerms::spread), degrees
  double mode_error = 0.0;  ///< sum of the angle between the forecast's mode and h_t, degrees
  PitHistogram pit;

  /// Scores `forecast` at the observed `heading`; `v` is the PIT's uniform draw.
  void add(const HeadingForecast& forecast, int heading, double v);
  void add(const ForecastScoreSums& other);
};

}  // namespace abcirl
