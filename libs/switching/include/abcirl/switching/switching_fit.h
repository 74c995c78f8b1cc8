#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/switching/chain.h>
#include <abcirl/switching/takeover_rule.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Which per-step emission model the switching fit ends with (docs/switching.md).
enum class SwitchingEmissions {
  kLmdp,    ///< log pi_theta(b_t | x_t) of docs/model.md 6 throughout EM
  kKernel,  ///< the exponential ABC kernel as a likelihood, p(b | theta) ∝ exp(-gamma d): the
            ///< default, more robust to the APF controllers not being LMDPs (docs/switching.md)
};

/// A takeover rule the switching fit can choose (docs/switching.md, "The models").
enum class TakeoverModel {
  /// The rule given: `dwell_model`, `dwell` and `trigger_distance` below (the study's rule,
  /// docs/model.md 3, by default); only its onset probability is fitted.
  kFixed,
  /// Learned: a semi-Markov chain with a negative binomial dwell capped at `dwell_cap` and a
  /// takeover hazard logistic in the distance to the nearest obstacle, all fitted by EM.
  kNegativeBinomial,
  /// Learned likewise, with a free (nonparametric) dwell distribution on 1 .. `dwell_cap`.
  kNonparametric,
};

/// "fixed", "negative-binomial" or "nonparametric"; InputError for anything else.
TakeoverModel parse_takeover_model(std::string_view name);
std::string_view to_string(TakeoverModel model);

/// How fit_switching() works; every field is a documented default (docs/switching.md).
struct SwitchingFitOptions {
  /// The takeover rules fitted; the fit keeps the one of lowest BIC (SwitchingResult::rules
  /// holds them all). Every learned rule starts from the fixed rule's fit, which is always
  /// computed.
  std::vector<TakeoverModel> models = {TakeoverModel::kFixed, TakeoverModel::kNegativeBinomial};
  /// The learned rules' longest takeover, in decisions (4 times the study's 10).
  int dwell_cap = 40;
  /// The learned rules' two controllers lie at least this many grid steps apart in alpha or
  /// in sigma: two controllers on neighbouring cells are within the grid's resolution, and a
  /// learned hazard would split one controller between them where the grid fits it
  /// differently near and far from obstacles (docs/switching.md). Nearer secondaries are left
  /// to the fixed rule.
  int learned_separation = 2;
  DwellModel dwell_model = DwellModel::kEngaged;
  int dwell = 10;  ///< decisions per takeover (the study's rule, docs/model.md 3)
  /// When not empty (kEngaged): the dwell is fitted, the candidate with the highest
  /// likelihood of the kernel stage (one more parameter in the BIC); SwitchingResult::chain
  /// holds it. Each candidate costs one kernel stage.
  std::vector<int> dwell_candidates;
  /// The takeover's observed trigger: an obstacle within this distance of x_t at decision
  /// time (docs/model.md 3: 1). The onset probability is fitted separately at triggered and
  /// other steps, so a wrong distance costs fit, not correctness; 0 disables the trigger (the
  /// onset is then the same at every step).
  double trigger_distance = 1.0;
  /// With a trigger: the onset probability at untriggered steps, fixed (the study's rule has
  /// none there; a small value keeps a takeover elsewhere possible at a cost of -log of it),
  /// or fitted when negative. Far from obstacles two controllers that differ only in their
  /// repulsion choose alike, so without this the chain, not the data, decides who is in
  /// control there (docs/switching.md).
  double untriggered_onset = 1e-6;
  SwitchingEmissions emissions = SwitchingEmissions::kKernel;
  /// With kernel emissions: turn the kernel stage's responsibilities into continuous
  /// (alpha, beta) per controller by one LMDP M-step at its sigma (docs/model.md 6).
  bool refine_thetas = true;
  /// The secondary shares the primary's sigma (the study's secondary does) or has its own.
  bool tie_sigma = true;
  /// Both controllers share one temperature: the LMDP's beta (and the kernel stage's gamma).
  /// Without it EM can split steps into "matched exactly" (a controller with beta -> infinity)
  /// and "the rest" instead of into controllers (docs/switching.md).
  bool tie_temperature = true;
  /// Starts of the kernel stage: the share of worst-explained steps seeded as secondary.
  std::vector<double> seed_shares = {0.1, 0.25};
  int kernel_iterations = 60;  ///< EM iterations of the kernel stage, at most
  int lmdp_iterations = 2;     ///< EM iterations of the LMDP stage, at most
  double tolerance = 1e-4;     ///< stop when the log-likelihood gains less than this
  /// The same for the learned rules' EM, whose dwell and hazard converge slowly; a gain of
  /// 1e-2 nats changes no label.
  double learned_tolerance = 1e-2;
  /// The exponential kernel's gamma is fitted per controller on this grid (1/distance units).
  std::vector<double> kernel_gammas = {10, 20, 50, 100, 200, 500, 1000, 2000, 5000};
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
  /// InputError naming the bad field.
  void validate() const;
};

