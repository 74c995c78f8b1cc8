#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <abcirl/switching/semi_markov.h>

namespace abcirl {
namespace {

constexpr double kNegativeInfinity = -std::numeric_limits<double>::infinity();
// One step's likelihood ratio between the controllers is floored at exp(-700): the rescaled
// recursions then never meet a step at which every state has probability 0.
constexpr double kLogRatioFloor = -700.0;

void check(const LogEmissions& emissions, const Eigen::VectorXd& onset,
           const Eigen::VectorXd& dwell) {
  if (onset.size() != emissions.rows()) {
    throw std::invalid_argument("semi-Markov chain: one onset probability per step");
  }
  for (Eigen::Index t = 0; t < onset.size(); ++t) {
    if (!(onset(t) >= 0.0 && onset(t) <= 1.0)) {
      throw std::invalid_argument("semi-Markov chain: onset of step " + std::to_string(t) +
                                  " outside [0, 1]");
    }
  }
  if (dwell.size() == 0 || !(dwell.minCoeff() >= 0.0) || std::abs(dwell.sum() - 1.0) > 1e-9) {
    throw std::invalid_argument("semi-Markov chain: the dwell must be probabilities summing to 1");
  }
  for (Eigen::Index t = 0; t < emissions.rows(); ++t) {
    for (int c = 0; c < 2; ++c) {
      const double e = emissions(t, c);
      if (std::isnan(e) || e == std::numeric_limits<double>::infinity()) {
        throw std::invalid_argument("semi-Markov chain: emission of step " + std::to_string(t) +
                                    " is not finite");
      }
    }
  }
}

double log_or_minus_infinity(double p) { return p > 0.0 ? std::log(p) : kNegativeInfinity; }

// Per-step emissions relative to the larger of the two: ratio(c, t) in [exp(-700), 1].
struct Ratios {
  Eigen::Matrix2Xd ratio;
  Eigen::VectorXd offset;  // log of what was divided out
};

Ratios emission_ratios(const LogEmissions& e) {
  Ratios r{Eigen::Matrix2Xd(2, e.rows()), Eigen::VectorXd(e.rows())};
  for (Eigen::Index t = 0; t < e.rows(); ++t) {
    const double top = std::max(e(t, 0), e(t, 1));
    r.offset(t) = top == kNegativeInfinity ? 0.0 : top;
    for (int c = 0; c < 2; ++c) {
      r.ratio(c, t) =
          top == kNegativeInfinity ? 1.0 : std::exp(std::max(e(t, c) - top, kLogRatioFloor));
    }
  }
  return r;
}

}  // namespace

Eigen::VectorXd dwell_hazard(const Eigen::VectorXd& dwell) {
  const Eigen::Index cap = dwell.size();
  Eigen::VectorXd hazard = Eigen::VectorXd::Ones(cap);
  double remaining = 0.0;  // P(d >= k), summed from the cap down for accuracy
  for (Eigen::Index k = cap - 1; k >= 0; --k) {
    remaining += dwell(k);
    if (k < cap - 1 && remaining > 0.0) hazard(k) = std::min(1.0, dwell(k) / remaining);
  }
  return hazard;
}

SemiMarkovPosterior semi_markov_forward_backward(const LogEmissions& emissions,
                                                 const Eigen::VectorXd& onset,
                                                 const Eigen::VectorXd& dwell) {
  check(emissions, onset, dwell);
  const Eigen::Index steps = emissions.rows();
  const Eigen::Index cap = dwell.size();
  // State 0: the primary decides; state k (1..cap): the secondary has made k decisions.
  // end(k): P(the takeover ends after k | it lasted k); go_on(k) = 1 - end(k).
  Eigen::VectorXd end = Eigen::VectorXd::Zero(cap + 1);
  end.tail(cap) = dwell_hazard(dwell);
  const Eigen::VectorXd go_on = Eigen::VectorXd::Ones(cap + 1) - end;
  const Ratios r = emission_ratios(emissions);
  // Normalised per step. The buffer is kept per thread: a fresh one a call (656 kB for a
  // 2000-step run and a cap of 40) costs more in page faults than the recursion itself.
  static thread_local Eigen::MatrixXd forward;
  forward.resize(cap + 1, steps);
  Eigen::VectorXd free_in(steps);  // P(free before t | b_0..b_{t-1})
  Eigen::VectorXd norm(steps);
  SemiMarkovPosterior posterior;
  posterior.log_likelihood = 0.0;
  const Eigen::Index inner = cap - 1;  // states 1 .. cap - 1, which may go on
  double free = 1.0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    free_in(t) = free;
    auto a = forward.col(t);
    a(0) = free * (1.0 - onset(t)) * r.ratio(0, t);
    a(1) = free * onset(t) * r.ratio(1, t);
    if (t == 0) {
      a.tail(inner).setZero();
    } else {
      a.tail(inner) = forward.col(t - 1).segment(1, inner).cwiseProduct(go_on.segment(1, inner)) *
                      r.ratio(1, t);
    }
    norm(t) = a.sum();
    a /= norm(t);
    posterior.log_likelihood += std::log(norm(t)) + r.offset(t);
    free = a(0) + a.tail(cap).dot(end.tail(cap));
  }
  // backward = p(b_{t+1}.. | state k at t) / prod_{s > t} norm(s), one column kept (that of
  // t + 1 in `later`); free_out likewise for "free before t", from t on. The posteriors are
  // read as the pass goes.
  Eigen::VectorXd backward(cap + 1), later(cap + 1);
  double free_out = 0.0;
  posterior.ended = Eigen::VectorXd::Zero(cap);
  posterior.continued = Eigen::VectorXd::Zero(cap);
  posterior.secondary.resize(steps);
  posterior.free.resize(steps);
  posterior.onset.resize(steps);
  Eigen::VectorXd going_on(inner);
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    const auto a = forward.col(t);
    if (t == steps - 1) {
      backward.setOnes();
    } else {
      const double next_free = free_out;
      const double carry = r.ratio(1, t + 1) / norm(t + 1);
      // going_on(k - 1) = go_on(k) p(b_{t+1}.. | state k + 1 at t + 1) / norm(t + 1).
      going_on = go_on.segment(1, inner).cwiseProduct(later.tail(inner)) * carry;
      backward(0) = next_free;
      backward.segment(1, inner) = end.segment(1, inner) * next_free + going_on;
      backward(cap) = next_free;
      posterior.ended += a.tail(cap).cwiseProduct(end.tail(cap)) * next_free;
      posterior.continued.head(inner) += a.segment(1, inner).cwiseProduct(going_on);
    }
    free_out =
        ((1.0 - onset(t)) * r.ratio(0, t) * backward(0) + onset(t) * r.ratio(1, t) * backward(1)) /
        norm(t);
    posterior.secondary(t) = std::clamp(a.tail(cap).dot(backward.tail(cap)), 0.0, 1.0);
    posterior.free(t) = std::clamp(free_in(t) * free_out, 0.0, 1.0);
    posterior.onset(t) = std::clamp(a(1) * backward(1), 0.0, 1.0);
    std::swap(backward, later);
  }
  return posterior;
}

