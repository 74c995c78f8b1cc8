#pragma once

#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/controllers/study_grid.h>
#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl {

class FieldBank;

/// The default search interval of sigma (docs/model.md 6; the values: study_grid.h).
inline constexpr double kDefaultSigmaMin = kStudySigmaLow;
inline constexpr double kDefaultSigmaMax = kSigmaSearchHigh;

/// The profile sigmas of docs/model.md 6's defaults: the study grid's 14 sigmas 0.05..1.35
/// (study_grid_sigmas(), docs/model.md 4) and the upper search bound 1.5 (0.05 is also the
/// lower bound).
std::vector<double> default_profile_sigmas();

/// The profile sigmas that follow a prior whose grid has `grid_sigmas` (docs/model.md 6): its
/// distinct sigmas in ascending order, then the upper search bound kDefaultSigmaMax when it is
/// above them. For the study's grid: default_profile_sigmas().
std::vector<double> profile_sigmas_of_grid(std::vector<double> grid_sigmas);

/// The distinct sigmas of `grid_sigmas` in ascending order: the grid fit's sigmas
/// (LikelihoodOptions::grid_fit_sigmas) for a prior with that grid.
std::vector<double> grid_fit_sigmas_of_grid(std::vector<double> grid_sigmas);

/// How fit_pooled_mle() searches (docs/model.md 6). Every field is a documented default.
struct LikelihoodOptions {
  double sigma_min = kDefaultSigmaMin;  ///< search interval of sigma (docs/model.md 6)
  double sigma_max = kDefaultSigmaMax;
  WeightBounds weights;  ///< alpha in [0, 1], beta in [1e-2, 1e6] (docs/model.md 6)

  /// Sigmas of the global scan: the profile NLL(sigma) = min_w NLL(sigma, w) is evaluated at
  /// each of them on every step of the set (PooledFit::profile), so every fit carries the
  /// full-data profile against which its optimum is checked. Each local minimum of that grid
  /// profile is a candidate basin.
  std::vector<double> profile_sigmas = default_profile_sigmas();
  /// The scan also visits, between two neighbouring grid sigmas whose ratio exceeds this,
  /// geometrically spaced sigmas that bring every ratio of neighbours below it (0: none).
  /// The field's shape changes with sigma / distance, so a basin is about equally wide in
  /// log sigma: the study's 0.1-spaced grid resolves it at large sigma but can step over one
  /// at small sigma (0.05 -> 0.15 is a factor 3). The default adds 6 sigmas below 0.35.
  double max_scan_ratio = 1.3;
  /// The sigmas a grid fit (FitRequest::refine false) scans: the study grid's 14
  /// (docs/model.md 4), whose fields the ABC evidence already holds (FieldBank).
  std::vector<double> grid_fit_sigmas = study_grid_sigmas();
  /// The scan solves the weights at each of its sigmas to this Newton decrement (in nats), in
  /// single precision (ScanData), so each scanned profile value lies within about this of the
  /// exact one: ample to rank basins that are polished anyway, and it saves the last Newton
  /// step at every scanned sigma. The polish and the reported optimum are solved in double to
  /// weight_solver's tolerance.
  double scan_tolerance = 1e-3;
  /// At most this many basins (the lowest minima of the scan first) are polished; each polish
  /// stays between the scan neighbours of its minimum.
  int max_basins = 4;

  /// An optional NLopt derivative-free global algorithm ("GN_...") run on every step over
  /// [sigma_min, sigma_max] after the grid scan, with this budget of profile evaluations; its
  /// best sigma becomes one more basin. 0 (the default) skips it: the grid scan with a polish
  /// of every basin finds the optimum that a dense brute-force profile finds (tested), at a
  /// fraction of the cost.
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evaluations = 0;
  /// Seed of NLopt's generator (nlopt::srand), set before the global stage, for stochastic
  /// global algorithms; GN_DIRECT_L is deterministic.
  unsigned long global_seed = 1;
  /// Local polish of each basin: an NLopt derivative-free local algorithm ("LN_..."), its
  /// initial step, its absolute tolerance in sigma and its budget.
  std::string local_algorithm = "LN_BOBYQA";
  double local_initial_step = 0.01;
  double sigma_tolerance = 1e-4;
  int local_evaluations = 40;

  /// The convex solve in (w_r, w_g) at each sigma.
  WeightSolverOptions weight_solver;

  /// Standard errors: the step h of the profile's finite differences in sigma, relative to
  /// sigma (kept inside the search interval).
  double hessian_relative_step = 1e-3;
  /// The moving-block bootstrap of the scores (PooledFit::bootstrap_covariance): replicates
  /// and the seed of its std::mt19937_64 (the same for every fit, so results are reproducible).
  int bootstrap_replicates = 200;
  unsigned long bootstrap_seed = 1;

