#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/switching/switching_fit.h>

// The kernel stage of the switching fit (docs/switching.md, "The fit"): private to
// libs/switching.
namespace abcirl::switching_detail {

/// One controller of the kernel stage: a grid cell and a kernel gamma.
struct KernelChoice {
  int cell = 0;
  int gamma = 0;  ///< index into SwitchingFitOptions::kernel_gammas
};

/// The exponential kernel as an emission on the grid: -gamma d_ti - log Z(gamma) for a
/// (cell, gamma) pair per controller; its M-step is an argmax of responsibility-weighted
/// column sums of the stored distances.
class KernelStage {
 public:
  KernelStage(const SwitchingEvidence& evidence, const SwitchingFitOptions& options);

  /// The best (cell, gamma) of one controller given its step weights.
  KernelChoice single(const Eigen::VectorXd& weights) const;
  /// The M-step of both controllers (secondary weights `secondary`, primary 1 - secondary),
  /// with the ties of sigma and gamma the options ask for.
  std::pair<KernelChoice, KernelChoice> pair(const Eigen::VectorXd& secondary) const;
  /// The same M-step restricted to pairs of cells at least
  /// SwitchingFitOptions::learned_separation grid steps apart in alpha or in sigma (the
  /// learned rules' M-step; docs/switching.md). The unrestricted pair when the grid has none.
  std::pair<KernelChoice, KernelChoice> separated_pair(const Eigen::VectorXd& secondary) const;
  /// Whether two cells are at least learned_separation grid steps apart.
  bool separated(int a, int b) const;
  /// Per-step log emissions of one choice.
  void emissions(const KernelChoice& choice, Eigen::Ref<Eigen::VectorXd> out) const;
  double gamma(const KernelChoice& choice) const;

 private:
  void cell_values(const Eigen::VectorXd& weights, Eigen::VectorXd& value,
                   std::vector<int>& gamma) const;

  const Eigen::MatrixXd& distances_;
  const SwitchingFitOptions& options_;
  std::vector<double> log_normaliser_;
  std::vector<double> sigmas_;
  std::vector<int> cell_sigma_;
  std::vector<int> sigma_rank_, alpha_rank_;  // each cell's place among the grid's values
};

/// What one EM run of the kernel stage ends with, whatever the takeover rule.
struct KernelRun {
  KernelChoice primary, secondary;
  /// The fixed rule's chain (TakeoverModel::kFixed).
  ChainParameters chain;
  /// The learned rule's hazard and dwell (semi-Markov models).
  LogisticHazard hazard;
  NegativeBinomial negative_binomial;
  Eigen::VectorXd dwell;
  Eigen::VectorXd secondary_probability;  ///< P(c_t = secondary)
  double log_likelihood = -1e300;
  int iterations = 0;
};

/// The fixed rule's EM (the chain of options.dwell_model) from the secondary responsibilities
/// `secondary`, or from given cells (`start`: the first E-step uses them).
KernelRun fixed_rule_em(const KernelStage& stage, const SwitchingFitOptions& options,
                        const Triggers& triggers, Eigen::VectorXd secondary,
                        const std::pair<KernelChoice, KernelChoice>* start = nullptr);

/// The fixed rule's M-step of the chain: update_chain, the untriggered onset kept where the
/// options fix it.
void fixed_rule_m_step(const SwitchingFitOptions& options, const Triggers& triggers,
                       const ChainPosterior& posterior, ChainParameters& chain);

/// The learned rule's EM (semi-Markov chain, logistic hazard in `distance`, the dwell family
/// of `model`) from `start`'s cells, hazard and dwell, at most `max_iterations`; a run it
/// returned continues where it stopped.
KernelRun learned_rule_em(const KernelStage& stage, const SwitchingFitOptions& options,
                          TakeoverModel model, const Eigen::VectorXd& distance,
                          const KernelRun& start, int max_iterations);

/// The share `share` of steps with the lowest emission under the single fit, smoothed over
/// `dwell` steps: those most likely made by another controller.
Eigen::VectorXd seed_secondary(const Eigen::VectorXd& single_emission, double share, int dwell);

}  // namespace abcirl::switching_detail
