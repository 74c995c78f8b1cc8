#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/switching/chain.h>

namespace abcirl {
namespace {

using testing::near;

// P(labels) under the chain, walked step by step as the rule says (an implementation
// independent of the expanded-state recursions): engaged, a takeover at a free decision lasts
// exactly `dwell` steps (cut short only by the end of the sequence).
double label_probability(const std::vector<bool>& labels, const ChainParameters& chain,
                         const Triggers& triggers = {}) {
  double p = 1.0;
  const auto onset = [&](std::size_t t) {
    return !triggers.empty() && triggers[t] ? chain.onset_near : chain.onset;
  };
  if (chain.model == DwellModel::kEngaged) {
    int remaining = 0;
    for (std::size_t t = 0; t < labels.size(); ++t) {
      const bool secondary = labels[t];
      if (remaining > 0) {
        if (!secondary) return 0.0;
        --remaining;
        continue;
      }
      if (secondary) {
        p *= onset(t);
        remaining = chain.dwell - 1;
      } else {
        p *= 1.0 - onset(t);
      }
    }
    return p;
  }
  bool previous = false;
  for (std::size_t t = 0; t < labels.size(); ++t) {
    const bool secondary = labels[t];
    const double move = previous ? chain.release : onset(t);
    p *= secondary != previous ? move : 1.0 - move;
    previous = secondary;
  }
  return p;
}

struct BruteForce {
  std::vector<double> secondary;
  double log_likelihood = 0.0;
  std::vector<bool> best;
};

BruteForce enumerate(const LogEmissions& emissions, const ChainParameters& chain,
                     const Triggers& triggers) {
  const int steps = static_cast<int>(emissions.rows());
  BruteForce result;
  result.secondary.assign(static_cast<std::size_t>(steps), 0.0);
  double total = 0.0;
  double best = -1.0;
  for (std::uint32_t code = 0; code < (1u << steps); ++code) {
    std::vector<bool> labels(static_cast<std::size_t>(steps));
    double emission = 0.0;
    for (int t = 0; t < steps; ++t) {
      labels[static_cast<std::size_t>(t)] = (code >> t) & 1u;
      emission += emissions(t, labels[static_cast<std::size_t>(t)] ? 1 : 0);
    }
    const double joint = label_probability(labels, chain, triggers) * std::exp(emission);
    total += joint;
    for (int t = 0; t < steps; ++t) {
      if (labels[static_cast<std::size_t>(t)])
        result.secondary[static_cast<std::size_t>(t)] += joint;
    }
    if (joint > best) {
      best = joint;
      result.best = labels;
    }
  }
  for (double& p : result.secondary) p /= total;
  result.log_likelihood = std::log(total);
  return result;
}

LogEmissions random_emissions(int steps, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  LogEmissions emissions(steps, 2);
  for (int t = 0; t < steps; ++t) {
    for (int c = 0; c < 2; ++c) emissions(t, c) = -6.0 * testing::portable_uniform(generator);
  }
  return emissions;
}

void expect_matches_enumeration(const ChainParameters& chain, int steps, std::uint64_t seed,
                                bool triggered) {
  const LogEmissions emissions = random_emissions(steps, seed);
  Triggers triggers;
  if (triggered) {
    for (int t = 0; t < steps; ++t) triggers.push_back((t * 5 + 1) % 3 == 0 ? 1 : 0);
  }
  const BruteForce truth = enumerate(emissions, chain, triggers);
  const ChainPosterior posterior = forward_backward(emissions, chain, triggers);
  EXPECT_TRUE(near(posterior.log_likelihood, truth.log_likelihood, 1e-10));
  for (int t = 0; t < steps; ++t) {
    EXPECT_TRUE(near(posterior.secondary(t), truth.secondary[static_cast<std::size_t>(t)], 1e-12))
        << "step " << t;
  }
  EXPECT_EQ(viterbi(emissions, chain, triggers), truth.best);
}

TEST(ForwardBackward, EngagedChainEqualsEnumerationOverAllLabelSequences) {
  for (const int dwell : {1, 3, 5}) {
    for (const int steps : {1, 2, 7, 12}) {
      ChainParameters chain;
      chain.model = DwellModel::kEngaged;
      chain.dwell = dwell;
      chain.onset = 0.3;
      chain.onset_near = 0.8;
      for (const bool triggered : {false, true}) {
        expect_matches_enumeration(chain, steps, static_cast<std::uint64_t>(100 * dwell + steps),
                                   triggered);
      }
    }
  }
}

TEST(ForwardBackward, HmmEqualsEnumerationOverAllLabelSequences) {
  for (const int steps : {1, 2, 7, 12}) {
    ChainParameters chain;
    chain.model = DwellModel::kHmm;
    chain.onset = 0.2;
    chain.release = 0.35;
    chain.onset_near = 0.6;
    for (const bool triggered : {false, true}) {
      expect_matches_enumeration(chain, steps, static_cast<std::uint64_t>(7 + steps), triggered);
    }
  }
}

// Expected counts: E[onsets] and E[opportunities] by enumeration, for the M-step.
TEST(ForwardBackward, ExpectedOnsetsEqualEnumeration) {
  ChainParameters chain;
  chain.dwell = 3;
  chain.onset = 0.25;
  const int steps = 10;
  const LogEmissions emissions = random_emissions(steps, 5);
  double total = 0.0, onsets = 0.0, opportunities = 0.0;
  for (std::uint32_t code = 0; code < (1u << steps); ++code) {
    std::vector<bool> labels(steps);
    double emission = 0.0;
    for (int t = 0; t < steps; ++t) {
      labels[static_cast<std::size_t>(t)] = (code >> t) & 1u;
      emission += emissions(t, labels[static_cast<std::size_t>(t)] ? 1 : 0);
    }
    const double joint = label_probability(labels, chain) * std::exp(emission);
    if (joint == 0.0) continue;
    total += joint;
    int remaining = 0;
    for (const bool secondary : labels) {
      if (remaining > 0) {
        --remaining;
        continue;
      }
      opportunities += joint;
      if (secondary) {
        onsets += joint;
        remaining = chain.dwell - 1;
      }
    }
  }
  const ChainPosterior posterior = forward_backward(emissions, chain);
  EXPECT_TRUE(near(posterior.expected_onsets[0], onsets / total, 1e-12));
  EXPECT_TRUE(near(posterior.expected_opportunities[0], opportunities / total, 1e-12));
}

TEST(ForwardBackward, PeakedEmissionsDoNotUnderflow) {
  ChainParameters chain;
  chain.dwell = 4;
  chain.onset = 1e-6;
  LogEmissions emissions(200, 2);
  emissions.col(0).setConstant(-1.0);
  emissions.col(1).setConstant(-5000.0);  // exp() of this underflows
  emissions.block(50, 0, 4, 1).setConstant(-5000.0);
  emissions.block(50, 1, 4, 1).setConstant(-1.0);
  const ChainPosterior posterior = forward_backward(emissions, chain);
  ASSERT_TRUE(std::isfinite(posterior.log_likelihood));
  for (int t = 0; t < 200; ++t) {
    EXPECT_NEAR(posterior.secondary(t), t >= 50 && t < 54 ? 1.0 : 0.0, 1e-12) << t;
  }
}

TEST(ForwardBackward, RejectsBadParameters) {
  ChainParameters chain;
  chain.dwell = 0;
  EXPECT_THROW(forward_backward(random_emissions(3, 1), chain), std::invalid_argument);
  chain.dwell = 2;
  chain.onset = 1.5;
  EXPECT_THROW(forward_backward(random_emissions(3, 1), chain), std::invalid_argument);
  chain.onset = 0.1;
  LogEmissions bad = random_emissions(3, 1);
  bad(1, 1) = std::nan("");
  EXPECT_THROW(viterbi(bad, chain), std::invalid_argument);
}

}  // namespace
}  // namespace abcirl
