#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The LMDP weights (w_r, w_g) = beta (alpha, 1 - alpha) of docs/model.md 6: the value of boundary
/// state b is v_w(b) = w_r r_sigma(b) + w_g g(b).
using LmdpWeights = Eigen::Vector2d;

/// The most steps one likelihood fit accepts (fit_pooled_mles, fit_run, LikelihoodData). Its data
/// take about 8.6 KB a step while it runs (the scan's single-precision offsets, 2.9 KB, and the
/// polish's double ones, 5.8 KB; docs/performance.md), so this bounds a fit's memory near
/// 350 MB; longer runs are refused with an InputError naming the limit.
inline constexpr int kMaxFitSteps = 40000;

/// Throws InputError when `steps` exceeds kMaxFitSteps; `what` names the fit for the message.
void check_fit_steps(std::size_t steps, const char* what);

/// (w_r, w_g) for `alpha` and inverse temperature `beta` (docs/model.md 6).
inline LmdpWeights lmdp_weights(double alpha, double beta) {
  return LmdpWeights(beta * alpha, beta * (1.0 - alpha));
}

/// log pi(b_h | x) = -v_w(b_h) - logsumexp_b(-v_w(b)) for the 360 boundary states of one decision
/// (docs/model.md 6; row h - 1 is heading h), computed with log-sum-exp so nothing underflows.
/// `repulsive` is one column of BoundaryFields::repulsive, `attractive` its attractive field.
void lmdp_log_policy(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                     const Eigen::Ref<const Eigen::VectorXd>& attractive,
                     const LmdpWeights& weights, Eigen::VectorXd& log_policy);

/// The exponent -v_w(b) = -(w_r r + w_g g) of one boundary state (docs/model.md 6), with the
/// rounding every policy evaluation here uses.
inline double lmdp_exponent(double repulsive, double attractive, const LmdpWeights& weights) {
  return -(weights(0) * repulsive + weights(1) * attractive);
}

/// The normaliser of the policy at one decision, in the two parts lmdp_log_probability forms:
/// log pi(b_h | x) = (lmdp_exponent(h) - top) - log_sum.
struct LmdpNormaliser {
  double top = 0.0;      ///< the largest exponent
  double log_sum = 0.0;  ///< log sum_b exp(exponent(b) - top)
};

/// The normaliser of the policy at one decision.
LmdpNormaliser lmdp_normaliser(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                               const Eigen::Ref<const Eigen::VectorXd>& attractive,
                               const LmdpWeights& weights);

/// Adds `scale` pi(b_h | x) to accumulator[h - 1] (360 entries) and returns the normaliser,
/// for mixtures of policies held in linear form (a forecast, docs/model.md 5). Only the states
/// in blocks of 8 neighbours that hold one within 60 ln 2 of the largest exponent are added;
/// each state left out weighs less than 2^-60 of the most probable one.
LmdpNormaliser lmdp_add_policy(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                               const Eigen::Ref<const Eigen::VectorXd>& attractive,
                               const LmdpWeights& weights, double scale, double* accumulator);

/// log pi(b_h | x) of the single heading `heading` (1..360); cheaper than lmdp_log_policy.
double lmdp_log_probability(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                            const Eigen::Ref<const Eigen::VectorXd>& attractive,
                            const LmdpWeights& weights, int heading);

/// log pi(b_heading | x) from the values u(b) = alpha r(b) + (1 - alpha) g(b) at the 360 boundary
/// states (the RL choice's, rl_heading) and their least value `lowest`, at inverse temperature
/// `beta`: -beta (u(b_heading) - lowest) - log sum_b exp(-beta (u(b) - lowest)), the same
/// quantity as lmdp_log_probability() at lmdp_weights(alpha, beta), rounded differently (about
/// 1e-15 relative to beta u). Blocks of 8 states whose values lie more than 60 ln 2 / beta above
/// the least are skipped, as in the NLL.
double lmdp_log_probability_of_values(const double* values, double lowest, double beta,
                                      int heading);

/// The normaliser of lmdp_log_probability_of_values(): log sum_b exp(-beta (u(b) - lowest)) over
/// the states it keeps, the same bits as it forms.
double lmdp_log_sum_of_values(const double* values, double lowest, double beta);

/// lmdp_log_probability_of_values() from its normaliser `log_sum` (lmdp_log_sum_of_values() or
/// lmdp_add_policy_of_values() of the same values, lowest and beta): the same bits.
inline double lmdp_log_probability_of_values(const double* values, double lowest, double beta,
                                             int heading, double log_sum) {
  return -beta * (values[heading - 1] - lowest) - log_sum;
}

