#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl {

/// The profile sigmas of SPEC.md 6's defaults: the ABC grid's 14 sigmas 0.05..1.35 (SPEC.md 4)
/// and the upper search bound 1.5 (0.05 is also the lower bound).
std::vector<double> default_profile_sigmas();

/// How fit_pooled_mle() searches (SPEC.md 6). Every field is a documented default.
struct LikelihoodOptions {
  double sigma_min = 0.05;  ///< search interval of sigma (SPEC.md 6)
  double sigma_max = 1.5;
  WeightBounds weights;  ///< alpha in [0, 1], beta in [1e-2, 1e6] (SPEC.md 6)

  /// Global search over sigma on the profile NLL(sigma) = min_w NLL(sigma, w): an NLopt
  /// derivative-free global algorithm ("GN_..."), given by its NLopt name, and its budget of
  /// profile evaluations. The profile grid below runs first (the default one covers
  /// [sigma_min, sigma_max] at 0.1 spacing), so the global stage refines a scan; 0 skips it.
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evaluations = 8;
  /// Seed of NLopt's generator (nlopt::srand), set before the global stage, for stochastic
  /// global algorithms; GN_DIRECT_L is deterministic.
  unsigned long global_seed = 1;
  /// Local polish from the best sigma so far: an NLopt derivative-free local algorithm
  /// ("LN_..."), its initial step, its absolute tolerance in sigma and its budget.
  std::string local_algorithm = "LN_BOBYQA";
  double local_initial_step = 0.02;
  double sigma_tolerance = 1e-4;
  int local_evaluations = 40;

  /// The convex solve in (w_r, w_g) at each sigma.
  WeightSolverOptions weight_solver;

  /// Sigmas at which the profile is reported (PooledFit::profile); empty for none.
  std::vector<double> profile_sigmas = default_profile_sigmas();

  /// The global stage (profile grid and global algorithm) runs on every k-th step of the set,
  /// k = max(1, n / scan_steps) (integer division), so on about scan_steps of them; the local
  /// polish and the standard errors always use every step. 0: the global stage uses every step.
  int scan_steps = 500;

  /// Standard errors: the step h of the profile's finite differences in sigma, relative to
  /// sigma (kept inside the search interval).
  double hessian_relative_step = 1e-3;

  /// Field evaluation of BoundaryFieldEvaluator (fast by default) and its cutoff.
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
  double field_cutoff_exponent = kDefaultCutoffExponent;

  /// Throws InputError naming the first bad field (an unknown or unsuitable NLopt algorithm,
  /// empty or inverted bounds, a non-positive tolerance or budget).
  void validate() const;
};

/// The pooled maximum-likelihood fit of SPEC.md 6 over one set of steps.
struct PooledFit {
  double sigma = 0.0;
  double alpha = 0.0;
  double beta = 0.0;
  double nll = 0.0;  ///< at the optimum
  /// Standard errors from the observed information (see fit_pooled_mle); NaN when n/a, with
  /// the reason in se_note.
  double se_sigma = 0.0;
  double se_alpha = 0.0;
  double se_log_beta = 0.0;
  /// Covariance of (sigma, alpha, log beta); NaN when n/a.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::string status;             ///< NLopt result of the local polish, e.g. "XTOL_REACHED"
  std::string global_status;      ///< NLopt result of the global stage, e.g. "MAXEVAL_REACHED"
  std::string se_note;            ///< why the standard errors are n/a; empty when they are not
  std::string note;               ///< anything notable, in words (includes se_note)
  int profile_evaluations = 0;    ///< sigmas at which the weights were fitted
  long long nll_evaluations = 0;  ///< NLL evaluations, with or without derivatives
  long long field_terms = 0;      ///< Gaussian terms of the field evaluations
  /// (sigma, min_w NLL(sigma, w)) at LikelihoodOptions::profile_sigmas, in that order, over the
  /// global stage's steps (every scan_stride-th step of the set).
  std::vector<std::pair<double, double>> profile;
  int scan_stride = 1;  ///< k of LikelihoodOptions::scan_steps

  int n_steps = 0;
  /// The uniform policy's NLL, n ln 360, for comparison.
  double uniform_nll = 0.0;
};

/// Minimises NLL(sigma, alpha, beta) of SPEC.md 6 over the steps `steps` of `trajectory`
/// (indices into trajectory.transitions: all steps, one controller's, a window).
///
/// Search: for fixed sigma the NLL is convex in (w_r, w_g), solved by fit_weights(); the
/// profile over sigma is scanned on options.profile_sigmas and refined globally by the NLopt
/// global algorithm, both on every k-th step (LikelihoodOptions::scan_steps), then polished
/// locally on every step from the best sigma of that scan. The optimum is the best point the
/// polish evaluated.
///
/// Standard errors: from the observed information (the Hessian of the NLL) in (sigma, w_r, w_g)
/// at the optimum, inverted blockwise in terms of smooth quantities: the analytic Hessian in w
/// at sigma*, and the curvature of the profile min_w NLL(sigma, w) and the slope of its path
/// w_hat(sigma), both by central differences of weight refits at sigma* +- h (h =
/// hessian_relative_step * sigma). The covariance of (sigma, w_r, w_g) is carried to
/// (sigma, alpha, log beta) by the delta method (alpha = w_r / (w_r + w_g), log beta =
/// log(w_r + w_g)); se_alpha is on alpha itself. They are NaN, with se_note saying why, when
/// the optimum is on a bound of sigma (within 2 sigma_tolerance), alpha or beta, or the
/// information is not positive definite.
///
/// An empty `steps` is not an error: the result has NaN estimates, status "no-steps" and a
/// note, because subsets such as "secondary" are legitimately empty in Experiment 1.
/// Throws InputError for bad options or step indices, NumericalError when an optimiser
/// fails (an NLopt failure code or exception, a failed weight solve, a non-finite optimum),
/// and Interrupted when SIGINT or SIGTERM arrives (polled at every profile evaluation).
PooledFit fit_pooled_mle(const Trajectory& trajectory, std::span<const int> steps,
                         const LikelihoodOptions& options = {});

/// Indices 0 .. trajectory.size() - 1.
std::vector<int> all_steps(const Trajectory& trajectory);

/// Indices of the steps made by `role`.
std::vector<int> steps_of(const Trajectory& trajectory, ControllerRole role);

}  // namespace abcirl
