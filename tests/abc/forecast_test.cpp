#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/exponential.h>
#include <abcirl/abc/forecast.h>
#include <abcirl/abc/forecast_scores.h>
#include <abcirl/abc/inference.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/random.h>
#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

using Distribution = std::array<double, kHeadingCount>;

// A random distribution over the headings: Dirichlet-like weights raised to `sharpness` (large
// values concentrate the mass on a few headings).
Distribution random_distribution(std::mt19937_64& generator, double sharpness) {
  Distribution q{};
  double total = 0.0;
  for (double& value : q) {
    value = std::pow(-std::log(1.0 - portable_uniform(generator)), sharpness);
    total += value;
  }
  for (double& value : q) value /= total;
  return q;
}

HeadingForecast forecast_of(const Distribution& q) {
  HeadingForecast forecast;
  forecast.set_masses(q, nullptr, 0.0);
  return forecast;
}

double brute_force_crps(const Distribution& q, int heading) {
  double to_heading = 0.0;
  double pairs = 0.0;
  for (int a = 1; a <= kHeadingCount; ++a) {
    const double qa = q[static_cast<std::size_t>(a - 1)];
    to_heading += qa * angular_distance(a, heading);
    for (int b = 1; b <= kHeadingCount; ++b) {
      pairs += qa * q[static_cast<std::size_t>(b - 1)] * angular_distance(a, b);
    }
  }
  return to_heading - 0.5 * pairs;
}

// E_p[score(q, H)] for the CRPS and the log score.
double expected_crps(const Distribution& q, const Distribution& p) {
  double sum = 0.0;
  for (int h = 1; h <= kHeadingCount; ++h)
    sum += p[static_cast<std::size_t>(h - 1)] * circular_crps(q, h);
  return sum;
}

double expected_log_score(const Distribution& q, const Distribution& p) {
  const HeadingForecast forecast = forecast_of(q);
  double sum = 0.0;
  for (int h = 1; h <= kHeadingCount; ++h) {
    sum += p[static_cast<std::size_t>(h - 1)] * log_score(forecast, h);
  }
  return sum;
}

TEST(ForecastScores, AngularDistanceAndSignedOffsetGoRoundTheCircle) {
  EXPECT_EQ(angular_distance(1, 360), 1);
  EXPECT_EQ(angular_distance(10, 190), 180);
  EXPECT_EQ(angular_distance(350, 20), 30);
  EXPECT_EQ(signed_offset(350, 20), 30);
  EXPECT_EQ(signed_offset(20, 350), -30);
  EXPECT_EQ(signed_offset(10, 190), 180);
  EXPECT_EQ(signed_offset(190, 10), 180);
  EXPECT_EQ(signed_offset(100, 281), -179);
}

// The mode is the most probable heading, the smallest of tied ones: on sharp and flat random
// forecasts it is what a scan for a strictly larger probability finds, and ties in any lane
// of the search go to the smallest heading.
TEST(ForecastScores, ModeIsTheSmallestMostProbableHeading) {
  std::mt19937_64 generator(7);
  for (const double sharpness : {0.5, 4.0, 40.0}) {
    for (int k = 0; k < 50; ++k) {
      const Distribution q = random_distribution(generator, sharpness);
      const HeadingForecast forecast = forecast_of(q);
      std::size_t best = 0;
      for (std::size_t h = 1; h < q.size(); ++h) {
        if (forecast.probabilities()[h] > forecast.probabilities()[best]) best = h;
      }
      EXPECT_EQ(forecast.mode(), static_cast<int>(best) + 1);
    }
  }
  EXPECT_EQ(HeadingForecast().mode(), 1);  // uniform: every heading ties
  for (const int first : {2, 9, 17, 359}) {
    Distribution q{};
    q.fill(1.0);
    q[static_cast<std::size_t>(first - 1)] = 3.0;
    q[359] = 3.0;
    EXPECT_EQ(forecast_of(q).mode(), first) << "tie of " << first << " and 360";
  }
}

TEST(ForecastScores, CircularCrpsEqualsTheQuadraticBruteForce) {
  std::mt19937_64 generator(11);
  for (const double sharpness : {0.5, 1.0, 4.0, 20.0}) {
    const Distribution q = random_distribution(generator, sharpness);
    for (const int heading : {1, 17, 180, 181, 359, 360}) {
      EXPECT_TRUE(testing::near(circular_crps(q, heading), brute_force_crps(q, heading), 1e-10))
          << "sharpness " << sharpness << " heading " << heading;
    }
  }
}