/// Adds `scale` pi(b_h | x) of the policy of lmdp_log_probability_of_values() to
/// accumulator[h - 1] over the states it keeps (the others weigh under 2^-60 of the most
/// probable one) and returns its normaliser (lmdp_log_sum_of_values()): one pass of
/// exponentials gives a forecast's mixture and the step's log likelihood (docs/model.md 5, 6).
double lmdp_add_policy_of_values(const double* values, double lowest, double beta, double scale,
                                 double* accumulator);

/// The NLL of a set of steps at one sigma, with its derivatives in (w_r, w_g).
struct NllEvaluation {
  double nll = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  ///< d NLL / d (w_r, w_g)
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();   ///< d^2 NLL / d (w_r, w_g)^2
};

/// The observed steps of one likelihood fit and their fields at the current sigma (docs/model.md
/// 6).
///
/// For every step t of the set and every boundary state b_h = x_t + 0.13 u(h), it keeps
/// r_sigma(b_h) - r_sigma(b_t) and g(b_h) - g(b_t), b_t being the observed heading's boundary
/// state (transition.heading; exact for integer headings). Stored as 360 x steps matrices (one
/// contiguous column per step, row h - 1 = heading h). With these offsets
///
///   NLL_t = v_w(b_t) + log sum_b exp(-v_w(b)) = log sum_b exp(-(v_w(b) - v_w(b_t))),
///
/// which is algebraically the NLL of docs/model.md 6 and numerically better: the observed state's
/// offset is exactly 0, and the covariances of the Hessian are formed from centred values.
/// The fields come from BoundaryFieldEvaluator (one pass per set_sigma), so every weight
/// evaluation at a sigma reuses them. The exponentials of the log-sum-exp use a vectorised
/// polynomial exp within 2 ulp of std::exp (numerics/fast_exp.h); states more than 708 below the
/// largest exponent are clamped there (weight 3e-308, invisible next to the sum, which is at
/// least 1). Not thread-safe for concurrent set_sigma; the const evaluations are.
class LikelihoodData {
 public:
  /// Steps `steps` (indices into trajectory.transitions; any order, repeats allowed) of
  /// `trajectory`, which must outlive this object. Throws InputError for an index outside the
  /// trajectory, a heading outside 1..360, or a trajectory without per-step obstacles. The
  /// attractive offsets are computed here; call set_sigma() before evaluating.
  LikelihoodData(const Trajectory& trajectory, std::span<const int> steps,
                 FieldEvaluation field_evaluation = FieldEvaluation::kFast,
                 double cutoff_exponent = kDefaultCutoffExponent);

  /// Evaluates r_sigma at every boundary state of every step (sigma > 0 and finite, else
  /// std::invalid_argument). Returns the Gaussian terms evaluated.
  long long set_sigma(double sigma);
  /// The same for the columns `columns` only (indices into steps()); the other columns keep
  /// the fields of the sigma they had. Several fits over subsets of one run share one data set
  /// this way: a sigma that all of them need is evaluated once for every step, and one fit's
  /// own sigmas only on its steps. Evaluations over `columns` are then at this sigma.
  long long set_sigma(double sigma, std::span<const int> columns);

  /// Sigma of the current repulsive offsets (NaN before the first set_sigma).
  double sigma() const { return sigma_; }
  /// Number of steps in the set.
  int size() const { return static_cast<int>(steps_.size()); }
  const std::vector<int>& steps() const { return steps_; }
  /// Observed heading (1..360) of each step of the set.
  const std::vector<int>& headings() const { return headings_; }

  /// 360 x steps: r_sigma(b_h) - r_sigma(b_t).
  const Eigen::MatrixXd& repulsive_offsets() const { return repulsive_; }
  /// 360 x steps: g(b_h) - g(b_t).
  const Eigen::MatrixXd& attractive_offsets() const { return attractive_; }

  /// NLL(sigma, w) = sum_t NLL_t at the current sigma (docs/model.md 6), with log-sum-exp. 0 for an
  /// empty set; n ln 360 at w = 0 (the uniform policy).
  double nll(const LmdpWeights& weights) const;
  /// NLL with its analytic gradient sum_t -E_pi[c_t] and Hessian sum_t Cov_pi[c_t] in
  /// (w_r, w_g), where c_t(b) = (r(b) - r(b_t), g(b) - g(b_t)); the Hessian is positive
  /// semi-definite (a multinomial-logit log-likelihood), so the NLL is convex in w.
  NllEvaluation evaluate(const LmdpWeights& weights) const;

