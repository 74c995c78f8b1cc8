#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/LU>
#include <nlopt.hpp>

#include <abcirl/controllers/study_grid.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/long_run_covariance.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/scan_data.h>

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

// One point of a profile: the weights solved at sigma, to `tolerance` (Newton decrement), on
// the double-precision data (`exact`) or on the scan's single-precision data.
struct ProfilePoint {
  double sigma;
  WeightFit fit;
  double tolerance;
  bool exact;
};

// The profile NLL(sigma) = min_w NLL(sigma, w) of one set of steps (`columns` of the shared data
// sets), evaluated on demand and remembered, with the best exact point inside the search
// interval. The scan records its single-precision points (record_scan); evaluate() solves on the
// double-precision LikelihoodData attached after the scan.
class ProfileSearch {
 public:
  ProfileSearch(std::vector<int> columns, const LikelihoodOptions& options)
      : options_(options), columns_(std::move(columns)) {}

  void attach(LikelihoodData& data) { data_ = &data; }

  // A point of the single-precision scan. It serves as a warm start and as the profile's value
  // there until evaluate() solves it exactly.
  void record_scan(double sigma, const WeightFit& fit, double tolerance) {
    ++profile_evaluations_;
    nll_evaluations_ += fit.evaluations;
    evaluated_.push_back({sigma, fit, tolerance, false});
    const bool inside = sigma >= options_.sigma_min && sigma <= options_.sigma_max;
    if (inside && (!scan_best_ || fit.nll < scan_best_->fit.nll)) {
      scan_best_ = evaluated_.back();
    }
  }

  // min_w NLL(sigma, w) on the double-precision data, its fields evaluated at sigma on the
  // columns. A sigma outside [sigma_min, sigma_max] is reported but never becomes the optimum.
  // The weights are solved to WeightSolverOptions::tolerance; a sigma solved before by the
  // scan, or to a looser tolerance, is solved again from its weights.
  double evaluate(double sigma) {
    throw_if_interrupted();
    const double wanted = options_.weight_solver.tolerance;
    ProfilePoint* known = find(sigma);
    if (known && known->exact && known->tolerance <= wanted) return known->fit.nll;
    field_terms_ += data_->set_sigma(sigma, columns_);
    const LmdpWeights start = known ? known->fit.weights : warm_start(sigma);
    const WeightFit fit =
        fit_weights(*data_, columns_, options_.weights, start, options_.weight_solver);
    ++profile_evaluations_;
    nll_evaluations_ += fit.evaluations;
    if (known) {
      *known = {sigma, fit, wanted, true};
    } else {
      evaluated_.push_back({sigma, fit, wanted, true});
    }
    const bool inside = sigma >= options_.sigma_min && sigma <= options_.sigma_max;
    if (inside && (!best_ || fit.nll < best_->fit.nll)) {
      best_ = ProfilePoint{sigma, fit, wanted, true};
    }
    return fit.nll;
  }

  // The scan's weights at `sigma`, from the two nearest points solved before (see warm_start).
  LmdpWeights start_at(double sigma) const { return warm_start(sigma); }

