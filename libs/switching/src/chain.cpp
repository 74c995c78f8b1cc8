#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <abcirl/core/error.h>
#include <abcirl/switching/chain.h>

namespace abcirl {
namespace {

constexpr double kNegativeInfinity = -std::numeric_limits<double>::infinity();

double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == kNegativeInfinity) return a;
  return a + std::log1p(std::exp(b - a));
}

double log_or_minus_infinity(double p) { return p > 0.0 ? std::log(p) : kNegativeInfinity; }

void check(const LogEmissions& emissions, const ChainParameters& chain, const Triggers& triggers) {
  if (!triggers.empty() && static_cast<Eigen::Index>(triggers.size()) != emissions.rows()) {
    throw std::invalid_argument("switching chain: one trigger per step");
  }
  if (chain.model == DwellModel::kEngaged && chain.dwell < 1) {
    throw std::invalid_argument("switching chain: dwell " + std::to_string(chain.dwell) +
                                ": expected at least 1");
  }
  const auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!probability(chain.onset) || !probability(chain.onset_near) ||
      (chain.model == DwellModel::kHmm && !probability(chain.release))) {
    throw std::invalid_argument("switching chain: onset/release outside [0, 1]");
  }
  for (Eigen::Index t = 0; t < emissions.rows(); ++t) {
    for (int c = 0; c < 2; ++c) {
      const double e = emissions(t, c);
      if (std::isnan(e) || e == std::numeric_limits<double>::infinity()) {
        throw std::invalid_argument("switching chain: emission of step " + std::to_string(t) +
                                    " is not finite");
      }
    }
  }
}

// Log transition probabilities of the chain (engaged: from a free decision only); the onset
// into step t depends on its trigger.
struct LogTransitions {
  double onsets[2];  // free -> secondary (engaged), P -> S (hmm): untriggered, triggered
  double stays[2];   // free -> primary, P -> P
  double release;    // hmm: S -> P
  double persist;    // hmm: S -> S
  const Triggers* triggers;
  LogTransitions(const ChainParameters& chain, const Triggers& step_triggers)
      : onsets{log_or_minus_infinity(chain.onset), log_or_minus_infinity(chain.onset_near)},
        stays{log_or_minus_infinity(1.0 - chain.onset),
              log_or_minus_infinity(1.0 - chain.onset_near)},
        release(log_or_minus_infinity(chain.release)),
        persist(log_or_minus_infinity(1.0 - chain.release)),
        triggers(&step_triggers) {}
  int gate(Eigen::Index t) const {
    return triggers->empty() ? 0 : ((*triggers)[static_cast<std::size_t>(t)] != 0 ? 1 : 0);
  }
  double onset(Eigen::Index t) const { return onsets[gate(t)]; }
  double stay(Eigen::Index t) const { return stays[gate(t)]; }
};

// Engaged chain, states 0 = primary, k = secondary with k decisions made (1..dwell). The chain
// is free before step t when step t - 1 ended in state 0 or dwell (or t = 0): then state 0 has
// probability 1 - onset and state 1 probability onset; otherwise k -> k + 1 surely.
ChainPosterior engaged_forward_backward(const LogEmissions& e, const ChainParameters& chain,
                                        const Triggers& triggers) {
  const Eigen::Index steps = e.rows();
  const int dwell = chain.dwell;
  const int states = dwell + 1;
  const LogTransitions log_p(chain, triggers);
  Eigen::MatrixXd forward(steps, states);
  Eigen::MatrixXd backward(steps, states);
  Eigen::VectorXd free_forward(steps);   // log P(b_0..b_{t-1}, free before t)
  Eigen::VectorXd free_backward(steps);  // log P(b_t.. | free before t)
  for (Eigen::Index t = 0; t < steps; ++t) {
    const double free = t == 0 ? 0.0 : log_add(forward(t - 1, 0), forward(t - 1, dwell));
    free_forward(t) = free;
    forward(t, 0) = free + log_p.stay(t) + e(t, 0);
    forward(t, 1) = free + log_p.onset(t) + e(t, 1);
    for (int k = 2; k <= dwell; ++k) {
      forward(t, k) = t == 0 ? kNegativeInfinity : forward(t - 1, k - 1) + e(t, 1);
    }
  }
  ChainPosterior posterior;
  posterior.secondary = Eigen::VectorXd::Zero(steps);
  if (steps == 0) return posterior;
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    if (t == steps - 1) {
      backward.row(t).setZero();
    } else {
      backward(t, 0) = free_backward(t + 1);
      backward(t, dwell) = free_backward(t + 1);
      for (int k = 1; k < dwell; ++k) backward(t, k) = e(t + 1, 1) + backward(t + 1, k + 1);
    }
    free_backward(t) = log_add(log_p.stay(t) + e(t, 0) + backward(t, 0),
                               log_p.onset(t) + e(t, 1) + backward(t, 1));
  }
  const double total = free_backward(0);
  posterior.log_likelihood = total;
  for (Eigen::Index t = 0; t < steps; ++t) {
    double secondary = 0.0;
    for (int k = 1; k <= dwell; ++k) secondary += std::exp(forward(t, k) + backward(t, k) - total);
    posterior.secondary(t) = std::min(1.0, secondary);
    const auto gate = static_cast<std::size_t>(log_p.gate(t));
    posterior.expected_onsets[gate] += std::exp(forward(t, 1) + backward(t, 1) - total);
    posterior.expected_opportunities[gate] += std::exp(free_forward(t) + free_backward(t) - total);
  }
  return posterior;
}