TEST(ForecastScores, CrpsOfAPointMassIsTheAngleAndOfTheUniformIsKnown) {
  Distribution point{};
  point[99] = 1.0;  // heading 100
  EXPECT_TRUE(testing::near(circular_crps(point, 100), 0.0, 1e-12));
  EXPECT_TRUE(testing::near(circular_crps(point, 130), 30.0, 1e-12));
  EXPECT_TRUE(testing::near(circular_crps(point, 280), 180.0, 1e-12));
  // Uniform: E d(H, h) = 90 and E d(H, H') = 90, so the CRPS is 45 at every heading.
  Distribution uniform{};
  uniform.fill(1.0 / kHeadingCount);
  EXPECT_TRUE(testing::near(circular_crps(uniform, 7), 45.0, 1e-10));
}

// Propriety: the expected score under the forecast itself is at least as good as that of any
// other forecast. Both scores beat every random alternative strictly here.
TEST(ForecastScores, BothScoresAreProperOnSyntheticData) {
  std::mt19937_64 generator(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Distribution truth = random_distribution(generator, trial % 2 == 0 ? 2.0 : 8.0);
    const double own_crps = expected_crps(truth, truth);
    const double own_log = expected_log_score(truth, truth);
    for (int other = 0; other < 5; ++other) {
      Distribution alternative = random_distribution(generator, 2.0 + other);
      // A blend near the truth as well as distributions far from it.
      if (other == 0) {
        for (std::size_t k = 0; k < alternative.size(); ++k) {
          alternative[k] = 0.9 * truth[k] + 0.1 * alternative[k];
        }
      }
      EXPECT_LT(own_crps, expected_crps(alternative, truth)) << trial << "/" << other;
      EXPECT_GT(own_log, expected_log_score(alternative, truth)) << trial << "/" << other;
    }
  }
}

// The circular CRPS with the geodesic angle is proper but not strictly: the distance has no
// even harmonics, so moving mass between a heading and its antipode symmetrically (p(h) and
// p(h + 180) changed by the same amount) changes no expected score.
TEST(ForecastScores, CircularCrpsIgnoresAntipodallySymmetricChanges) {
  std::mt19937_64 generator(13);
  const Distribution truth = random_distribution(generator, 1.0);
  Distribution shifted = truth;
  const double move = 0.5 * std::min({truth[9], truth[189], truth[49], truth[229]});
  shifted[9] -= move;
  shifted[189] -= move;
  shifted[49] += move;
  shifted[229] += move;
  EXPECT_TRUE(testing::near(expected_crps(shifted, truth), expected_crps(truth, truth), 1e-10));
  EXPECT_GT(expected_log_score(truth, truth), expected_log_score(shifted, truth));
}

// Headings drawn from the forecast itself give a flat PIT histogram; from a forecast that is too
// sharp (the truth is wider), a U-shaped one.
TEST(ForecastScores, RandomisedPitIsUniformForACalibratedForecast) {
  std::mt19937_64 generator(14);
  const auto chi_square = [](const PitHistogram& histogram) {
    const double expected = static_cast<double>(histogram.total()) / kPitBins;
    double sum = 0.0;
    for (const int count : histogram.counts)
      sum += (count - expected) * (count - expected) / expected;
    return sum;
  };
  const Distribution wide = random_distribution(generator, 3.0);
  Distribution sharp = wide;
  double total = 0.0;
  for (double& value : sharp) total += (value = value * value * value);
  for (double& value : sharp) value /= total;
  const HeadingForecast calibrated = forecast_of(wide);
  const HeadingForecast overconfident = forecast_of(sharp);
  PitHistogram good;
  PitHistogram bad;
  for (int draw = 0; draw < 20000; ++draw) {
    // A heading from `wide` by inversion.
    const double u = portable_uniform(generator);
    double cumulative = 0.0;
    int heading = kHeadingCount;
    for (int h = 1; h <= kHeadingCount; ++h) {
      cumulative += wide[static_cast<std::size_t>(h - 1)];
      if (u < cumulative) {
        heading = h;
        break;
      }
    }
    const double v = portable_uniform(generator);
    good.add(randomised_pit(calibrated, heading, v));
    bad.add(randomised_pit(overconfident, heading, v));
  }
  // 19 degrees of freedom: the 99.9% point is 43.8.
  EXPECT_LT(chi_square(good), 43.8);
  EXPECT_GT(chi_square(bad), 200.0);
}