  // The profile value at a sigma evaluated before, at whatever tolerance it was solved to.
  double known_value(double sigma) {
    if (const ProfilePoint* point = find(sigma)) return point->fit.nll;
    throw std::logic_error("ProfileSearch::known_value: sigma not evaluated");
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
    } catch (const nlopt::roundoff_limited&) {
      // The objective's rounding stopped the search; NLopt still returns the best point it
      // found, which refine() checks against the scan before it keeps it.
      if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
      result = nlopt::ROUNDOFF_LIMITED;
    } catch (const std::exception& error) {
      if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
      throw NumericalError("pooled MLE, " + stage + " (" + optimiser.get_algorithm_name() +
                           "): NLopt failed: " + error.what());
    }
    last_point_ = x[0];
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
    if (result < 0 && result != nlopt::ROUNDOFF_LIMITED) {
      throw NumericalError("pooled MLE, " + stage + ": NLopt returned " + result_text(result));
    }
    return result;
  }

  const ProfilePoint& best() const { return *best_; }
  bool has_best() const { return best_.has_value(); }
  // The point the last run() returned.
  double last_point() const { return last_point_; }
  // The best point of the scan inside the search interval (single precision).
  const std::optional<ProfilePoint>& scan_best() const { return scan_best_; }
  // Every point evaluated so far.
  const std::vector<ProfilePoint>& points() const { return evaluated_; }
  // The points of the scan not yet solved exactly.
  std::vector<ProfilePoint> scan_points() const {
    std::vector<ProfilePoint> points;
    for (const ProfilePoint& point : evaluated_) {
      if (!point.exact) points.push_back(point);
    }
    return points;
  }
  LikelihoodData& data() { return *data_; }
  const std::vector<int>& columns() const { return columns_; }
  int& profile_evaluations() { return profile_evaluations_; }
  long long& nll_evaluations() { return nll_evaluations_; }
  long long& field_terms() { return field_terms_; }

 private:
  // The point evaluated at sigma, or nullptr.
  ProfilePoint* find(double sigma) {
    for (ProfilePoint& point : evaluated_) {
      if (point.sigma == sigma) return &point;
    }
    return nullptr;
  }

  // The weights fitted at the nearest sigma evaluated so far, moved along the line through the
  // two nearest (the profile path w_hat(sigma) is smooth): the convex solve then needs only a
  // few Newton steps. The nearest weights themselves when that line leaves the bounds (a
  // projected start can be far off). Before the first evaluation a fixed point
  // (alpha 1/2, beta 1), whatever other sets are fitted alongside, so that a set's fit does
  // not depend on its company. A quadratic through the three nearest
  // overshoots where beta grows fast and cost more Newton steps on the study's runs.
  LmdpWeights warm_start(double sigma) const {
    const ProfilePoint* nearest = nullptr;
    const ProfilePoint* second = nullptr;
    for (const ProfilePoint& point : evaluated_) {
      const double distance = std::abs(point.sigma - sigma);
      if (!nearest || distance < std::abs(nearest->sigma - sigma)) {
        second = nearest;
        nearest = &point;
      } else if (!second || distance < std::abs(second->sigma - sigma)) {
        second = &point;
      }
    }
    if (!nearest) return lmdp_weights(0.5, 1.0);
    if (!second) return nearest->fit.weights;
    const double t = (sigma - nearest->sigma) / (nearest->sigma - second->sigma);
    const LmdpWeights moved =
        nearest->fit.weights + t * (nearest->fit.weights - second->fit.weights);
    const double beta = moved.sum();
    const bool inside = moved.allFinite() && (moved.array() >= 0.0).all() &&
                        beta >= options_.weights.beta_min && beta <= options_.weights.beta_max;
    return inside ? moved : nearest->fit.weights;
  }

  const LikelihoodOptions& options_;
  LikelihoodData* data_ = nullptr;
  std::vector<int> columns_;
  std::vector<ProfilePoint> evaluated_;
  std::optional<ProfilePoint> best_;
  std::optional<ProfilePoint> scan_best_;
  std::exception_ptr pending_;
  double last_point_ = 0.0;
  int profile_evaluations_ = 0;
  long long nll_evaluations_ = 0;
  long long field_terms_ = 0;
};

// The local minima of a profile scanned on ascending sigmas (a point no higher than its
// neighbours; plateaus give their first point), lowest first, at most `count` of them, each
// with the bracket between its grid neighbours.
struct Basin {
  double start;
  double lower;
  double upper;
};

std::vector<Basin> grid_basins(const std::vector<std::pair<double, double>>& ascending, int count) {
  std::vector<std::pair<double, Basin>> minima;
  const std::size_t n = ascending.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double value = ascending[k].second;
    const bool left_ok = k == 0 || value < ascending[k - 1].second;
    const bool right_ok = k + 1 == n || value <= ascending[k + 1].second;
    if (left_ok && right_ok) {
      const std::size_t left = k == 0 ? 0 : k - 1;
      const std::size_t right = k + 1 == n ? k : k + 1;
      // The polish starts at the vertex of the parabola through the minimum and its two
      // neighbours (inside their bracket), which is already close to the basin's optimum.
      double start = ascending[k].first;
      if (left < k && k < right) {
        const double a = ascending[left].first, b = ascending[k].first, c = ascending[right].first;
        const double fa = ascending[left].second, fb = value, fc = ascending[right].second;
        const double numerator = (b - a) * (b - a) * (fb - fc) - (b - c) * (b - c) * (fb - fa);
        const double denominator = (b - a) * (fb - fc) - (b - c) * (fb - fa);
        if (denominator != 0.0 && std::isfinite(numerator / denominator)) {
          start = std::clamp(b - 0.5 * numerator / denominator, a, c);
        }
      }
      minima.push_back({value, {start, ascending[left].first, ascending[right].first}});
    }
  }
  std::stable_sort(minima.begin(), minima.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Basin> basins;
  for (const auto& [value, basin] : minima) {
    if (static_cast<int>(basins.size()) >= count) break;
    basins.push_back(basin);
  }
  return basins;
}

// Moves the covariance of (sigma, w_r, w_g) to (sigma, alpha, log beta) (delta method).
Eigen::Matrix3d to_natural_parameters(const Eigen::Matrix3d& covariance,
                                      const LmdpWeights& weights) {
  const double beta = weights.sum();
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
  jacobian(0, 0) = 1.0;
  jacobian(1, 1) = weights(1) / (beta * beta);
  jacobian(1, 2) = -weights(0) / (beta * beta);
  jacobian(2, 1) = 1.0 / beta;
  jacobian(2, 2) = 1.0 / beta;
  return jacobian * covariance * jacobian.transpose();
}

bool usable(const Eigen::Matrix3d& covariance) {
  return covariance.allFinite() && (covariance.diagonal().array() > 0.0).all();
}