  /// nll() and evaluate() over the columns `columns` (indices into steps()) only.
  double nll(const LmdpWeights& weights, std::span<const int> columns) const;
  NllEvaluation evaluate(const LmdpWeights& weights, std::span<const int> columns) const;
  /// Per-step terms over `columns`: NLL_t into `nll` and, when `gradient` is not null, the
  /// step's gradient d NLL_t / d (w_r, w_g) = -E_pi[c_t] into its columns (the scores of the
  /// robust standard errors). Both are resized to columns.size().
  void step_terms(const LmdpWeights& weights, std::span<const int> columns, Eigen::VectorXd& nll,
                  Eigen::Matrix2Xd* gradient) const;
  /// 0 .. size() - 1.
  std::vector<int> all_columns() const;

  /// The rounding level of nll() relative to |NLL| + steps: the weight solve stops there.
  static constexpr double kRelativeRounding = 1e-13;

 private:
  const Trajectory* trajectory_;
  std::vector<int> steps_;
  std::vector<int> headings_;
  FieldEvaluation field_evaluation_;
  double cutoff_exponent_;
  double sigma_;
  Eigen::MatrixXd repulsive_;
  Eigen::MatrixXd attractive_;
};

/// The feasible weights of docs/model.md 6: alpha in [alpha_min, alpha_max], beta in
/// [beta_min, beta_max], i.e. the quadrilateral {beta (alpha, 1 - alpha)} in (w_r, w_g), which
/// for the defaults is w_r, w_g >= 0 with w_r + w_g in [1e-2, 1e6].
struct WeightBounds {
  double alpha_min = 0.0;
  double alpha_max = 1.0;
  double beta_min = 1e-2;
  double beta_max = 1e6;
};

/// Stopping rules of fit_weights().
struct WeightSolverOptions {
  /// Converged when the Newton decrement (the decrease the quadratic model predicts over the
  /// feasible set) is at most this, in NLL units.
  double tolerance = 1e-7;
  int max_iterations = 200;
};

/// The weights that minimise the NLL at one sigma.
struct WeightFit {
  LmdpWeights weights = LmdpWeights::Zero();
  double alpha = 0.0;
  double beta = 0.0;
  double nll = 0.0;
  int iterations = 0;         ///< Newton iterations
  long long evaluations = 0;  ///< NLL evaluations (with or without derivatives)
};

/// Minimises the NLL at the data's current sigma over `bounds` (docs/model.md 6: convex for fixed
/// sigma). Projected Newton: each iteration minimises the quadratic model exactly over the
/// feasible quadrilateral (interior Newton point, else the best point of its edges), then
/// backtracks along that direction (Armijo), a step that would more than halve beta shortened
/// to halve it (far above the optimum the curvature is tiny and the full step overshoots);
/// quadratic convergence near the optimum, also when
/// it lies on a bound. `start` is projected onto the bounds. Throws NumericalError when the NLL
/// is not finite, the line search fails, or the tolerance is not met in max_iterations, and
/// std::invalid_argument for inconsistent bounds.
WeightFit fit_weights(const LikelihoodData& data, const WeightBounds& bounds,
                      const LmdpWeights& start, const WeightSolverOptions& options = {});
/// The same over the columns `columns` of `data` (indices into data.steps()).
WeightFit fit_weights(const LikelihoodData& data, std::span<const int> columns,
                      const WeightBounds& bounds, const LmdpWeights& start,
                      const WeightSolverOptions& options = {});

/// Columns of a LikelihoodData whose weights lie on one ray w = beta (alpha, 1 - alpha).
struct RayColumns {
  double alpha = 0.0;
  std::vector<int> columns;  ///< indices into LikelihoodData::steps()
};

/// The beta in [beta_min, beta_max] minimising sum_k NLL(beta (alpha_k, 1 - alpha_k)) over each
/// ray's columns at the data's current sigma: the inverse temperature of a policy whose sigma
/// and alpha are given (a plug-in of known parameters, docs/model.md 5). Each term is convex in
/// w and w is linear in beta, so the sum is convex in beta: Newton steps on its derivative
/// inside a bracket that shrinks at every step, a bisection in log beta where a step leaves
/// the bracket. Converged when a step moves beta by at most 1e-9 of it. `beta_min` for an
/// empty set.
double fit_beta_along_rays(const LikelihoodData& data, const std::vector<RayColumns>& rays,
                           double beta_min = 1e-2, double beta_max = 1e6);

/// `weights` moved into `bounds` (alpha and beta clamped); alpha = 1/2 when w = 0.
LmdpWeights project_weights(const LmdpWeights& weights, const WeightBounds& bounds);

}  // namespace abcirl