TEST(KernelProfiles, ExponentialNormaliserMatchesTheSumOverBoundaryStates) {
  for (const double gamma : {0.0, 0.5, 10.0, 100.0, 1000.0}) {
    double sum = 0.0;
    const Vec2 reference = kStepLength * heading_vector(kHeadingCount);
    for (int h = 1; h <= kHeadingCount; ++h) {
      sum += std::exp(-gamma * (kStepLength * heading_vector(h) - reference).norm());
    }
    EXPECT_TRUE(testing::near(log_exponential_normaliser(gamma), std::log(sum), 1e-13)) << gamma;
    const KernelProfile profile = KernelProfile::exponential(gamma);
    EXPECT_TRUE(testing::near(profile.log_probability(0), -std::log(sum), 1e-13)) << gamma;
    double total = 0.0;
    for (int d = 0; d < kHeadingCount; ++d)
      total += profile.circular()[static_cast<std::size_t>(d)];
    EXPECT_TRUE(testing::near(total, 1.0, 1e-13)) << gamma;
  }
}

// `count` particles with log weights uniform in [-40, 0] (unnormalised) and headings
// first + floor(span u), drawn in turn from std::mt19937_64(seed).
std::pair<Eigen::VectorXd, std::vector<int>> random_particles(std::uint64_t seed, int count,
                                                              int first, double span) {
  std::mt19937_64 generator(seed);
  Eigen::VectorXd log_probability(count);
  std::vector<int> headings(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    log_probability(i) = -40.0 * portable_uniform(generator);
    headings[static_cast<std::size_t>(i)] =
        first + static_cast<int>(span * portable_uniform(generator));
  }
  return {log_probability, headings};
}

// The forecast of a posterior through a kernel, against the sum over particles and headings
// done directly in log space; a Gaussian kernel at a tiny scale puts most headings far below
// the smallest double, where the forecast still gives exact logs.
TEST(KernelMixtures, ForecastEqualsTheDirectMixtureIncludingFarTails) {
  const int particles = 140;
  auto [log_probability, headings] = random_particles(15, particles, 100, 30.0);
  log_probability.array() -= std::log(log_probability.array().exp().sum());
  const GaussianVarianceKernel kernel;
  for (const double scale : {0.05, 0.001}) {
    const KernelProfile profile = KernelProfile::of(kernel, scale);
    KernelMixtureForecaster forecaster;
    HeadingForecast forecast;
    forecaster.forecast(log_probability, headings, profile, forecast);
    for (int h = 1; h <= kHeadingCount; ++h) {
      // Direct: log sum_i p_i w(d) / Z with Z the sum of w over the 360 states.
      double log_z_top = -1e300;
      std::vector<double> offsets(kHeadingCount);
      for (int b = 0; b < kHeadingCount; ++b) {
        const double d = boundary_offset_distance(angular_distance(b + 1, kHeadingCount));
        offsets[static_cast<std::size_t>(b)] = -d * d / (2.0 * scale * scale);
        log_z_top = std::max(log_z_top, offsets[static_cast<std::size_t>(b)]);
      }
      double z = 0.0;
      for (const double o : offsets) z += std::exp(o - log_z_top);
      const double log_z = log_z_top + std::log(z);
      double top = -1e300;
      std::vector<double> terms(particles);
      for (int i = 0; i < particles; ++i) {
        const double d =
            boundary_offset_distance(angular_distance(h, headings[static_cast<std::size_t>(i)]));
        terms[static_cast<std::size_t>(i)] =
            log_probability(i) - d * d / (2.0 * scale * scale) - log_z;
        top = std::max(top, terms[static_cast<std::size_t>(i)]);
      }
      double sum = 0.0;
      for (const double term : terms) sum += std::exp(term - top);
      const double expected = top + std::log(sum);
      EXPECT_TRUE(testing::near(forecast.log_probability(h), expected, 1e-9, 1e-12))
          << "scale " << scale << " heading " << h;
      EXPECT_TRUE(testing::near(forecast.probability(h), std::exp(expected), 1e-15, 1e-9));
    }
  }
}

Trajectory simulated_run(int steps, std::uint64_t seed) {
  WorldOptions options;
  options.max_transitions = steps;
  SwitchingController controller({0.55, 0.72}, {0.55, 1.0});
  return simulate(options, generate_obstacle_set(seed), controller);
}