// Every standard error and covariance of `fit` NaN, with `reason` in its se_note.
void set_no_standard_errors(const std::string& reason, PooledFit& fit) {
  fit.se_sigma = fit.se_alpha = fit.se_log_beta = kNaN;
  fit.robust_se_sigma = fit.robust_se_alpha = fit.robust_se_log_beta = kNaN;
  fit.hac_se_sigma = fit.hac_se_alpha = fit.hac_se_log_beta = kNaN;
  fit.bootstrap_se_sigma = fit.bootstrap_se_alpha = fit.bootstrap_se_log_beta = kNaN;
  fit.covariance.setConstant(kNaN);
  fit.robust_covariance.setConstant(kNaN);
  fit.hac_covariance.setConstant(kNaN);
  fit.bootstrap_covariance.setConstant(kNaN);
  fit.se_note = "standard errors n/a: " + reason;
}

// The covariances whose meat allows for serial dependence of the scores (time order of the
// set's steps): Newey-West with Andrews' bandwidth, and the moving-block bootstrap of the scores
// with blocks of that bandwidth (rounded up), both between two inverse informations.
void dependence_robust_covariances(const Eigen::Matrix3Xd& scores,
                                   const Eigen::Matrix3d& inverse_information,
                                   const LmdpWeights& weights, const LikelihoodOptions& options,
                                   PooledFit& fit) {
  const Eigen::MatrixXd dynamic_scores = scores;
  fit.hac_bandwidth = bartlett_bandwidth(dynamic_scores);
  fit.bootstrap_block = std::max(1, static_cast<int>(std::ceil(fit.hac_bandwidth)));
  const Eigen::Matrix3d hac = newey_west_covariance(dynamic_scores, fit.hac_bandwidth);
  const Eigen::Matrix3d bootstrap = block_bootstrap_covariance(
      dynamic_scores, fit.bootstrap_block, options.bootstrap_replicates, options.bootstrap_seed);
  fit.hac_covariance =
      to_natural_parameters(inverse_information * hac * inverse_information, weights);
  fit.bootstrap_covariance =
      to_natural_parameters(inverse_information * bootstrap * inverse_information, weights);
}

// Every kind's standard errors, the square roots of its covariance's diagonal.
void set_standard_errors(PooledFit& fit) {
  const auto set = [](const Eigen::Matrix3d& covariance, double& sigma, double& alpha,
                      double& log_beta) {
    sigma = std::sqrt(covariance(0, 0));
    alpha = std::sqrt(covariance(1, 1));
    log_beta = std::sqrt(covariance(2, 2));
  };
  set(fit.covariance, fit.se_sigma, fit.se_alpha, fit.se_log_beta);
  set(fit.robust_covariance, fit.robust_se_sigma, fit.robust_se_alpha, fit.robust_se_log_beta);
  set(fit.hac_covariance, fit.hac_se_sigma, fit.hac_se_alpha, fit.hac_se_log_beta);
  set(fit.bootstrap_covariance, fit.bootstrap_se_sigma, fit.bootstrap_se_alpha,
      fit.bootstrap_se_log_beta);
}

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
//
// The robust covariance is C M C with M = sum_t s_t s_t^T, s_t the gradient of step t's NLL in
// (sigma, w) at the optimum: in w analytic (-E_pi[c_t]), in sigma the central difference of
// NLL_t at fixed w between the same sigma +- h (a first derivative, which is far less sensitive
// to h than the second derivatives above).
void standard_errors(ProfileSearch& search, const LikelihoodOptions& options, PooledFit& fit) {
  const double sigma = fit.sigma;
  const WeightFit& optimum = search.best().fit;
  const LmdpWeights weights = optimum.weights;
  const WeightBounds& bounds = options.weights;
  std::string reason;
  if (fit.sigma_at_bound) {
    reason = "sigma at its bound";
  } else if (fit.alpha_at_bound) {
    reason = "alpha at its bound";
  } else if (fit.beta_at_bound) {
    reason = "beta at its bound";
  }
  if (reason.empty()) {
    // The step stays inside the search interval.
    const double step =
        std::min(options.hessian_relative_step * sigma,
                 0.5 * std::min(sigma - options.sigma_min, options.sigma_max - sigma));
    LikelihoodData& data = search.data();
    const std::vector<int>& columns = search.columns();
    const auto count = static_cast<Eigen::Index>(columns.size());
    search.field_terms() += data.set_sigma(sigma, columns);
    const NllEvaluation centre = data.evaluate(weights, columns);
    Eigen::VectorXd step_nll;
    Eigen::Matrix2Xd step_gradient;
    data.step_terms(weights, columns, step_nll, &step_gradient);
    search.nll_evaluations() += 2;
    WeightFit sides[2];
    Eigen::VectorXd side_nll[2];
    for (int side = 0; side < 2; ++side) {
      search.field_terms() += data.set_sigma(side == 0 ? sigma + step : sigma - step, columns);
      sides[side] = fit_weights(data, columns, bounds, weights, options.weight_solver);
      data.step_terms(weights, columns, side_nll[side], nullptr);
      search.nll_evaluations() += sides[side].evaluations + 1;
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
      Eigen::Matrix3d inverse_information;
      inverse_information(0, 0) = 1.0 / curvature;
      inverse_information.block<2, 1>(1, 0) = slope / curvature;
      inverse_information.block<1, 2>(0, 1) = slope.transpose() / curvature;
      inverse_information.block<2, 2>(1, 1) =
          hessian.inverse() + slope * slope.transpose() / curvature;
      Eigen::Matrix3Xd scores(3, count);
      scores.row(0) = ((side_nll[0] - side_nll[1]) / (2.0 * step)).transpose();
      scores.bottomRows<2>() = step_gradient;
      const Eigen::Matrix3d meat = scores * scores.transpose();
      fit.covariance = to_natural_parameters(inverse_information, weights);
      fit.robust_covariance =
          to_natural_parameters(inverse_information * meat * inverse_information, weights);
      dependence_robust_covariances(scores, inverse_information, weights, options, fit);
      if (!usable(fit.covariance) || !usable(fit.robust_covariance) ||
          !usable(fit.hac_covariance) || !usable(fit.bootstrap_covariance)) {
        reason = "observed information not positive definite";
      } else {
        set_standard_errors(fit);
      }
    }
  }
  if (!reason.empty()) {
    set_no_standard_errors(reason, fit);
    append(fit.note, fit.se_note);
  }
}