  /// Sigma counts as not identified when the profile NLL varies by less than this over the
  /// whole scan grid: half the 95% point of chi-square with 1 degree of freedom, so the 95%
  /// profile-likelihood interval of sigma is the whole search interval (the field barely
  /// enters, as when alpha is near 0).
  double identification_nats = 1.92;

  /// Field evaluation of BoundaryFieldEvaluator (fast by default) and its cutoff.
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
  double field_cutoff_exponent = kDefaultCutoffExponent;

  /// Throws InputError naming the first bad field (an unknown or unsuitable NLopt algorithm,
  /// empty or inverted bounds, a non-positive tolerance or budget).
  void validate() const;
};

/// The pooled maximum-likelihood fit of docs/model.md 6 over one set of steps.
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
  /// Robust (sandwich, Huber-White) standard errors: H^-1 (sum_t s_t s_t^T) H^-1 with H the
  /// observed information and s_t the score of step t. They stay honest when the model is
  /// misspecified (the APF demonstrator is not an LMDP), where the observed-information ones
  /// are too small. NaN exactly when the others are.
  double robust_se_sigma = 0.0;
  double robust_se_alpha = 0.0;
  double robust_se_log_beta = 0.0;
  Eigen::Matrix3d robust_covariance = Eigen::Matrix3d::Zero();
  /// Dependence-robust standard errors (long_run_covariance.h): the same sandwich with the
  /// Newey-West (Bartlett) long-run covariance of the per-step scores in time order, at the
  /// Andrews (1991) bandwidth hac_bandwidth (in steps), for the meat; and with the
  /// moving-block bootstrap of the scores (blocks of bootstrap_block steps, the bandwidth
  /// rounded up). The steps of a run are serially dependent (slowly moving obstacles, 10-step
  /// takeovers), which the independence sandwich ignores. NaN exactly when the others are.
  double hac_se_sigma = 0.0;
  double hac_se_alpha = 0.0;
  double hac_se_log_beta = 0.0;
  Eigen::Matrix3d hac_covariance = Eigen::Matrix3d::Zero();
  double hac_bandwidth = 0.0;
  double bootstrap_se_sigma = 0.0;
  double bootstrap_se_alpha = 0.0;
  double bootstrap_se_log_beta = 0.0;
  Eigen::Matrix3d bootstrap_covariance = Eigen::Matrix3d::Zero();
  int bootstrap_block = 0;
  /// The 95% profile-likelihood interval of sigma: the sigmas whose profile lies within
  /// identification_nats (1.92, the chi-square(1) cut) of the optimum, from the full-data
  /// profile the scan evaluated (its hull, for a bimodal profile), each end refined on exact
  /// evaluations; an end is the search bound when the profile stays within the cut up to it.
  /// Unlike the Wald intervals it exists on a bound and follows a flat or skewed profile. NaN
  /// for a grid fit or no steps.
  double profile_lower_sigma = std::numeric_limits<double>::quiet_NaN();
  double profile_upper_sigma = std::numeric_limits<double>::quiet_NaN();
  /// NLopt result of the winning basin's polish, e.g. "XTOL_REACHED", followed by the
  /// parameters at a limit in words, e.g. "XTOL_REACHED (sigma at its lower bound 0.05)".
  std::string status;
  std::string global_status;      ///< NLopt result of the global stage, or "skipped"
  std::string se_note;            ///< why the standard errors are n/a; empty when they are not
  std::string note;               ///< anything notable, in words (includes se_note)
  bool sigma_at_bound = false;    ///< within 2 sigma_tolerance of sigma_min or sigma_max
  bool alpha_at_bound = false;    ///< at alpha_min or alpha_max
  bool beta_at_bound = false;     ///< at beta_min or beta_max (beta_max: the argmax limit)
  bool sigma_identified = true;   ///< see LikelihoodOptions::identification_nats
  int profile_evaluations = 0;    ///< sigmas at which the weights were fitted
  long long nll_evaluations = 0;  ///< NLL evaluations, with or without derivatives
  long long field_terms = 0;      ///< Gaussian terms of the field evaluations
  /// (sigma, min_w NLL(sigma, w)) at LikelihoodOptions::profile_sigmas (a grid fit: those of
  /// them among grid_fit_sigmas), in that order, over every step of the set: the scan's single
  /// precision values solved to LikelihoodOptions::scan_tolerance, except near the optimum,
  /// where they are solved exactly (in double, to the weight solver's tolerance).
  std::vector<std::pair<double, double>> profile;
  /// nll minus the least value of the scan (the profile grid and the extra scan sigmas): <= 0
  /// when the optimum is at least as good as every scanned sigma (the certificate that no
  /// scanned basin was missed).
  double profile_gap = 0.0;
  int basins = 0;  ///< basins polished

  int n_steps = 0;
  /// The uniform policy's NLL, n ln 360, for comparison.
  double uniform_nll = 0.0;
};

