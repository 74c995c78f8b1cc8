#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Every step of a run at one sigma, as the LMDP of docs/model.md 6 sees it: for each step t
/// and boundary state b_h, the offsets r_sigma(b_h) - r_sigma(b_t) and g(b_h) - g(b_t) from the
/// observed state b_t (360 x steps, one column a step). Then
///
///   -log pi_w(b_t | x_t) = log sum_b exp(-(w_r dr_b + w_g dg_b)),
///
/// exactly docs/model.md 6's NLL of one step. Unlike LikelihoodData this carries per-step
/// weights (the responsibilities of EM), and it never reads the trajectory's controller labels.
class WeightedLmdpSteps {
 public:
  /// Fields from BoundaryFieldEvaluator at `sigma` (> 0) for every step of `trajectory`.
  WeightedLmdpSteps(const Trajectory& trajectory, double sigma,
                    FieldEvaluation field_evaluation = FieldEvaluation::kFast);

  double sigma() const { return sigma_; }
  int size() const { return static_cast<int>(repulsive_.cols()); }
  long long field_terms() const { return field_terms_; }

  /// log pi_w(b_t | x_t) of every step.
  Eigen::VectorXd log_probabilities(const LmdpWeights& weights) const;

  /// sum_t step_weight_t * NLL_t(w), with gradient and Hessian in (w_r, w_g) when asked. Steps
  /// whose weight is at most `skip_below` are left out (their contribution is negligible).
  NllEvaluation evaluate(const LmdpWeights& weights, const Eigen::VectorXd& step_weights,
                         bool derivatives, double skip_below = 0.0) const;

 private:
  double sigma_;
  long long field_terms_ = 0;
  Eigen::MatrixXd repulsive_;
  Eigen::MatrixXd attractive_;
};

/// The weights minimising the weighted NLL (convex in w, docs/model.md 6).
struct WeightedLmdpFit {
  LmdpWeights weights = LmdpWeights::Zero();
  double alpha = 0.0;
  double beta = 0.0;
  double nll = 0.0;  ///< weighted NLL at the optimum
  int iterations = 0;
  int evaluations = 0;  ///< passes over the steps
  bool converged = false;
};

/// Projected Newton over w_r, w_g >= 0 (alpha in [0, 1]) with w_r + w_g in [beta_min,
/// beta_max], Armijo backtracking, from `start` (projected). Stops when the Newton decrement is
/// below `tolerance` (NLL units) or after `max_iterations`. Steps of weight below
/// `skip_below` are ignored. An all-zero weight vector returns `start` with nll 0.
WeightedLmdpFit fit_weighted_lmdp(const WeightedLmdpSteps& steps,
                                  const Eigen::VectorXd& step_weights, const LmdpWeights& start,
                                  double beta_min = 1e-2, double beta_max = 1e6,
                                  double tolerance = 1e-6, int max_iterations = 50,
                                  double skip_below = 1e-6);

/// Two controllers' fits with one shared beta: minimises sum_c sum_t weight_ct NLL_ct(w_c)
/// over w_c = beta (alpha_c, 1 - alpha_c), alpha_c in [0, 1], beta in [beta_min, beta_max]. The
/// constraint w_1r + w_1g = w_2r + w_2g is linear, so the problem stays convex; it is solved by
/// projected Newton in (w_1r, w_2r, beta), a controller at alpha = 0 or 1 held there while its
/// gradient points outward. `first` and `second` may be the same steps (a shared sigma).
std::pair<WeightedLmdpFit, WeightedLmdpFit> fit_tied_lmdp(
    const WeightedLmdpSteps& first, const Eigen::VectorXd& first_weights,
    const WeightedLmdpSteps& second, const Eigen::VectorXd& second_weights, double start_alpha_1,
    double start_alpha_2, double start_beta, double beta_min = 1e-2, double beta_max = 1e6,
    double tolerance = 1e-6, int max_iterations = 50, double skip_below = 1e-6);

}  // namespace abcirl