PooledFit empty_fit() {
  return unfitted_fit("no-steps", "no steps", "no steps in the subset: nothing to fit");
}

// Names the parameters at a limit in `fit.status` and `fit.note`, and flags sigma as not
// identified when the scanned profile is flat (LikelihoodOptions::identification_nats).
void describe_limits(const LikelihoodOptions& options,
                     const std::vector<std::pair<double, double>>& scan, PooledFit& fit) {
  const WeightBounds& bounds = options.weights;
  const double margin = 2.0 * options.sigma_tolerance;
  std::vector<std::string> limits;
  if (fit.sigma - options.sigma_min <= margin) {
    fit.sigma_at_bound = true;
    limits.push_back("sigma at its lower bound " + format_significant(options.sigma_min, 6));
  } else if (options.sigma_max - fit.sigma <= margin) {
    fit.sigma_at_bound = true;
    limits.push_back("sigma at its upper bound " + format_significant(options.sigma_max, 6));
  }
  if (fit.alpha <= bounds.alpha_min + 1e-9) {
    fit.alpha_at_bound = true;
    limits.push_back("alpha at its lower bound " + format_significant(bounds.alpha_min, 6));
  } else if (fit.alpha >= bounds.alpha_max - 1e-9) {
    fit.alpha_at_bound = true;
    limits.push_back("alpha at its upper bound " + format_significant(bounds.alpha_max, 6));
  }
  if (fit.beta <= bounds.beta_min * (1.0 + 1e-9)) {
    fit.beta_at_bound = true;
    limits.push_back("beta at its lower bound " + format_significant(bounds.beta_min, 6) +
                     " (a nearly uniform policy)");
  } else if (fit.beta >= bounds.beta_max * (1.0 - 1e-9)) {
    fit.beta_at_bound = true;
    limits.push_back("beta at its upper bound " + format_significant(bounds.beta_max, 6) +
                     " (the deterministic limit: every observed heading is the argmin)");
  }
  std::string words;
  for (const std::string& limit : limits) words += (words.empty() ? "" : "; ") + limit;
  if (!words.empty()) {
    fit.status += " (" + words + ")";
    append(fit.note, words);
  }
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  for (const auto& [sigma, value] : scan) {
    lowest = std::min(lowest, value);
    highest = std::max(highest, value);
  }
  if (scan.size() >= 2 && highest - lowest < options.identification_nats) {
    fit.sigma_identified = false;
    append(fit.note, "sigma not identified: the profile NLL varies by " +
                         format_significant(highest - lowest, 3) + " nats over the scan (< " +
                         format_significant(options.identification_nats, 3) + ")");
  }
}

// A polish that stopped roundoff-limited: its point is kept (the optimum is the best point
// evaluated) when it is no worse than the scan's best in the basin's bracket, and the note says
// which of the two the fit keeps.
void check_roundoff_point(ProfileSearch& search, const std::vector<std::pair<double, double>>& scan,
                          double lower, double upper, PooledFit& fit) {
  double scanned = std::numeric_limits<double>::infinity();
  for (const auto& [sigma, value] : scan) {
    if (sigma >= lower && sigma <= upper) scanned = std::min(scanned, value);
  }
  const double point = search.last_point();
  const double value = search.evaluate(point);  // NLopt's point: known, so no new solve
  const std::string where =
      "a local polish stopped roundoff-limited (NLopt) at sigma " + format_significant(point, 6);
  append(fit.note, value <= scanned ? where + ", no worse than the scan there: its point kept"
                                    : where + ", above the scan's best there: that one kept");
}

