#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/LU>
#include <nlopt.hpp>

#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/pooled_mle.h>

namespace abcirl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The NLopt algorithm named `name` when it is a derivative-free one of the `prefix` family
// ("GN_" global, "LN_" local) that needs no subsidiary optimiser; nullopt otherwise.
std::optional<nlopt::algorithm> derivative_free_algorithm(const std::string& name,
                                                          const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0 || name.find("MLSL") != std::string::npos ||
      name.find("AUGLAG") != std::string::npos) {
    return std::nullopt;
  }
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(name.c_str());
  if (static_cast<int>(algorithm) < 0 || algorithm >= NLOPT_NUM_ALGORITHMS) return std::nullopt;
  return static_cast<nlopt::algorithm>(algorithm);
}

std::string result_text(nlopt::result result) {
  const char* text = nlopt_result_to_string(static_cast<nlopt_result>(result));
  return text != nullptr ? text : "UNKNOWN(" + std::to_string(static_cast<int>(result)) + ")";
}

void append(std::string& note, const std::string& text) {
  note += (note.empty() ? "" : "; ") + text;
}

// The profile NLL(sigma) = min_w NLL(sigma, w), evaluated on demand, with the best point so
// far and the fields at its sigma kept for the standard errors.
class ProfileSearch {
 public:
  ProfileSearch(const Trajectory& trajectory, std::span<const int> steps,
                const LikelihoodOptions& options)
      : options_(options),
        current_(trajectory, steps, options.field_evaluation, options.field_cutoff_exponent),
        best_data_(current_) {}  // a copy: the attractive offsets are computed once

  // min_w NLL(sigma, w). A sigma outside [sigma_min, sigma_max] is reported but never becomes
  // the optimum.
  double evaluate(double sigma) {
    throw_if_interrupted();
    for (const auto& [evaluated_sigma, fit] : evaluated_) {
      if (evaluated_sigma == sigma) return fit.nll;
    }
    field_terms_ += current_.set_sigma(sigma);
    const WeightFit fit =
        fit_weights(current_, options_.weights, warm_start(sigma), options_.weight_solver);
    ++profile_evaluations_;
    nll_evaluations_ += fit.evaluations;
    evaluated_.emplace_back(sigma, fit);
    const bool inside = sigma >= options_.sigma_min && sigma <= options_.sigma_max;
    if (inside && (!best_ || fit.nll < best_->second.nll)) {
      best_.emplace(sigma, fit);
      std::swap(current_, best_data_);  // keep the fields at the best sigma
    }
    return fit.nll;
  }

  // The objective for NLopt. Exceptions cannot cross NLopt's C code intact, so the first one
  // is kept, NLopt is stopped, and run() rethrows it.
  double objective(const std::vector<double>& x, nlopt::opt& optimiser) {
    try {
      return evaluate(x[0]);
    } catch (...) {
      if (!pending_) pending_ = std::current_exception();
      optimiser.force_stop();
      return std::numeric_limits<double>::infinity();
    }
  }

  // Runs `optimiser` from `start`; returns its result. NumericalError for a failure code.
  nlopt::result run(nlopt::opt& optimiser, double start, const std::string& stage) {
    struct Context {
      ProfileSearch* search;
      nlopt::opt* optimiser;
    } context{this, &optimiser};
    optimiser.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          auto* c = static_cast<Context*>(data);
          return c->search->objective(x, *c->optimiser);
        },
        &context);
    std::vector<double> x{start};
    double value = 0.0;
    nlopt::result result = nlopt::FAILURE;
    try {
      result = optimiser.optimize(x, value);
    } catch (const std::exception& error) {
      if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
      throw NumericalError("pooled MLE, " + stage + " (" + optimiser.get_algorithm_name() +
                           "): NLopt failed: " + error.what());
    }
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
    if (result < 0) {
      throw NumericalError("pooled MLE, " + stage + ": NLopt returned " + result_text(result));
    }
    return result;
  }

  const std::pair<double, WeightFit>& best() const { return *best_; }
  bool has_best() const { return best_.has_value(); }
  const LikelihoodData& best_data() const { return best_data_; }
  /// Weights fitted elsewhere (at the scan's best sigma, on its steps), the warm start until
  /// this search has evaluated a sigma of its own.
  void set_warm_start(const LmdpWeights& weights) { fallback_start_ = weights; }
  LikelihoodData& scratch() { return current_; }
  int& profile_evaluations() { return profile_evaluations_; }
  long long& nll_evaluations() { return nll_evaluations_; }
  long long& field_terms() { return field_terms_; }

 private:
  // The weights fitted at the nearest sigma evaluated so far: the convex solve then needs only
  // a few Newton steps. Before the first evaluation, the set_warm_start() weights, else a fixed
  // point (alpha 1/2, beta 1).
  LmdpWeights warm_start(double sigma) const {
    LmdpWeights start = fallback_start_;
    double distance = std::numeric_limits<double>::infinity();
    for (const auto& [evaluated_sigma, fit] : evaluated_) {
      if (std::abs(evaluated_sigma - sigma) < distance) {
        distance = std::abs(evaluated_sigma - sigma);
        start = fit.weights;
      }
    }
    return start;
  }

  const LikelihoodOptions& options_;
  LikelihoodData current_;
  LikelihoodData best_data_;
  std::vector<std::pair<double, WeightFit>> evaluated_;
  std::optional<std::pair<double, WeightFit>> best_;
  std::exception_ptr pending_;
  LmdpWeights fallback_start_ = lmdp_weights(0.5, 1.0);
  int profile_evaluations_ = 0;
  long long nll_evaluations_ = 0;
  long long field_terms_ = 0;
};