std::vector<bool> semi_markov_viterbi(const LogEmissions& emissions, const Eigen::VectorXd& onset,
                                      const Eigen::VectorXd& dwell) {
  check(emissions, onset, dwell);
  const Eigen::Index steps = emissions.rows();
  const Eigen::Index cap = dwell.size();
  const Eigen::VectorXd hazard = dwell_hazard(dwell);
  Eigen::VectorXd log_end(cap + 1), log_go_on(cap + 1);
  for (Eigen::Index k = 1; k <= cap; ++k) {
    log_end(k) = log_or_minus_infinity(hazard(k - 1));
    log_go_on(k) = log_or_minus_infinity(1.0 - hazard(k - 1));
  }
  Eigen::MatrixXd best(cap + 1, steps);
  // The state at t - 1 from which the best path to a free decision at t came (0 or the
  // takeover's length).
  std::vector<Eigen::Index> free_from(static_cast<std::size_t>(steps), 0);
  double free = 0.0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    auto d = best.col(t);
    d(0) = free + log_or_minus_infinity(1.0 - onset(t)) + emissions(t, 0);
    d(1) = free + log_or_minus_infinity(onset(t)) + emissions(t, 1);
    for (Eigen::Index k = 2; k <= cap; ++k) {
      d(k) = t == 0 ? kNegativeInfinity : best(k - 1, t - 1) + log_go_on(k - 1) + emissions(t, 1);
    }
    if (t + 1 < steps) {
      free = d(0);
      Eigen::Index from = 0;
      for (Eigen::Index k = 1; k <= cap; ++k) {
        const double v = d(k) + log_end(k);
        if (v > free) {
          free = v;
          from = k;
        }
      }
      free_from[static_cast<std::size_t>(t + 1)] = from;
    }
  }
  std::vector<bool> secondary(static_cast<std::size_t>(steps), false);
  if (steps == 0) return secondary;
  Eigen::Index state = 0;
  for (Eigen::Index k = 1; k <= cap; ++k) {
    if (best(k, steps - 1) > best(state, steps - 1)) state = k;
  }
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    secondary[static_cast<std::size_t>(t)] = state > 0;
    if (t == 0) break;
    state = state <= 1 ? free_from[static_cast<std::size_t>(t)] : state - 1;
  }
  return secondary;
}

}  // namespace abcirl