// Polishes the scanned basins of one set and fills its result (see fit_pooled_mle).
void refine(ProfileSearch& search, const LikelihoodOptions& options,
            const std::vector<std::pair<double, double>>& scan, PooledFit& fit) {
  std::vector<Basin> basins = grid_basins(scan, options.max_basins);
  if (basins.empty()) {
    const double middle = 0.5 * (options.sigma_min + options.sigma_max);
    basins.push_back({middle, options.sigma_min, options.sigma_max});
  }
  // Optional global stage: its best sigma is polished like a basin of its own.
  if (options.global_evaluations > 0) {
    nlopt::srand(options.global_seed);
    nlopt::opt global(*derivative_free_algorithm(options.global_algorithm, "GN_"), 1);
    global.set_lower_bounds(options.sigma_min);
    global.set_upper_bounds(options.sigma_max);
    global.set_maxeval(options.global_evaluations);
    global.set_xtol_abs(options.sigma_tolerance);
    fit.global_status = result_text(search.run(global, basins.front().start, "global search"));
    const double found = search.best().sigma;
    basins.push_back({found, std::max(options.sigma_min, found - 0.1),
                      std::min(options.sigma_max, found + 0.1)});
  } else {
    fit.global_status = "skipped";
  }
  std::string winning_status = "no-polish";
  double winning_nll = std::numeric_limits<double>::infinity();
  for (const Basin& basin : basins) {
    const double lower = std::max(options.sigma_min, basin.lower);
    const double upper = std::min(options.sigma_max, basin.upper);
    const double start = std::clamp(basin.start, lower, upper);
    nlopt::result result = nlopt::XTOL_REACHED;
    if (upper - lower > options.sigma_tolerance) {
      nlopt::opt local(*derivative_free_algorithm(options.local_algorithm, "LN_"), 1);
      local.set_lower_bounds(lower);
      local.set_upper_bounds(upper);
      local.set_maxeval(options.local_evaluations);
      local.set_xtol_abs(options.sigma_tolerance);
      local.set_initial_step(std::min(options.local_initial_step, 0.5 * (upper - lower)));
      result = search.run(local, start, "local polish");
      if (result == nlopt::ROUNDOFF_LIMITED) check_roundoff_point(search, scan, lower, upper, fit);
    } else {
      search.evaluate(start);
    }
    ++fit.basins;
    if (search.best().fit.nll < winning_nll) {
      winning_nll = search.best().fit.nll;
      winning_status = result_text(result);
      if (result == nlopt::MAXEVAL_REACHED) {
        append(fit.note, "local polish stopped at its evaluation budget");
      }
    }
  }
  fit.status = winning_status;
}

// The global scan: the profile of every set on its scan sigmas, on every step, in single
// precision (ScanData), one field evaluation per sigma for all of them (none where the bank
// holds the sigma), each solved to the scan tolerance. From the largest sigma down, where the
// fitted weights change least from one sigma to the next, so the warm starts save Newton steps.
// Returns the Gaussian terms evaluated.
template <typename Scanned>
long long scan_profiles(const Trajectory& trajectory, const std::vector<int>& union_steps,
                        const FieldBank* bank, const LikelihoodOptions& options,
                        const std::vector<double>& ascending,
                        const std::vector<FitRequest>& requests, const Scanned& scanned,
                        std::vector<std::optional<ProfileSearch>>& searches,
                        std::vector<std::string>& failures) {
  ScanData data(trajectory, union_steps, bank, options.field_evaluation,
                options.field_cutoff_exponent);
  WeightSolverOptions solver = options.weight_solver;
  solver.tolerance = options.scan_tolerance;
  long long terms = 0;
  for (auto sigma = ascending.rbegin(); sigma != ascending.rend(); ++sigma) {
    throw_if_interrupted();
    bool needed = false;
    const auto active = [&](std::size_t r) {
      return searches[r] && failures[r].empty() && scanned(r, *sigma);
    };
    for (std::size_t r = 0; r < requests.size(); ++r) needed |= active(r);
    if (!needed) continue;
    terms += data.set_sigma(*sigma);
    for (std::size_t r = 0; r < requests.size(); ++r) {
      if (!active(r)) continue;
      ProfileSearch& search = *searches[r];
      try {
        search.record_scan(
            *sigma,
            fit_weights(data, search.columns(), options.weights, search.start_at(*sigma), solver),
            solver.tolerance);
      } catch (const NumericalError& error) {
        failures[r] = error.what();
      }
    }
  }
  return terms;
}

// The scan's values are single precision, within a few 1e-4 nats of the exact profile on 2000
// steps (docs/performance.md); every scanned sigma whose value comes within this margin of the
// optimum is solved exactly, so that the certificate profile_gap <= 0 compares exact values
// wherever single precision could decide it. On the 24 brute-force cases of the tests (300
// and 2000 steps) the two precisions differ by at most 1.3e-3 nats; the margin is 3 to 16
// times that.
constexpr double kScanMarginPerStep = 1e-5;

void certify(ProfileSearch& search, const LikelihoodOptions& options, int steps) {
  const double margin = 1e-3 + kScanMarginPerStep * steps;
  for (const ProfilePoint& point : search.scan_points()) {
    if (point.sigma < options.sigma_min || point.sigma > options.sigma_max) continue;
    if (point.fit.nll <= search.best().fit.nll + margin) search.evaluate(point.sigma);
  }
}