// Standard errors of (sigma, alpha, log beta) at the optimum (see fit_pooled_mle).
//
// With I = [[a, b'], [b, D]] the observed information in (sigma, w) (D the analytic Hessian in
// w), its inverse is C_ss = 1 / P, C_ws = w' / P, C_ww = D^-1 + w' w'^T / P, where
// P = a - b' D^-1 b is the curvature of the profile min_w NLL(sigma, w) and w' = -D^-1 b the
// slope of the profile path w_hat(sigma) (envelope and implicit-function theorems). Both come
// from refitting the weights at sigma +- h. That is the same matrix as inverting I, but its
// ingredients stay smooth when beta is large: at fixed w the NLL is then nearly piecewise
// linear in sigma (the policy is almost an argmax), so finite differences of a and b at
// fixed w depend on h, while the profile and its path do not.
void standard_errors(ProfileSearch& search, const LikelihoodOptions& options, PooledFit& fit) {
  const double sigma = fit.sigma;
  const WeightFit& optimum = search.best().second;
  const LmdpWeights weights = optimum.weights;
  const WeightBounds& bounds = options.weights;
  const double bound_margin = 2.0 * options.sigma_tolerance;
  std::string reason;
  if (sigma - options.sigma_min <= bound_margin || options.sigma_max - sigma <= bound_margin) {
    reason = "sigma at its bound";
  } else if (fit.alpha <= bounds.alpha_min + 1e-9 || fit.alpha >= bounds.alpha_max - 1e-9) {
    reason = "alpha at its bound";
  } else if (fit.beta <= bounds.beta_min * (1.0 + 1e-9) ||
             fit.beta >= bounds.beta_max * (1.0 - 1e-9)) {
    reason = "beta at its bound";
  }
  if (reason.empty()) {
    // The step stays inside the search interval.
    const double step =
        std::min(options.hessian_relative_step * sigma,
                 0.5 * std::min(sigma - options.sigma_min, options.sigma_max - sigma));
    const NllEvaluation centre = search.best_data().evaluate(weights);
    ++search.nll_evaluations();
    LikelihoodData& scratch = search.scratch();
    WeightFit sides[2];
    for (int side = 0; side < 2; ++side) {
      search.field_terms() += scratch.set_sigma(side == 0 ? sigma + step : sigma - step);
      sides[side] = fit_weights(scratch, bounds, weights, options.weight_solver);
      search.nll_evaluations() += sides[side].evaluations;
      ++search.profile_evaluations();
    }
    const double curvature = (sides[0].nll - 2.0 * optimum.nll + sides[1].nll) / (step * step);
    const Eigen::Vector2d slope = (sides[0].weights - sides[1].weights) / (2.0 * step);
    const Eigen::Matrix2d& hessian = centre.hessian;
    const bool positive_definite = std::isfinite(curvature) && curvature > 0.0 &&
                                   slope.allFinite() && hessian.allFinite() &&
                                   hessian(0, 0) > 0.0 && hessian.determinant() > 0.0;
    if (!positive_definite) {
      reason = "observed information not positive definite";
    } else {
      Eigen::Matrix3d covariance_in_weights;
      covariance_in_weights(0, 0) = 1.0 / curvature;
      covariance_in_weights.block<2, 1>(1, 0) = slope / curvature;
      covariance_in_weights.block<1, 2>(0, 1) = slope.transpose() / curvature;
      covariance_in_weights.block<2, 2>(1, 1) =
          hessian.inverse() + slope * slope.transpose() / curvature;
      // Delta method from (sigma, w_r, w_g) to (sigma, alpha, log beta).
      const double beta = weights.sum();
      Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
      jacobian(0, 0) = 1.0;
      jacobian(1, 1) = weights(1) / (beta * beta);
      jacobian(1, 2) = -weights(0) / (beta * beta);
      jacobian(2, 1) = 1.0 / beta;
      jacobian(2, 2) = 1.0 / beta;
      fit.covariance = jacobian * covariance_in_weights * jacobian.transpose();
      const Eigen::Vector3d variance = fit.covariance.diagonal();
      if (!fit.covariance.allFinite() || (variance.array() <= 0.0).any()) {
        reason = "observed information not positive definite";
      } else {
        fit.se_sigma = std::sqrt(variance(0));
        fit.se_alpha = std::sqrt(variance(1));
        fit.se_log_beta = std::sqrt(variance(2));
      }
    }
  }
  if (!reason.empty()) {
    fit.se_sigma = fit.se_alpha = fit.se_log_beta = kNaN;
    fit.covariance.setConstant(kNaN);
    fit.se_note = "standard errors n/a: " + reason;
    append(fit.note, fit.se_note);
  }
}

}  // namespace