// Records every method's forecast at every step.
class ForecastRecorder : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
  void consume_forecast(std::size_t method, const ForecastEvidence&,
                        const HeadingForecast& forecast) override {
    if (forecasts.size() <= method) forecasts.resize(method + 1);
    Distribution logs{};
    for (int h = 1; h <= kHeadingCount; ++h) {
      logs[static_cast<std::size_t>(h - 1)] = forecast.log_probability(h);
    }
    forecasts[method].push_back(logs);
  }
  std::vector<std::vector<Distribution>> forecasts;
};

// A forecast of step t is made before step t is seen: changing the observation of step t (its
// heading and next position) leaves every forecast up to step t as it was, bit for bit, and
// changes a later one.
TEST(Forecasts, AForecastDoesNotSeeTheStepItForecasts) {
  register_builtin_methods();
  const std::vector<std::string> methods = {"grid/exponential", "grid/gaussian",
                                            "grid/gaussian-variance", "windowed:w=3/gaussian",
                                            "fitted-exponential:first=10:growth=2"};
  const Trajectory run = simulated_run(40, 6);
  Trajectory changed = run;
  const int t = 25;
  Transition& step = changed.transitions[static_cast<std::size_t>(t)];
  step.heading = step.heading % kHeadingCount + 90;
  if (step.heading > kHeadingCount) step.heading -= kHeadingCount;
  step.next_position = step.position + kStepLength * heading_vector(step.heading);
  const auto record = [&](const Trajectory& trajectory) {
    std::vector<std::unique_ptr<Scheme>> schemes;
    for (const std::string& method : methods) {
      schemes.push_back(SchemeRegistry::instance().create(method, "test"));
    }
    ForecastRecorder recorder;
    run_inference(trajectory, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, recorder);
    return recorder.forecasts;
  };
  const auto original = record(run);
  const auto altered = record(changed);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    for (int k = 0; k <= t; ++k) {
      EXPECT_EQ(original[m][static_cast<std::size_t>(k)], altered[m][static_cast<std::size_t>(k)])
          << methods[m] << " step " << k;
    }
    EXPECT_NE(original[m][t + 1], altered[m][t + 1]) << methods[m];
  }
}

// At the first step nothing is known: a Gaussian kernel has no scale yet and forecasts the
// uniform distribution; the exponential kernel spreads the prior predictive.
TEST(Forecasts, TheFirstForecastIsThePriorPredictive) {
  register_builtin_methods();
  const Trajectory run = simulated_run(3, 7);
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(SchemeRegistry::instance().create("grid/gaussian", "test"));
  schemes.push_back(SchemeRegistry::instance().create("grid/exponential", "test"));
  ForecastRecorder recorder;
  const GridPrior prior = GridPrior::study_grid();
  run_inference(run, prior, schemes, FieldEvaluation::kFast, recorder);
  for (const double log_q : recorder.forecasts[0][0]) {
    EXPECT_TRUE(testing::near(log_q, -std::log(360.0), 1e-12));
  }
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  StepEvidence evidence;
  simulator.evaluate(run, 0, evidence);
  const KernelProfile profile = KernelProfile::exponential(10.0);
  for (int h = 1; h <= kHeadingCount; h += 7) {
    double q = 0.0;
    for (const int heading : evidence.headings) {
      q += std::exp(profile.log_probability(angular_distance(h, heading))) / 140.0;
    }
    EXPECT_TRUE(testing::near(std::exp(recorder.forecasts[1][0][static_cast<std::size_t>(h - 1)]),
                              q, 1e-15, 1e-12))
        << h;
  }
}

// The kernel methods' mixture gives the same bits in its AVX-512 variant (isa_dispatch.h).
TEST(KernelMixtureForecaster, AvxVariantIsTheSameBits) {
  if (!avx512_variants_available()) GTEST_SKIP() << "no AVX-512 variant on this CPU or build";
  const auto [log_probability, headings] = random_particles(16, 140, 1, 360.0);
  const GaussianVarianceKernel kernel;
  const KernelProfile profile = KernelProfile::of(kernel, 0.05);
  KernelMixtureForecaster forecaster;
  HeadingForecast wide;
  HeadingForecast baseline;
  use_baseline_variants(false);
  forecaster.forecast(log_probability, headings, profile, wide);
  use_baseline_variants(true);
  forecaster.forecast(log_probability, headings, profile, baseline);
  use_baseline_variants(false);
  EXPECT_EQ(std::memcmp(wide.probabilities().data(), baseline.probabilities().data(),
                        sizeof(double) * kHeadingCount),
            0);
}

}  // namespace
}  // namespace abcirl