// One end of the 95% profile-likelihood interval of sigma on the side `direction` (-1 below the
// optimum, +1 above): the farthest evaluated sigma whose profile is within the cut, then the
// crossing between it and the next evaluated sigma outward; the search bound when nothing
// outward leaves the cut. So the interval is the hull of the cut's region along the scan, also
// for a bimodal profile. The crossing is found on exact evaluations by regula falsi on
// sqrt(profile - optimum), which is about linear in the distance from the optimum (the profile
// about quadratic), first tried at the distance sqrt(2 cut / curvature) of the observed
// information when there is one: usually one or two evaluations, at most 6, each end to within
// 0.02 nats of the cut or sigma_tolerance.
double profile_interval_end(ProfileSearch& search, const LikelihoodOptions& options,
                            const PooledFit& fit, double cut, int direction) {
  std::vector<std::pair<double, double>> side;  // (distance from the optimum, profile - optimum)
  for (const ProfilePoint& point : search.points()) {
    const double distance = direction * (point.sigma - fit.sigma);
    const bool inside = point.sigma >= options.sigma_min && point.sigma <= options.sigma_max;
    if (distance > 0.0 && inside) side.emplace_back(distance, point.fit.nll - fit.nll);
  }
  std::sort(side.begin(), side.end());
  const double target = std::sqrt(cut);
  const auto root = [](double value) { return std::sqrt(std::max(0.0, value)); };
  double a = 0.0;
  double ha = 0.0;
  for (const auto& [distance, value] : side) {
    if (value <= cut) {
      a = distance;
      ha = root(value);
    }
  }
  double b = std::numeric_limits<double>::quiet_NaN();
  double hb = 0.0;
  for (const auto& [distance, value] : side) {
    if (distance > a) {
      b = distance;
      hb = root(value);
      break;
    }
  }
  if (std::isnan(b)) return direction < 0 ? options.sigma_min : options.sigma_max;
  // The first try: the Wald distance of the observed information (se_sigma^2 = 1 / curvature).
  double c = std::isfinite(fit.se_sigma) ? std::sqrt(2.0 * cut) * fit.se_sigma : -1.0;
  for (int iteration = 0; iteration < 6 && b - a > options.sigma_tolerance; ++iteration) {
    if (!(c > a && c < b)) c = a + (target - ha) * (b - a) / (hb - ha);
    c = std::clamp(c, a + 0.02 * (b - a), b - 0.02 * (b - a));
    const double value = search.evaluate(fit.sigma + direction * c) - fit.nll;
    if (std::abs(value - cut) <= 0.02) return fit.sigma + direction * c;
    if (value <= cut) {
      a = c;
      ha = root(value);
    } else {
      b = c;
      hb = root(value);
    }
    c = -1.0;
  }
  return fit.sigma + direction * (a + (target - ha) * (b - a) / (hb - ha));
}

// Fills a set's result from its search: the optimum (the best exact point, or the scan's best
// point for a grid fit), the profile on its scan sigmas, the certificate, the limits and the
// standard errors.
template <typename Scanned>
void finish_fit(ProfileSearch& search, const LikelihoodOptions& options,
                const std::vector<double>& ascending, const Scanned& scanned, std::size_t r,
                PooledFit& fit) {
  const bool refined = search.has_best();
  if (!refined && !search.scan_best()) {
    throw NumericalError("pooled MLE: no scanned sigma inside the search interval");
  }
  const ProfilePoint& optimum = refined ? search.best() : *search.scan_best();
  fit.sigma = optimum.sigma;
  fit.alpha = optimum.fit.alpha;
  fit.beta = optimum.fit.beta;
  fit.nll = optimum.fit.nll;
  if (!std::isfinite(fit.sigma) || !std::isfinite(fit.alpha) || !std::isfinite(fit.beta) ||
      !std::isfinite(fit.nll)) {
    throw NumericalError("pooled MLE: non-finite optimum (sigma " + format_or_na(fit.sigma) +
                         ", alpha " + format_or_na(fit.alpha) + ", beta " + format_or_na(fit.beta) +
                         ", nll " + format_or_na(fit.nll) + ")");
  }
  for (const double sigma : options.profile_sigmas) {
    if (scanned(r, sigma)) fit.profile.emplace_back(sigma, search.known_value(sigma));
  }
  std::vector<std::pair<double, double>> scan;
  for (const double sigma : ascending) {
    if (scanned(r, sigma)) scan.emplace_back(sigma, search.known_value(sigma));
  }
  double least_profile = std::numeric_limits<double>::infinity();
  for (const auto& point : scan) least_profile = std::min(least_profile, point.second);
  fit.profile_gap = fit.nll - least_profile;
  describe_limits(options, scan, fit);
  if (refined) {
    standard_errors(search, options, fit);
    const double cut = options.identification_nats;
    fit.profile_lower_sigma = profile_interval_end(search, options, fit, cut, -1);
    fit.profile_upper_sigma = profile_interval_end(search, options, fit, cut, +1);
  } else {
    set_no_standard_errors("grid fit", fit);
  }
  fit.profile_evaluations = search.profile_evaluations();
  fit.nll_evaluations = search.nll_evaluations();
  fit.field_terms = search.field_terms();
}