std::vector<double> default_profile_sigmas() {
  return {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35, 1.5};
}

void LikelihoodOptions::validate() const {
  const std::string where = "likelihood options";
  const auto bad = [&](const std::string& name, double value, const std::string& expected) {
    throw InputError(describe_bad_value(where, name, format_or_na(value), expected));
  };
  if (!(sigma_min > 0.0 && std::isfinite(sigma_min))) bad("sigma_min", sigma_min, "> 0");
  if (!(sigma_max > sigma_min && std::isfinite(sigma_max))) {
    bad("sigma_max", sigma_max, "finite and > sigma_min");
  }
  if (!(weights.alpha_min >= 0.0 && weights.alpha_min <= 1.0)) {
    bad("alpha_min", weights.alpha_min, "in [0, 1]");
  }
  if (!(weights.alpha_max >= weights.alpha_min && weights.alpha_max <= 1.0)) {
    bad("alpha_max", weights.alpha_max, "in [alpha_min, 1]");
  }
  if (!(weights.beta_min > 0.0)) bad("beta_min", weights.beta_min, "> 0");
  if (!(weights.beta_max >= weights.beta_min && std::isfinite(weights.beta_max))) {
    bad("beta_max", weights.beta_max, "finite and >= beta_min");
  }
  if (!derivative_free_algorithm(global_algorithm, "GN_")) {
    throw InputError(describe_bad_value(where, "global_algorithm", "'" + global_algorithm + "'",
                                        "an NLopt derivative-free global algorithm such as "
                                        "GN_DIRECT_L (no MLSL or AUGLAG)"));
  }
  if (!derivative_free_algorithm(local_algorithm, "LN_")) {
    throw InputError(describe_bad_value(where, "local_algorithm", "'" + local_algorithm + "'",
                                        "an NLopt derivative-free local algorithm such as "
                                        "LN_BOBYQA or LN_COBYLA (no AUGLAG)"));
  }
  if (global_evaluations < 0) bad("global_evaluations", global_evaluations, ">= 0");
  if (local_evaluations < 1) bad("local_evaluations", local_evaluations, ">= 1");
  if (!(local_initial_step > 0.0)) bad("local_initial_step", local_initial_step, "> 0");
  if (!(sigma_tolerance > 0.0)) bad("sigma_tolerance", sigma_tolerance, "> 0");
  if (!(weight_solver.tolerance > 0.0)) {
    bad("weight_solver.tolerance", weight_solver.tolerance, "> 0");
  }
  if (weight_solver.max_iterations < 1) {
    bad("weight_solver.max_iterations", weight_solver.max_iterations, ">= 1");
  }
  if (scan_steps < 0) bad("scan_steps", scan_steps, ">= 0");
  if (!(hessian_relative_step > 0.0 && hessian_relative_step <= 0.1)) {
    bad("hessian_relative_step", hessian_relative_step, "in (0, 0.1]");
  }
  if (!(field_cutoff_exponent > 0.0)) {
    bad("field_cutoff_exponent", field_cutoff_exponent, "> 0");
  }
  for (const double sigma : profile_sigmas) {
    if (!(sigma > 0.0 && std::isfinite(sigma))) bad("profile_sigmas", sigma, "> 0 and finite");
  }
}