// Two-state chain; before step 0 the chain is in the primary state.
ChainPosterior hmm_forward_backward(const LogEmissions& e, const ChainParameters& chain,
                                    const Triggers& triggers) {
  const Eigen::Index steps = e.rows();
  const LogTransitions log_p(chain, triggers);
  Eigen::MatrixX2d forward(steps, 2);
  Eigen::MatrixX2d backward(steps, 2);
  for (Eigen::Index t = 0; t < steps; ++t) {
    const double from_primary = t == 0 ? 0.0 : forward(t - 1, 0);
    const double from_secondary = t == 0 ? kNegativeInfinity : forward(t - 1, 1);
    forward(t, 0) = log_add(from_primary + log_p.stay(t), from_secondary + log_p.release) + e(t, 0);
    forward(t, 1) =
        log_add(from_primary + log_p.onset(t), from_secondary + log_p.persist) + e(t, 1);
  }
  ChainPosterior posterior;
  posterior.secondary = Eigen::VectorXd::Zero(steps);
  if (steps == 0) return posterior;
  backward.row(steps - 1).setZero();
  for (Eigen::Index t = steps - 2; t >= 0; --t) {
    const double next_primary = e(t + 1, 0) + backward(t + 1, 0);
    const double next_secondary = e(t + 1, 1) + backward(t + 1, 1);
    backward(t, 0) = log_add(log_p.stay(t + 1) + next_primary, log_p.onset(t + 1) + next_secondary);
    backward(t, 1) = log_add(log_p.release + next_primary, log_p.persist + next_secondary);
  }
  const double total = log_add(forward(steps - 1, 0), forward(steps - 1, 1));
  posterior.log_likelihood = total;
  // The move into step 0 comes from the primary state with probability 1.
  const auto first_gate = static_cast<std::size_t>(log_p.gate(0));
  posterior.expected_opportunities[first_gate] = 1.0;
  posterior.expected_onsets[first_gate] =
      std::exp(log_p.onset(0) + e(0, 1) + backward(0, 1) - total);
  for (Eigen::Index t = 0; t < steps; ++t) {
    posterior.secondary(t) = std::min(1.0, std::exp(forward(t, 1) + backward(t, 1) - total));
    if (t == 0) continue;
    const double primary_before = std::exp(forward(t - 1, 0) + backward(t - 1, 0) - total);
    const double secondary_before = std::exp(forward(t - 1, 1) + backward(t - 1, 1) - total);
    const auto gate = static_cast<std::size_t>(log_p.gate(t));
    posterior.expected_opportunities[gate] += primary_before;
    posterior.expected_secondary_stays += secondary_before;
    posterior.expected_onsets[gate] +=
        std::exp(forward(t - 1, 0) + log_p.onset(t) + e(t, 1) + backward(t, 1) - total);
    posterior.expected_releases +=
        std::exp(forward(t - 1, 1) + log_p.release + e(t, 0) + backward(t, 0) - total);
  }
  return posterior;
}