// A set whose fit failed numerically: every value n/a, the reason in the note.
PooledFit failed_fit(const std::string& reason) {
  PooledFit fit = empty_fit();
  set_no_standard_errors("the fit failed", fit);
  fit.status = "failed";
  fit.global_status = "failed";
  fit.note = "the pooled fit failed: " + reason;
  return fit;
}

// The union of the requested steps, ascending: the one data set every fit reads.
std::vector<int> union_of_steps(const std::vector<FitRequest>& requests) {
  std::vector<int> union_steps;
  for (const FitRequest& request : requests) {
    check_fit_steps(request.steps.size(), "pooled MLE");
    union_steps.insert(union_steps.end(), request.steps.begin(), request.steps.end());
  }
  std::sort(union_steps.begin(), union_steps.end());
  union_steps.erase(std::unique(union_steps.begin(), union_steps.end()), union_steps.end());
  return union_steps;
}

// A search for each non-empty request over its columns of the union (a step requested twice in
// one set is two columns of the same step), with the set's step count and uniform baseline in
// `fits`.
std::vector<std::optional<ProfileSearch>> start_searches(const std::vector<FitRequest>& requests,
                                                         const std::vector<int>& union_steps,
                                                         const LikelihoodOptions& options,
                                                         std::vector<PooledFit>& fits) {
  std::vector<std::optional<ProfileSearch>> searches(requests.size());
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const FitRequest& request = requests[r];
    if (request.steps.empty()) continue;
    std::vector<int> columns;
    columns.reserve(request.steps.size());
    for (const int step : request.steps) {
      columns.push_back(static_cast<int>(
          std::lower_bound(union_steps.begin(), union_steps.end(), step) - union_steps.begin()));
    }
    searches[r].emplace(std::move(columns), options);
    fits[r].n_steps = static_cast<int>(request.steps.size());
    fits[r].uniform_nll =
        static_cast<double>(request.steps.size()) * std::log(double{kHeadingCount});
  }
  return searches;
}

// Whether set r's profile holds `sigma`: every scan sigma for a refined fit; for a grid fit the
// scan sigmas among grid_fit_sigmas (all profile sigmas when none of them is scanned).
class ScannedSigmas {
 public:
  ScannedSigmas(const std::vector<FitRequest>& requests, const LikelihoodOptions& options,
                const std::vector<double>& ascending)
      : requests_(requests) {
    const bool grid_overlaps = std::any_of(ascending.begin(), ascending.end(), [&](double sigma) {
      return contains(options.grid_fit_sigmas, sigma);
    });
    grid_ = grid_overlaps ? &options.grid_fit_sigmas : &options.profile_sigmas;
  }

  bool operator()(std::size_t r, double sigma) const {
    return requests_[r].refine || contains(*grid_, sigma);
  }

 private:
  static bool contains(const std::vector<double>& list, double sigma) {
    return std::find(list.begin(), list.end(), sigma) != list.end();
  }

  const std::vector<FitRequest>& requests_;
  const std::vector<double>* grid_ = nullptr;
};

// Set r's fit after the shared scan: polished and certified when `refined` (on `data`), then
// filled in; a numerical failure, in the scan (`failure`) or here, gives a failed fit that keeps
// the set's counts.
void complete_fit(ProfileSearch& search, const LikelihoodOptions& options,
                  const std::vector<double>& ascending, const ScannedSigmas& scanned, std::size_t r,
                  bool refined, const std::string& failure, std::optional<LikelihoodData>& data,
                  PooledFit& fit) {
  try {
    if (!failure.empty()) throw NumericalError(failure);
    if (refined) {
      search.attach(*data);
      std::vector<std::pair<double, double>> scan;
      for (const double sigma : ascending) scan.emplace_back(sigma, search.known_value(sigma));
      refine(search, options, scan, fit);
      certify(search, options, fit.n_steps);
    } else {
      fit.status = "grid";
      fit.global_status = "skipped";
    }
    finish_fit(search, options, ascending, scanned, r, fit);
  } catch (const NumericalError& error) {
    const int steps = fit.n_steps;
    const double uniform = fit.uniform_nll;
    fit = failed_fit(error.what());
    fit.n_steps = steps;
    fit.uniform_nll = uniform;
    fit.profile_evaluations = search.profile_evaluations();
    fit.nll_evaluations = search.nll_evaluations();
    fit.field_terms = search.field_terms();
  }
}

}  // namespace

PooledFit unfitted_fit(const std::string& status, const std::string& se_reason,
                       const std::string& note) {
  PooledFit fit;
  fit.sigma = fit.alpha = fit.beta = fit.nll = kNaN;
  set_no_standard_errors(se_reason, fit);
  fit.profile_gap = kNaN;
  fit.sigma_identified = false;
  fit.status = status;
  fit.global_status = status;
  fit.note = note;
  return fit;
}

std::vector<double> default_profile_sigmas() { return profile_sigmas_of_grid(study_grid_sigmas()); }

std::vector<double> grid_fit_sigmas_of_grid(std::vector<double> grid_sigmas) {
  std::sort(grid_sigmas.begin(), grid_sigmas.end());
  grid_sigmas.erase(std::unique(grid_sigmas.begin(), grid_sigmas.end()), grid_sigmas.end());
  return grid_sigmas;
}