/// One controller's fitted parameters.
struct ControllerFit {
  double sigma = 0.0;
  double alpha = 0.0;
  double beta = 0.0;   ///< LMDP inverse temperature (NaN for kernel emissions)
  int cell = -1;       ///< kernel stage: the grid cell
  double gamma = 0.0;  ///< kernel stage: the kernel's fitted gamma
};

/// One takeover rule as fitted (with the kernel stage's emissions).
struct RuleFit {
  TakeoverModel model = TakeoverModel::kFixed;
  ControllerFit primary;  ///< the kernel stage's cell and gamma (alpha and beta unrefined)
  ControllerFit secondary;
  double log_likelihood = 0.0;
  int parameters = 0;
  double bic = 0.0;
  Eigen::VectorXd p_secondary;         ///< P(c_t = secondary | trajectory)
  std::vector<bool> segmentation;      ///< Viterbi labels
  ChainParameters chain;               ///< kFixed: the chain fitted
  LogisticHazard hazard;               ///< learned rules: the hazard
  NegativeBinomial negative_binomial;  ///< kNegativeBinomial: its parameters
  Eigen::VectorXd dwell;  ///< P(dwell = d), d = 1.. (kFixed with kEngaged: all at `dwell`)
};

/// The result of one unlabelled switching fit.
struct SwitchingResult {
  /// Every rule fitted, in the order of SwitchingFitOptions::models; `rule` is the chosen one.
  std::vector<RuleFit> rules;
  std::size_t rule = 0;
  const RuleFit& chosen() const { return rules[rule]; }
  ControllerFit primary;
  ControllerFit secondary;
  ControllerFit single;  ///< the one-controller fit of the same emissions (baseline)
  ChainParameters chain;
  Eigen::VectorXd p_secondary;      ///< P(c_t = secondary | trajectory)
  std::vector<bool> segmentation;   ///< Viterbi labels, true = secondary
  Eigen::VectorXd single_surprise;  ///< -log p(b_t) under the single fit (naive score)
  double log_likelihood = 0.0;      ///< two controllers, final emissions
  double single_log_likelihood = 0.0;
  int parameters = 0;  ///< free parameters of the two-controller model
  int single_parameters = 0;
  double bic = 0.0;  ///< -2 LL + k ln T, two controllers
  double single_bic = 0.0;
  int kernel_iterations = 0;
  int lmdp_iterations = 0;
  int lmdp_evaluations = 0;   ///< weighted NLL passes (one controller's steps each)
  long long field_terms = 0;  ///< Gaussian terms of the LMDP stage's field evaluation
  /// True when BIC prefers two controllers.
  bool prefers_two() const { return bic < single_bic; }
};

/// What the switching fit keeps of each step's shared ABC evidence: the distances d_ti of every
/// support cell (docs/model.md 4). Observes steps in order; costs one row copy a step.
class SwitchingEvidence {
 public:
  /// Before the first step. `support` is the prior's (cells with sigma and alpha).
  void begin(const Trajectory& trajectory, const std::vector<FieldParameters>& support);
  /// Step `evidence.index`, in order (std::invalid_argument otherwise).
  void observe(const StepEvidence& evidence);

  const Trajectory& trajectory() const { return *trajectory_; }
  const std::vector<FieldParameters>& support() const { return *support_; }
  /// steps x cells.
  const Eigen::MatrixXd& distances() const { return distances_; }
  int observed() const { return observed_; }

 private:
  const Trajectory* trajectory_ = nullptr;
  const std::vector<FieldParameters>* support_ = nullptr;
  Eigen::MatrixXd distances_;
  int observed_ = 0;
};

/// Fits two controllers and the switches between them without labels (docs/switching.md):
/// EM on the kernel emissions over the grid (several seeded starts, the best kept), then, for
/// LMDP emissions, EM with a weighted convex solve per controller at the kernel stage's
/// sigma. Never reads Transition::controller. Throws std::invalid_argument when not every
/// step was observed.
SwitchingResult fit_switching(const SwitchingEvidence& evidence,
                              const SwitchingFitOptions& options);

}  // namespace abcirl
