#pragma once

#include <string_view>

#include <Eigen/Core>

namespace abcirl {

/// The learned takeover hazard (docs/switching.md): at a free decision whose nearest obstacle
/// is at distance d, a takeover starts with probability 1 / (1 + exp(-(intercept + slope d))).
struct LogisticHazard {
  double intercept = 0.0;
  double slope = 0.0;  ///< per unit of distance; negative: takeovers more likely near obstacles
  double probability(double distance) const;
};

/// The weighted logistic regression of the chain's M-step: maximises
/// sum_t onset_t log h(d_t) + (free_t - onset_t) log(1 - h(d_t)) over the hazard, from `start`
/// (Newton with step halving). |slope| is kept within `max_slope` (a hazard that is a step at
/// some distance has no finite maximiser). Returns `start` when no free decision is weighted.
LogisticHazard fit_logistic_hazard(const Eigen::VectorXd& distance, const Eigen::VectorXd& free,
                                   const Eigen::VectorXd& onset, LogisticHazard start,
                                   double max_slope = 40.0);

/// How the dwell of a learned takeover rule is modelled (docs/switching.md).
enum class DwellFamily {
  kNegativeBinomial,  ///< 1 + X, X negative binomial (size r, success probability p), truncated
  kNonparametric,     ///< any distribution on 1 .. cap
};

/// "negative-binomial" or "nonparametric"; InputError for anything else.
DwellFamily parse_dwell_family(std::string_view name);
std::string_view to_string(DwellFamily family);

/// The negative binomial dwell's parameters: X has P(X = x) = C(x + r - 1, x) p^r (1 - p)^x.
struct NegativeBinomial {
  double size = 2.0;
  double probability = 0.2;
};

/// P(d), d = 1 .. cap, of 1 + X truncated at the cap (renormalised), `cap` >= 1.
Eigen::VectorXd negative_binomial_dwell(const NegativeBinomial& parameters, int cap);

/// The dwell's M-step: the expected numbers of takeovers that ended after exactly k decisions
/// (`ended`) and that went on after k (`continued`), k = 1 .. cap, as the semi-Markov
/// forward-backward gives them. The objective is
/// sum_k ended_k log q_k + continued_k log(1 - q_k), q_k = P(d = k | d >= k).
/// Nonparametric: q_k = ended_k / (ended_k + continued_k), its maximiser (`previous` keeps the
/// lengths no takeover reached).
Eigen::VectorXd fit_nonparametric_dwell(const Eigen::VectorXd& ended,
                                        const Eigen::VectorXd& continued,
                                        const Eigen::VectorXd& previous);

/// Negative binomial: maximised over r in [0.05, 1000] and p in [1e-4, 1 - 1e-4] (NLopt's
/// BOBYQA in log r and logit p) from `start`.
NegativeBinomial fit_negative_binomial_dwell(const Eigen::VectorXd& ended,
                                             const Eigen::VectorXd& continued,
                                             const NegativeBinomial& start);

/// A dwell distribution summarised: its mean, standard deviation and the 10% and 90%
/// quantiles (the smallest d with P(D <= d) >= q).
struct DwellSummary {
  double mean = 0.0;
  double sd = 0.0;
  int q10 = 0;
  int q90 = 0;
};
DwellSummary summarize_dwell(const Eigen::VectorXd& dwell);

}  // namespace abcirl