std::vector<double> profile_sigmas_of_grid(std::vector<double> grid_sigmas) {
  std::vector<double> sigmas = grid_fit_sigmas_of_grid(std::move(grid_sigmas));
  if (sigmas.empty() || sigmas.back() < kDefaultSigmaMax) sigmas.push_back(kDefaultSigmaMax);
  return sigmas;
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
  if (!(scan_tolerance > 0.0)) bad("scan_tolerance", scan_tolerance, "> 0");
  if (!(weight_solver.tolerance > 0.0)) {
    bad("weight_solver.tolerance", weight_solver.tolerance, "> 0");
  }
  if (weight_solver.max_iterations < 1) {
    bad("weight_solver.max_iterations", weight_solver.max_iterations, ">= 1");
  }
  if (max_basins < 1) bad("max_basins", max_basins, ">= 1");
  if (bootstrap_replicates < 2) bad("bootstrap_replicates", bootstrap_replicates, ">= 2");
  if (!(max_scan_ratio == 0.0 || (max_scan_ratio > 1.0 && std::isfinite(max_scan_ratio)))) {
    bad("max_scan_ratio", max_scan_ratio, "0 (no extra scan points) or > 1");
  }
  if (!(identification_nats >= 0.0)) bad("identification_nats", identification_nats, ">= 0");
  if (!(hessian_relative_step > 0.0 && hessian_relative_step <= 0.1)) {
    bad("hessian_relative_step", hessian_relative_step, "in (0, 0.1]");
  }
  if (!(field_cutoff_exponent > 0.0)) {
    bad("field_cutoff_exponent", field_cutoff_exponent, "> 0");
  }
  for (const double sigma : profile_sigmas) {
    if (!(sigma > 0.0 && std::isfinite(sigma))) bad("profile_sigmas", sigma, "> 0 and finite");
  }
  for (const double sigma : grid_fit_sigmas) {
    if (!(sigma > 0.0 && std::isfinite(sigma))) bad("grid_fit_sigmas", sigma, "> 0 and finite");
  }
  if (profile_sigmas.empty()) {
    throw InputError(describe_bad_value(where, "profile_sigmas", "[]",
                                        "at least one sigma: the global scan runs on them"));
  }
}

PooledFit fit_pooled_mle(const Trajectory& trajectory, std::span<const int> steps,
                         const LikelihoodOptions& options) {
  return fit_pooled_mles(trajectory, {FitRequest{{steps.begin(), steps.end()}, true}}, options)
      .front();
}

std::vector<PooledFit> fit_pooled_mles(const Trajectory& trajectory,
                                       const std::vector<FitRequest>& requests,
                                       const LikelihoodOptions& options, const FieldBank* bank) {
  options.validate();
  std::vector<PooledFit> fits(requests.size());
  const std::vector<int> union_steps = union_of_steps(requests);
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (requests[r].steps.empty()) fits[r] = empty_fit();
  }
  if (union_steps.empty()) return fits;
  std::vector<std::optional<ProfileSearch>> searches =
      start_searches(requests, union_steps, options, fits);
  const std::vector<double> ascending = scan_sigmas(options);
  const ScannedSigmas scanned(requests, options, ascending);
  // A set whose fit fails numerically (a weight solve, the polish) gets a failed fit with the
  // reason; the other sets are fitted all the same.
  std::vector<std::string> failures(requests.size());
  const long long shared_terms = scan_profiles(trajectory, union_steps, bank, options, ascending,
                                               requests, scanned, searches, failures);

  // The polish and the standard errors solve on double-precision data; fields are evaluated
  // there on each set's own steps.
  const bool any_refined =
      std::any_of(requests.begin(), requests.end(), [](const FitRequest& r) { return r.refine; });
  std::optional<LikelihoodData> data;
  if (any_refined) {
    data.emplace(trajectory, union_steps, options.field_evaluation, options.field_cutoff_exponent);
  }
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (!searches[r]) continue;
    complete_fit(*searches[r], options, ascending, scanned, r, requests[r].refine, failures[r],
                 data, fits[r]);
  }
  // The shared scan's field terms are counted once, with the first set.
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (searches[r]) {
      fits[r].field_terms += shared_terms;
      break;
    }
  }
  return fits;
}

std::vector<double> scan_sigmas(const LikelihoodOptions& options) {
  std::vector<double> grid = options.profile_sigmas;
  grid.push_back(options.sigma_min);
  grid.push_back(options.sigma_max);
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  if (options.max_scan_ratio <= 1.0) return grid;
  std::vector<double> scan;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    scan.push_back(grid[k]);
    if (k + 1 == grid.size() || grid[k] < options.sigma_min || grid[k + 1] > options.sigma_max) {
      continue;
    }
    const double ratio = grid[k + 1] / grid[k];
    const int pieces =
        static_cast<int>(std::ceil(std::log(ratio) / std::log(options.max_scan_ratio) - 1e-9));
    for (int piece = 1; piece < pieces; ++piece) {
      scan.push_back(grid[k] * std::pow(ratio, static_cast<double>(piece) / pieces));
    }
  }
  return scan;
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
