#pragma once

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace abcirl {

/// How long the secondary controller stays in control once it takes over (docs/switching.md).
enum class DwellModel {
  /// The study's rule (docs/model.md 3): a takeover lasts exactly `dwell` decisions, after
  /// which the chain is free again and may re-engage at once. A semi-Markov chain, expanded
  /// into dwell + 1 states: free/primary, then secondary with 1..dwell decisions made.
  kEngaged,
  /// A plain two-state hidden Markov chain, for an unknown dwell: P(primary -> secondary) =
  /// onset, P(secondary -> primary) = release.
  kHmm,
};

/// "engaged" or "hmm"; InputError for anything else.
DwellModel parse_dwell_model(std::string_view name);
std::string_view to_string(DwellModel model);

/// The hidden chain over c_t in {primary, secondary}. Both models start free (as the study's
/// runs do): P(c_0 = secondary) = onset. The onset may depend on an observed per-step trigger
/// (docs/switching.md: an obstacle within the trigger distance): onset_near at triggered
/// steps, onset elsewhere.
struct ChainParameters {
  DwellModel model = DwellModel::kEngaged;
  int dwell = 10;            ///< kEngaged: decisions per takeover, >= 1
  double onset = 0.05;       ///< P(takeover) at a free decision (kEngaged) or P->S (kHmm)
  double onset_near = 0.05;  ///< the same at triggered steps (when triggers are given)
  double release = 0.1;      ///< kHmm only: P(secondary -> primary)
  int states() const { return model == DwellModel::kEngaged ? dwell + 1 : 2; }
};

/// Per-step trigger of the onset: empty (no trigger) or one flag a step (1 = triggered).
using Triggers = std::vector<unsigned char>;

/// Per-step log emissions: row t, column 0 = log p(b_t | x_t, theta_primary), column 1 the
/// secondary's.
using LogEmissions = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// What forward-backward learns about the labels and what EM needs for the chain's M-step.
struct ChainPosterior {
  Eigen::VectorXd secondary;    ///< P(c_t = secondary | all steps)
  double log_likelihood = 0.0;  ///< log p(b_0 .. b_{T-1} | x, thetas, chain)
  /// E[number of takeovers] (kHmm: of P -> S moves) at untriggered [0] and triggered [1]
  /// steps, and E[number of decisions at which one could start], likewise.
  std::array<double, 2> expected_onsets{};
  std::array<double, 2> expected_opportunities{};
  double expected_releases = 0.0;         ///< kHmm: E[number of S -> P moves]
  double expected_secondary_stays = 0.0;  ///< kHmm: E[number of S steps with a successor]
};

/// Forward-backward in log space (log-sum-exp throughout, so nothing underflows however
/// peaked the emissions). Throws std::invalid_argument for bad parameters (dwell < 1, a
/// probability outside [0, 1]) or non-finite emissions (a NaN, +inf).
ChainPosterior forward_backward(const LogEmissions& emissions, const ChainParameters& chain,
                                const Triggers& triggers = {});

/// The most likely label sequence (Viterbi, log space): true = secondary. Ties go to the
/// primary. Same errors as forward_backward.
std::vector<bool> viterbi(const LogEmissions& emissions, const ChainParameters& chain,
                          const Triggers& triggers = {});

/// The chain's M-step: onset, onset_near (with triggers) and release (kHmm) from the expected
/// counts, kept in [floor, 1 - floor] so that no transition becomes impossible. Without
/// triggers every step counts as untriggered and onset_near follows onset.
void update_chain(const ChainPosterior& posterior, ChainParameters& chain, double floor = 1e-9);

}  // namespace abcirl