PooledFit fit_pooled_mle(const Trajectory& trajectory, std::span<const int> steps,
                         const LikelihoodOptions& options) {
  options.validate();
  PooledFit fit;
  fit.n_steps = static_cast<int>(steps.size());
  fit.uniform_nll = static_cast<double>(steps.size()) * std::log(double{kHeadingCount});
  if (steps.empty()) {
    fit.sigma = fit.alpha = fit.beta = fit.nll = kNaN;
    fit.se_sigma = fit.se_alpha = fit.se_log_beta = kNaN;
    fit.covariance.setConstant(kNaN);
    fit.status = "no-steps";
    fit.global_status = "no-steps";
    fit.se_note = "standard errors n/a: no steps";
    fit.note = "no steps in the subset: nothing to fit";
    return fit;
  }
  // The global stage (steps 1 and 2) looks for the basin of the optimum, which every k-th step
  // shows as clearly as all of them: profile differences between grid sigmas are hundreds of
  // nats on a 2000-step run. It runs on those steps when the set is large, at a k-th of the
  // cost; the local polish and the standard errors use every step.
  const std::size_t stride =
      options.scan_steps > 0 ? std::max<std::size_t>(1, steps.size() / options.scan_steps) : 1;
  fit.scan_stride = static_cast<int>(stride);
  ProfileSearch search(trajectory, steps, options);
  std::optional<ProfileSearch> scan_search;
  if (stride > 1) {
    std::vector<int> scan_steps;
    for (std::size_t k = 0; k < steps.size(); k += stride) scan_steps.push_back(steps[k]);
    scan_search.emplace(trajectory, scan_steps, options);
  }
  ProfileSearch& scan = scan_search ? *scan_search : search;

  // 1. The profile on its grid: reported, and a coarse global scan. Evaluated from the largest
  // sigma down, where the fitted weights change least from one grid sigma to the next, so the
  // warm starts save Newton steps; reported in grid order.
  std::vector<double> descending = options.profile_sigmas;
  std::sort(descending.begin(), descending.end(), std::greater<>());
  for (const double sigma : descending) scan.evaluate(sigma);
  for (const double sigma : options.profile_sigmas) {
    fit.profile.emplace_back(sigma, scan.evaluate(sigma));  // each one evaluated above
  }
  const double middle = 0.5 * (options.sigma_min + options.sigma_max);
  const auto best_sigma = [&] { return scan.has_best() ? scan.best().first : middle; };

  // 2. Global refinement over [sigma_min, sigma_max].
  if (options.global_evaluations > 0) {
    nlopt::srand(options.global_seed);
    nlopt::opt global(*derivative_free_algorithm(options.global_algorithm, "GN_"), 1);
    global.set_lower_bounds(options.sigma_min);
    global.set_upper_bounds(options.sigma_max);
    global.set_maxeval(options.global_evaluations);
    global.set_xtol_abs(options.sigma_tolerance);
    fit.global_status = result_text(scan.run(global, best_sigma(), "global search"));
  } else {
    fit.global_status = "skipped";
  }
  // The polish starts from the scan's best sigma, with the weights fitted there.
  const double polish_start = best_sigma();
  if (scan_search && scan.has_best()) search.set_warm_start(scan.best().second.weights);

  // 3. Local polish from the best sigma so far.
  nlopt::opt local(*derivative_free_algorithm(options.local_algorithm, "LN_"), 1);
  local.set_lower_bounds(options.sigma_min);
  local.set_upper_bounds(options.sigma_max);
  local.set_maxeval(options.local_evaluations);
  local.set_xtol_abs(options.sigma_tolerance);
  local.set_initial_step(options.local_initial_step);
  const nlopt::result local_result = search.run(local, polish_start, "local polish");
  fit.status = result_text(local_result);
  if (local_result == nlopt::MAXEVAL_REACHED) {
    append(fit.note, "local polish stopped at its evaluation budget");
  }

  const auto& [sigma, weights] = search.best();
  fit.sigma = sigma;
  fit.alpha = weights.alpha;
  fit.beta = weights.beta;
  fit.nll = weights.nll;
  if (!std::isfinite(fit.sigma) || !std::isfinite(fit.alpha) || !std::isfinite(fit.beta) ||
      !std::isfinite(fit.nll)) {
    throw NumericalError("pooled MLE: non-finite optimum (sigma " + format_or_na(fit.sigma) +
                         ", alpha " + format_or_na(fit.alpha) + ", beta " + format_or_na(fit.beta) +
                         ", nll " + format_or_na(fit.nll) + ")");
  }

  // 4. Uncertainty at the optimum.
  standard_errors(search, options, fit);
  fit.profile_evaluations = search.profile_evaluations();
  fit.nll_evaluations = search.nll_evaluations();
  fit.field_terms = search.field_terms();
  if (scan_search) {
    fit.profile_evaluations += scan_search->profile_evaluations();
    fit.nll_evaluations += scan_search->nll_evaluations();
    fit.field_terms += scan_search->field_terms();
  }
  return fit;
}

std::vector<int> all_steps(const Trajectory& trajectory) {
  std::vector<int> steps(static_cast<std::size_t>(trajectory.size()));
  for (int k = 0; k < trajectory.size(); ++k) steps[static_cast<std::size_t>(k)] = k;
  return steps;
}

std::vector<int> steps_of(const Trajectory& trajectory, ControllerRole role) {
  std::vector<int> steps;
  for (int k = 0; k < trajectory.size(); ++k) {
    if (trajectory.transitions[static_cast<std::size_t>(k)].controller == role) {
      steps.push_back(k);
    }
  }
  return steps;
}

}  // namespace abcirl