/// One set of steps to fit with fit_pooled_mles(). `refine` false gives the best point of the
/// single-precision scan of LikelihoodOptions::grid_fit_sigmas only (no other sigmas, no polish,
/// no standard errors): a cheap fit where a rough beta is enough, as for the per-step posterior,
/// which lives on the grid.
struct FitRequest {
  std::vector<int> steps;
  bool refine = true;
};

/// Minimises NLL(sigma, alpha, beta) of docs/model.md 6 over the steps `steps` of `trajectory`
/// (indices into trajectory.transitions: all steps, one controller's, a window).
///
/// Search: for fixed sigma the NLL is convex in (w_r, w_g), solved by fit_weights(). The
/// profile over sigma is scanned in single precision on the scan sigmas (options.profile_sigmas
/// and the extra sigmas of max_scan_ratio) over every step (global stage);
/// each local minimum of the scanned profile (up to max_basins, lowest first) is polished by
/// the NLopt local algorithm between its grid neighbours, also on every step; the optimum is
/// the best sigma evaluated in double precision. Every scanned sigma whose single-precision
/// value comes within a margin of the optimum (1e-3 + 1e-5 nats a step) is solved exactly too.
/// A profile with several basins (noisy, weakly informative data) thus has each of them
/// confirmed on all the data, and PooledFit::profile_gap records that the optimum beats every
/// scanned sigma.
///
/// Standard errors: from the observed information (the Hessian of the NLL) in (sigma, w_r, w_g)
/// at the optimum, inverted blockwise in terms of smooth quantities: the analytic Hessian in w
/// at sigma*, and the curvature of the profile min_w NLL(sigma, w) and the slope of its path
/// w_hat(sigma), both by central differences of weight refits at sigma* +- h (h =
/// hessian_relative_step * sigma). The robust ones put the per-step scores (analytic in w,
/// central differences at sigma* +- h in sigma) between two such inverses. The covariances of
/// (sigma, w_r, w_g) are carried to (sigma, alpha, log beta) by the delta method (alpha =
/// w_r / (w_r + w_g), log beta = log(w_r + w_g)); se_alpha is on alpha itself. They are NaN,
/// with se_note saying why, when the optimum is on a bound of sigma (within 2
/// sigma_tolerance), alpha or beta, or the information is not positive definite.
///
/// An empty `steps` is not an error: the result has NaN estimates, status "no-steps" and a
/// note, because subsets such as "secondary" are legitimately empty in Experiment 1.
/// A fit that fails numerically (an NLopt failure code or exception, a failed weight solve, a
/// non-finite optimum) is no exception: the result has NaN estimates, status "failed" and the
/// reason in its note, so one set's failure loses no other result. A polish that NLopt stops
/// as roundoff-limited keeps the best point it found (status "ROUNDOFF_LIMITED"), which the note
/// compares with the scan. Throws InputError for bad options or step indices, and Interrupted
/// when SIGINT or SIGTERM arrives (polled at every profile evaluation).
PooledFit fit_pooled_mle(const Trajectory& trajectory, std::span<const int> steps,
                         const LikelihoodOptions& options = {});

/// fit_pooled_mle() of several sets of steps of one trajectory at once, one result per
/// request, each exactly as fit_pooled_mle() would fit it alone (the same optimum, to the
/// weight solver's tolerance). They share one field evaluation per scanned sigma for the
/// union of their steps, and each set's polish evaluates fields on its own steps only: the
/// subsets of a run (all, primary, secondary, the prefixes of a look-ahead-free beta) cost
/// little more than the largest of them.
/// `bank`, when given and holding every requested step, provides the scan's fields at its
/// sigmas (the ABC evidence's, docs/model.md 4), which are then not evaluated again; the
/// results are the same bits as without it.
std::vector<PooledFit> fit_pooled_mles(const Trajectory& trajectory,
                                       const std::vector<FitRequest>& requests,
                                       const LikelihoodOptions& options = {},
                                       const FieldBank* bank = nullptr);

/// A fit that was not made: every estimate, standard error and covariance NaN (se_note "standard
/// errors n/a: " + `se_reason`), no profile gap, sigma not identified, `status` as its status
/// and global status, and `note`. Used for an empty subset ("no-steps") and for subsets whose
/// fit nobody asked for.
PooledFit unfitted_fit(const std::string& status, const std::string& se_reason,
                       const std::string& note);

/// The sigmas of the global scan, ascending: options.profile_sigmas with both search bounds, and
/// the extra sigmas of LikelihoodOptions::max_scan_ratio.
std::vector<double> scan_sigmas(const LikelihoodOptions& options);

/// Indices 0 .. trajectory.size() - 1.
std::vector<int> all_steps(const Trajectory& trajectory);

/// Indices of the steps made by `role`.
std::vector<int> steps_of(const Trajectory& trajectory, ControllerRole role);

}  // namespace abcirl
