#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/switching/chain.h>
#include <abcirl/switching/semi_markov.h>

namespace abcirl {
namespace {

using testing::near;

// Every segmentation of T steps, walked as the rule says (independent of the recursions): at
// a free decision t either the primary decides (1 - onset(t)) or a takeover of d decisions
// starts (onset(t) dwell(d - 1)); one still running at the end lasts at least as long as seen
// (P(d >= seen)). Each is reported with its probability, labels and completed durations.
struct Segmentation {
  double probability = 1.0;
  std::vector<bool> labels;
  std::vector<int> completed;  // durations of the takeovers that ended before the last step
  std::vector<int> censored;   // the running takeover's length at the end, if any
  std::vector<int> starts;     // decisions at which a takeover starts
  std::vector<int> free;       // free decisions (the primary's and the takeovers' starts)
};

void walk(int t, Segmentation current, const Eigen::VectorXd& onset, const Eigen::VectorXd& dwell,
          const std::function<void(const Segmentation&)>& visit) {
  const int steps = static_cast<int>(onset.size());
  if (t == steps) {
    visit(current);
    return;
  }
  current.free.push_back(t);
  Segmentation primary = current;
  primary.probability *= 1.0 - onset(t);
  primary.labels.push_back(false);
  walk(t + 1, primary, onset, dwell, visit);
  const int cap = static_cast<int>(dwell.size());
  const int seen = steps - t;
  for (int d = 1; d <= cap; ++d) {
    Segmentation takeover = current;
    takeover.starts.push_back(t);
    takeover.labels.insert(takeover.labels.end(), static_cast<std::size_t>(std::min(d, seen)),
                           true);
    if (d < seen) {
      takeover.probability *= onset(t) * dwell(d - 1);
      takeover.completed.push_back(d);
      walk(t + d, takeover, onset, dwell, visit);
    } else {
      // Runs to the end (d == seen ends exactly at the last step, which counts as censored):
      // all durations >= seen at once.
      takeover.probability *= onset(t) * dwell.tail(cap - d + 1).sum();
      takeover.censored.push_back(seen);
      walk(steps, takeover, onset, dwell, visit);
      break;
    }
  }
}

struct Enumeration {
  double log_likelihood = 0.0;
  std::vector<double> secondary, onset, free;
  std::vector<double> ended, continued;
  std::vector<bool> best;
};

Enumeration enumerate(const LogEmissions& emissions, const Eigen::VectorXd& onset,
                      const Eigen::VectorXd& dwell) {
  const int steps = static_cast<int>(emissions.rows());
  const auto cap = static_cast<std::size_t>(dwell.size());
  Enumeration result;
  result.secondary.assign(static_cast<std::size_t>(steps), 0.0);
  result.onset.assign(static_cast<std::size_t>(steps), 0.0);
  result.free.assign(static_cast<std::size_t>(steps), 0.0);
  result.ended.assign(cap, 0.0);
  result.continued.assign(cap, 0.0);
  double total = 0.0, best = -1.0;
  walk(0, {}, onset, dwell, [&](const Segmentation& s) {
    double log_emission = 0.0;
    for (int t = 0; t < steps; ++t) {
      log_emission += emissions(t, s.labels[static_cast<std::size_t>(t)] ? 1 : 0);
    }
    const double joint = s.probability * std::exp(log_emission);
    total += joint;
    for (int t = 0; t < steps; ++t) {
      const auto i = static_cast<std::size_t>(t);
      if (s.labels[i]) result.secondary[i] += joint;
    }
    for (const int t : s.starts) result.onset[static_cast<std::size_t>(t)] += joint;
    for (const int t : s.free) result.free[static_cast<std::size_t>(t)] += joint;
    for (const int d : s.completed) {
      result.ended[static_cast<std::size_t>(d - 1)] += joint;
      for (int k = 1; k < d; ++k) result.continued[static_cast<std::size_t>(k - 1)] += joint;
    }
    for (const int seen : s.censored) {
      for (int k = 1; k < seen; ++k) result.continued[static_cast<std::size_t>(k - 1)] += joint;
    }
    if (joint > best) {
      best = joint;
      result.best = s.labels;
    }
  });
  for (double& p : result.secondary) p /= total;
  for (double& p : result.onset) p /= total;
  for (double& p : result.free) p /= total;
  for (double& n : result.ended) n /= total;
  for (double& n : result.continued) n /= total;
  result.log_likelihood = std::log(total);
  return result;
}

LogEmissions random_emissions(int steps, std::uint64_t seed, double spread = 6.0) {
  std::mt19937_64 generator(seed);
  LogEmissions emissions(steps, 2);
  for (int t = 0; t < steps; ++t) {
    for (int c = 0; c < 2; ++c) emissions(t, c) = -spread * testing::portable_uniform(generator);
  }
  return emissions;
}

Eigen::VectorXd random_onsets(int steps, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  Eigen::VectorXd onset(steps);
  for (int t = 0; t < steps; ++t) onset(t) = 0.05 + 0.9 * testing::portable_uniform(generator);
  return onset;
}

Eigen::VectorXd normalised(Eigen::VectorXd p) { return p / p.sum(); }

TEST(SemiMarkov, ForwardBackwardEqualsEnumerationOverAllSegmentations) {
  const std::vector<Eigen::VectorXd> dwells = {
      normalised(Eigen::VectorXd::Ones(1)),
      normalised((Eigen::VectorXd(3) << 0.2, 0.5, 0.3).finished()),
      normalised((Eigen::VectorXd(5) << 0.0, 0.4, 0.0, 0.1, 0.5).finished()),
      normalised((Eigen::VectorXd(12) << 1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1, 1).finished())};
  for (std::size_t w = 0; w < dwells.size(); ++w) {
    for (const int steps : {1, 2, 5, 9, 12}) {
      const auto seed = static_cast<std::uint64_t>(100 * w + static_cast<std::size_t>(steps));
      const LogEmissions emissions = random_emissions(steps, seed);
      const Eigen::VectorXd onset = random_onsets(steps, seed + 1);
      const Enumeration truth = enumerate(emissions, onset, dwells[w]);
      const SemiMarkovPosterior posterior =
          semi_markov_forward_backward(emissions, onset, dwells[w]);
      SCOPED_TRACE("dwell " + std::to_string(w) + ", " + std::to_string(steps) + " steps");
      EXPECT_TRUE(near(posterior.log_likelihood, truth.log_likelihood, 1e-11));
      for (int t = 0; t < steps; ++t) {
        EXPECT_TRUE(
            near(posterior.secondary(t), truth.secondary[static_cast<std::size_t>(t)], 1e-12))
            << "step " << t;
        EXPECT_TRUE(near(posterior.onset(t), truth.onset[static_cast<std::size_t>(t)], 1e-12))
            << "onset " << t;
        EXPECT_TRUE(near(posterior.free(t), truth.free[static_cast<std::size_t>(t)], 1e-12))
            << "free " << t;
      }
      for (Eigen::Index k = 0; k < dwells[w].size(); ++k) {
        const auto i = static_cast<std::size_t>(k);
        EXPECT_TRUE(near(posterior.ended(k), truth.ended[i], 1e-12)) << "ended " << k + 1;
        EXPECT_TRUE(near(posterior.continued(k), truth.continued[i], 1e-12))
            << "continued " << k + 1;
      }
      EXPECT_EQ(semi_markov_viterbi(emissions, onset, dwells[w]), truth.best);
    }
  }
}

// The study's rule (docs/model.md 3) is the special case of a dwell of exactly `dwell` and an
// onset that depends on the trigger only: the semi-Markov recursions give the engaged
// chain's numbers, on a sequence as long as a study run.
TEST(SemiMarkov, FixedRuleIsTheEngagedChain) {
  const int steps = 2000;
  const LogEmissions emissions = random_emissions(steps, 17, 40.0);
  ChainParameters chain;
  chain.model = DwellModel::kEngaged;
  chain.dwell = 10;
  chain.onset = 1e-6;
  chain.onset_near = 0.4;
  Triggers triggers;
  Eigen::VectorXd onset(steps);
  for (int t = 0; t < steps; ++t) {
    triggers.push_back((t / 7) % 5 == 0 ? 1 : 0);
    onset(t) = triggers.back() != 0 ? chain.onset_near : chain.onset;
  }
  Eigen::VectorXd dwell = Eigen::VectorXd::Zero(chain.dwell);
  dwell(chain.dwell - 1) = 1.0;
  const ChainPosterior engaged = forward_backward(emissions, chain, triggers);
  const SemiMarkovPosterior semi = semi_markov_forward_backward(emissions, onset, dwell);
  EXPECT_TRUE(near(semi.log_likelihood, engaged.log_likelihood, 1e-9, 1e-13));
  // The engaged chain's log-space sums carry a rounding of eps |log-likelihood| (about 4e-12
  // here) a step, about 2e-10 over the run.
  EXPECT_LT((semi.secondary - engaged.secondary).cwiseAbs().maxCoeff(), 1e-9);
  std::array<double, 2> onsets{}, opportunities{};
  for (int t = 0; t < steps; ++t) {
    onsets[triggers[static_cast<std::size_t>(t)]] += semi.onset(t);
    opportunities[triggers[static_cast<std::size_t>(t)]] += semi.free(t);
  }
  for (int gate = 0; gate < 2; ++gate) {
    const auto g = static_cast<std::size_t>(gate);
    EXPECT_TRUE(near(onsets[g], engaged.expected_onsets[g], 1e-8, 1e-10));
    EXPECT_TRUE(near(opportunities[g], engaged.expected_opportunities[g], 1e-8, 1e-10));
  }
  EXPECT_EQ(semi_markov_viterbi(emissions, onset, dwell), viterbi(emissions, chain, triggers));
}

TEST(SemiMarkov, PeakedEmissionsDoNotUnderflow) {
  const Eigen::VectorXd dwell = normalised((Eigen::VectorXd(6) << 1, 1, 1, 4, 1, 1).finished());
  LogEmissions emissions(200, 2);
  emissions.col(0).setConstant(-1.0);
  emissions.col(1).setConstant(-5000.0);  // exp() of this underflows
  emissions.block(50, 0, 4, 1).setConstant(-5000.0);
  emissions.block(50, 1, 4, 1).setConstant(-1.0);
  const Eigen::VectorXd onset = Eigen::VectorXd::Constant(200, 1e-3);
  const SemiMarkovPosterior posterior = semi_markov_forward_backward(emissions, onset, dwell);
  ASSERT_TRUE(std::isfinite(posterior.log_likelihood));
  for (int t = 0; t < 200; ++t) {
    EXPECT_NEAR(posterior.secondary(t), t >= 50 && t < 54 ? 1.0 : 0.0, 1e-12) << t;
  }
  EXPECT_NEAR(posterior.ended(3), 1.0, 1e-3);  // one takeover of 4, not two shorter ones
  const std::vector<bool> labels = semi_markov_viterbi(emissions, onset, dwell);
  for (int t = 0; t < 200; ++t) EXPECT_EQ(labels[static_cast<std::size_t>(t)], t >= 50 && t < 54);
}

TEST(SemiMarkov, DwellHazardEndsAtTheCap) {
  const Eigen::VectorXd hazard =
      dwell_hazard((Eigen::VectorXd(4) << 0.5, 0.25, 0.25, 0.0).finished());
  EXPECT_DOUBLE_EQ(hazard(0), 0.5);
  EXPECT_DOUBLE_EQ(hazard(1), 0.5);
  EXPECT_DOUBLE_EQ(hazard(2), 1.0);
  EXPECT_DOUBLE_EQ(hazard(3), 1.0);
}

TEST(SemiMarkov, RejectsBadParameters) {
  const LogEmissions emissions = random_emissions(3, 1);
  const Eigen::VectorXd onset = Eigen::VectorXd::Constant(3, 0.1);
  const Eigen::VectorXd dwell = Eigen::VectorXd::Constant(2, 0.5);
  EXPECT_THROW(semi_markov_forward_backward(emissions, onset, Eigen::VectorXd::Constant(2, 0.6)),
               std::invalid_argument);
  EXPECT_THROW(semi_markov_forward_backward(emissions, Eigen::VectorXd::Constant(2, 0.1), dwell),
               std::invalid_argument);
  EXPECT_THROW(semi_markov_forward_backward(emissions, Eigen::VectorXd::Constant(3, 1.1), dwell),
               std::invalid_argument);
  LogEmissions bad = emissions;
  bad(1, 1) = std::nan("");
  EXPECT_THROW(semi_markov_viterbi(bad, onset, dwell), std::invalid_argument);
}

}  // namespace
}  // namespace abcirl