std::vector<bool> engaged_viterbi(const LogEmissions& e, const ChainParameters& chain,
                                  const Triggers& triggers) {
  const Eigen::Index steps = e.rows();
  const int dwell = chain.dwell;
  const LogTransitions log_p(chain, triggers);
  Eigen::MatrixXd best(steps, dwell + 1);
  // Which state the best path to a free decision at t came from: 0 or dwell (at t = 0: none).
  std::vector<int> free_from(static_cast<std::size_t>(steps), 0);
  for (Eigen::Index t = 0; t < steps; ++t) {
    double free = 0.0;
    if (t > 0) {
      const bool from_dwell = best(t - 1, dwell) > best(t - 1, 0);  // ties: the primary
      free = from_dwell ? best(t - 1, dwell) : best(t - 1, 0);
      free_from[static_cast<std::size_t>(t)] = from_dwell ? dwell : 0;
    }
    best(t, 0) = free + log_p.stay(t) + e(t, 0);
    best(t, 1) = free + log_p.onset(t) + e(t, 1);
    for (int k = 2; k <= dwell; ++k) {
      best(t, k) = t == 0 ? kNegativeInfinity : best(t - 1, k - 1) + e(t, 1);
    }
  }
  std::vector<bool> secondary(static_cast<std::size_t>(steps), false);
  if (steps == 0) return secondary;
  int state = 0;
  for (int k = 1; k <= dwell; ++k) {
    if (best(steps - 1, k) > best(steps - 1, state)) state = k;
  }
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    secondary[static_cast<std::size_t>(t)] = state > 0;
    if (t == 0) break;
    state = state <= 1 ? free_from[static_cast<std::size_t>(t)] : state - 1;
  }
  return secondary;
}

std::vector<bool> hmm_viterbi(const LogEmissions& e, const ChainParameters& chain,
                              const Triggers& triggers) {
  const Eigen::Index steps = e.rows();
  const LogTransitions log_p(chain, triggers);
  Eigen::MatrixX2d best(steps, 2);
  std::vector<std::array<int, 2>> from(static_cast<std::size_t>(steps), {0, 0});
  for (Eigen::Index t = 0; t < steps; ++t) {
    const double primary = t == 0 ? 0.0 : best(t - 1, 0);
    const double secondary = t == 0 ? kNegativeInfinity : best(t - 1, 1);
    const double to_primary[2] = {primary + log_p.stay(t), secondary + log_p.release};
    const double to_secondary[2] = {primary + log_p.onset(t), secondary + log_p.persist};
    auto& pointer = from[static_cast<std::size_t>(t)];
    pointer[0] = to_primary[1] > to_primary[0] ? 1 : 0;
    pointer[1] = to_secondary[1] > to_secondary[0] ? 1 : 0;
    best(t, 0) = to_primary[pointer[0]] + e(t, 0);
    best(t, 1) = to_secondary[pointer[1]] + e(t, 1);
  }
  std::vector<bool> labels(static_cast<std::size_t>(steps), false);
  if (steps == 0) return labels;
  int state = best(steps - 1, 1) > best(steps - 1, 0) ? 1 : 0;
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    labels[static_cast<std::size_t>(t)] = state == 1;
    state = from[static_cast<std::size_t>(t)][static_cast<std::size_t>(state)];
  }
  return labels;
}

}  // namespace

DwellModel parse_dwell_model(std::string_view name) {
  if (name == "engaged") return DwellModel::kEngaged;
  if (name == "hmm") return DwellModel::kHmm;
  throw InputError(describe_bad_value("switching", "dwell model", "'" + std::string(name) + "'",
                                      "engaged or hmm"));
}

std::string_view to_string(DwellModel model) {
  return model == DwellModel::kEngaged ? "engaged" : "hmm";
}

ChainPosterior forward_backward(const LogEmissions& emissions, const ChainParameters& chain,
                                const Triggers& triggers) {
  check(emissions, chain, triggers);
  return chain.model == DwellModel::kEngaged ? engaged_forward_backward(emissions, chain, triggers)
                                             : hmm_forward_backward(emissions, chain, triggers);
}

std::vector<bool> viterbi(const LogEmissions& emissions, const ChainParameters& chain,
                          const Triggers& triggers) {
  check(emissions, chain, triggers);
  return chain.model == DwellModel::kEngaged ? engaged_viterbi(emissions, chain, triggers)
                                             : hmm_viterbi(emissions, chain, triggers);
}

void update_chain(const ChainPosterior& posterior, ChainParameters& chain, double floor) {
  const auto ratio = [floor](double count, double total) {
    const double p = total > 0.0 ? count / total : floor;
    return std::clamp(p, floor, 1.0 - floor);
  };
  chain.onset = ratio(posterior.expected_onsets[0], posterior.expected_opportunities[0]);
  chain.onset_near = posterior.expected_opportunities[1] > 0.0
                         ? ratio(posterior.expected_onsets[1], posterior.expected_opportunities[1])
                         : chain.onset;
  if (chain.model == DwellModel::kHmm) {
    chain.release = ratio(posterior.expected_releases, posterior.expected_secondary_stays);
  }
}

}  // namespace abcirl
