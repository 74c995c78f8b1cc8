#pragma once

#include <vector>

#include <Eigen/Core>

#include <abcirl/switching/chain.h>

namespace abcirl {

/// The hidden semi-Markov chain of the learned takeover rule (docs/switching.md). The chain
/// starts free. At a free decision t a takeover starts with probability `onset(t)` (the
/// hazard, which may depend on what the trajectory shows at t); the secondary then makes
/// d decisions with probability `dwell(d - 1)`, d = 1 .. dwell.size() (the cap), after which
/// the chain is free again and may re-engage at once. A takeover still running at the last
/// step is censored: it lasts at least as long as seen. The study's rule is the special case
/// of a dwell of exactly 10 and an onset that is 0 (or tiny) away from obstacles.
struct SemiMarkovPosterior {
  Eigen::VectorXd secondary;    ///< P(c_t = secondary | all steps)
  double log_likelihood = 0.0;  ///< log p(b_0 .. b_{T-1} | x, thetas, chain)
  Eigen::VectorXd free;         ///< P(decision t is free | all steps)
  Eigen::VectorXd onset;        ///< P(a takeover starts at t | all steps)
  /// [k - 1]: E[takeovers that ended after exactly k decisions] and E[takeovers that had
  /// made k decisions and went on]; a censored takeover counts in neither at its last step.
  Eigen::VectorXd ended;
  Eigen::VectorXd continued;
};

/// Forward-backward of the chain. The recursions run on probabilities rescaled at every step
/// (each step's emissions relative to their larger one, each forward row normalised), so
/// nothing underflows along the sequence; one step's likelihood ratio between the controllers
/// is floored at exp(-700), which changes nothing but keeps a chain that the emissions rule
/// out everywhere finite. Throws std::invalid_argument for a dwell that is empty, negative or
/// not summing to 1 (within 1e-9), an onset outside [0, 1] or of the wrong length, or
/// non-finite emissions.
SemiMarkovPosterior semi_markov_forward_backward(const LogEmissions& emissions,
                                                 const Eigen::VectorXd& onset,
                                                 const Eigen::VectorXd& dwell);

/// The most likely label sequence (true = secondary), in log space (exact). Ties go to the
/// primary, then to the takeover that ends sooner. Same errors as the forward-backward.
std::vector<bool> semi_markov_viterbi(const LogEmissions& emissions, const Eigen::VectorXd& onset,
                                      const Eigen::VectorXd& dwell);

/// The dwell's hazard: [k - 1] = P(the takeover ends after k decisions | it lasted k), 1 at the
/// cap and wherever no mass remains.
Eigen::VectorXd dwell_hazard(const Eigen::VectorXd& dwell);

}  // namespace abcirl
