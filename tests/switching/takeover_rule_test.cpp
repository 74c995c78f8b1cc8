#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/random.h>
#include <abcirl/switching/semi_markov.h>
#include <abcirl/switching/takeover_rule.h>

namespace abcirl {
namespace {

using testing::near;

// A known rule and its data: a distance that wanders over [0, 4], takeovers started with the
// logistic hazard at free decisions and lasting a dwell drawn from `dwell`, and per-step
// observations y_t ~ N(0, 1) from the primary and N(1.5, 1) from the secondary (log emissions
// the Gaussian log densities), all from portable draws of one seeded generator.
struct Synthetic {
  Eigen::VectorXd distance;
  LogEmissions emissions;
  std::vector<bool> labels;
};

Synthetic simulate(const LogisticHazard& hazard, const Eigen::VectorXd& dwell, int steps,
                   std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  Synthetic s{Eigen::VectorXd(steps), LogEmissions(steps, 2), {}};
  double d = 2.0;
  int remaining = 0;
  for (int t = 0; t < steps; ++t) {
    d = std::clamp(d + 0.3 * portable_normal(generator), 0.0, 4.0);
    s.distance(t) = d;
    if (remaining == 0 && portable_uniform(generator) < hazard.probability(d)) {
      double u = portable_uniform(generator), cumulative = 0.0;
      remaining = static_cast<int>(dwell.size());
      for (Eigen::Index k = 0; k < dwell.size(); ++k) {
        cumulative += dwell(k);
        if (u < cumulative) {
          remaining = static_cast<int>(k + 1);
          break;
        }
      }
    }
    const bool secondary = remaining > 0;
    if (remaining > 0) --remaining;
    s.labels.push_back(secondary);
    const double y = (secondary ? 1.5 : 0.0) + portable_normal(generator);
    s.emissions(t, 0) = -0.5 * y * y;
    s.emissions(t, 1) = -0.5 * (y - 1.5) * (y - 1.5);
  }
  return s;
}

struct Recovered {
  LogisticHazard hazard;
  NegativeBinomial negative_binomial;
  Eigen::VectorXd dwell;
};

// EM of the chain alone (the emissions are known): the fit's M-steps from a vague start.
Recovered recover(const Synthetic& s, DwellFamily family, int cap) {
  Recovered r{{0.0, 0.0}, {2.0, 0.2}, {}};
  r.dwell = negative_binomial_dwell(r.negative_binomial, cap);
  Eigen::VectorXd onset(s.distance.size());
  for (int iteration = 0; iteration < 150; ++iteration) {
    for (Eigen::Index t = 0; t < onset.size(); ++t) onset(t) = r.hazard.probability(s.distance(t));
    const SemiMarkovPosterior posterior = semi_markov_forward_backward(s.emissions, onset, r.dwell);
    r.hazard = fit_logistic_hazard(s.distance, posterior.free, posterior.onset, r.hazard);
    if (family == DwellFamily::kNegativeBinomial) {
      r.negative_binomial =
          fit_negative_binomial_dwell(posterior.ended, posterior.continued, r.negative_binomial);
      r.dwell = negative_binomial_dwell(r.negative_binomial, cap);
    } else {
      r.dwell = fit_nonparametric_dwell(posterior.ended, posterior.continued, r.dwell);
    }
  }
  return r;
}

TEST(TakeoverRule, EmRecoversAKnownNegativeBinomialDwellAndLogisticHazard) {
  const int cap = 40;
  const LogisticHazard hazard{1.0, -2.5};
  const NegativeBinomial truth{4.0, 0.3};
  const Eigen::VectorXd dwell = negative_binomial_dwell(truth, cap);
  const Synthetic s = simulate(hazard, dwell, 20000, 7);
  const Recovered r = recover(s, DwellFamily::kNegativeBinomial, cap);
  const DwellSummary want = summarize_dwell(dwell), got = summarize_dwell(r.dwell);
  std::printf("hazard %.3f %+.3f d (true %.1f %+.1f d); dwell mean %.2f sd %.2f (true %.2f %.2f)\n",
              r.hazard.intercept, r.hazard.slope, hazard.intercept, hazard.slope, got.mean, got.sd,
              want.mean, want.sd);
  EXPECT_TRUE(near(r.hazard.intercept, hazard.intercept, 0.3));
  EXPECT_TRUE(near(r.hazard.slope, hazard.slope, 0.3));
  EXPECT_TRUE(near(got.mean, want.mean, 0.0, 0.05));
  EXPECT_TRUE(near(got.sd, want.sd, 0.0, 0.1));
}

// A dwell no negative binomial is (uniform on 6..25, like Experiment 4's): the free dwell finds
// its mean within 5% and its distribution function within 0.15 everywhere (Kolmogorov
// distance: with 401 takeovers sampling alone allows 0.068 at 95%, and at this emission
// separation, 1.5 standard deviations, the end of a takeover is a guess within a few steps;
// the estimate's probabilities themselves are spiky).
TEST(TakeoverRule, EmRecoversAUniformDwellNonparametrically) {
  const int cap = 40;
  const LogisticHazard hazard{1.0, -2.5};
  Eigen::VectorXd dwell = Eigen::VectorXd::Zero(cap);
  dwell.segment(5, 20).setConstant(1.0 / 20.0);
  const Synthetic s = simulate(hazard, dwell, 20000, 9);
  int takeovers = 0;
  for (std::size_t t = 0; t < s.labels.size(); ++t) {
    takeovers += s.labels[t] && (t == 0 || !s.labels[t - 1]) ? 1 : 0;
  }
  const Recovered free = recover(s, DwellFamily::kNonparametric, cap);
  double kolmogorov = 0.0, want = 0.0, got = 0.0;
  for (int k = 0; k < cap; ++k) {
    want += dwell(k);
    got += free.dwell(k);
    kolmogorov = std::max(kolmogorov, std::abs(want - got));
  }
  std::printf(
      "nonparametric (%d takeovers): Kolmogorov distance %.3f, mean %.2f, hazard %.3f "
      "%+.3f d\n",
      takeovers, kolmogorov, summarize_dwell(free.dwell).mean, free.hazard.intercept,
      free.hazard.slope);
  EXPECT_LT(kolmogorov, 0.15);
  EXPECT_TRUE(near(summarize_dwell(free.dwell).mean, 15.5, 0.0, 0.05));
  EXPECT_TRUE(near(free.hazard.slope, hazard.slope, 0.4));
}

TEST(TakeoverRule, LogisticHazardMatchesClosedFormForConstantDistance) {
  // With one distance the MLE of the hazard is the share of onsets among free decisions.
  const Eigen::VectorXd distance = Eigen::VectorXd::Constant(4, 1.0);
  const Eigen::VectorXd free = (Eigen::VectorXd(4) << 1.0, 0.5, 1.0, 0.5).finished();
  const Eigen::VectorXd onset = (Eigen::VectorXd(4) << 0.2, 0.1, 0.3, 0.0).finished();
  const LogisticHazard h = fit_logistic_hazard(distance, free, onset, {0.0, 0.0});
  // The solver stops when the Newton decrement promises less than 1e-9 nats; with an
  // information of 3 / (0.2 * 0.8) = 18.75 in p that leaves p within sqrt(2e-9 / 18.75) = 1e-5.
  EXPECT_TRUE(near(h.probability(1.0), 0.6 / 3.0, 1e-5));
}

TEST(TakeoverRule, DwellSummaryAndNames) {
  const Eigen::VectorXd dwell = (Eigen::VectorXd(4) << 0.1, 0.4, 0.4, 0.1).finished();
  const DwellSummary s = summarize_dwell(dwell);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_EQ(s.q10, 1);
  EXPECT_EQ(s.q90, 3);
  EXPECT_NEAR(negative_binomial_dwell({3.0, 0.4}, 30).sum(), 1.0, 1e-12);
  EXPECT_EQ(parse_dwell_family("nonparametric"), DwellFamily::kNonparametric);
  EXPECT_THROW(parse_dwell_family("uniform"), InputError);
}

}  // namespace
}  // namespace abcirl
