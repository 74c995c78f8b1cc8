#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <abcirl/world/geometry.h>

namespace abcirl {

/// The fields at the 360 boundary states b_h = x + 0.13 u(h) of one decision (docs/model.md 3).
/// Row h - 1 belongs to heading h.
struct BoundaryFields {
  Eigen::MatrixXd repulsive;   ///< 360 x (number of sigmas): r_sigma(b_h), one column a sigma
  Eigen::VectorXd attractive;  ///< 360: g(b_h) = |b_h - G|
};

/// How BoundaryFieldEvaluator computes r_sigma.
enum class FieldEvaluation {
  kFast,       ///< skip negligible obstacles, vectorised exp (the default)
  kReference,  ///< every sigma, every boundary state, every obstacle, one std::exp each
};

FieldEvaluation parse_field_evaluation(std::string_view name);  // "fast" | "reference"

/// Default for BoundaryFieldEvaluator's cutoff: an obstacle is skipped at sigma when even
/// its nearest boundary state gets exp(-d^2 / (2 sigma^2)) < 2^-60 of the obstacle's peak
/// density, i.e. d^2 / (2 sigma^2) > 60 ln 2. A term that small cannot move a sum of fields
/// that include the goal distance, at double precision (docs/model.md 3).
inline constexpr double kDefaultCutoffExponent = 41.58883083359672;  // 60 ln 2

/// What the fast path needs of one sigma, computed once in BoundaryFieldEvaluator's constructor.
struct FieldKernelSigma {
  double reach_squared;   ///< keep an obstacle whose nearest boundary state is within this
                          ///< squared distance: 2 sigma^2 cutoff_exponent
  double exponent_scale;  ///< -log2(e) / (2 sigma^2): the term is 2^(scale d^2)
  /// True when every kept term's exponent stays above fast_exp2's domain floor (2^-1020), so
  /// the branch-free vectorised exp applies; false only for sigmas far below the study's (or a
  /// huge cutoff), which then take std::exp2.
  bool fast_exp_domain;
};

/// Evaluates r_sigma at all 360 boundary states for a fixed list of sigmas at once: the hot
/// path of ABC (every cell of the grid shares its sigma's column across alphas) and of the
/// likelihood baseline. Thread-safe: evaluate() is const and keeps no state (its scratch lives
/// on the stack, so it allocates nothing once `fields` has its size).
///
/// kFast (docs/performance.md): per obstacle, the squared distances to the 360 boundary states
/// are formed once, exactly as the reference forms them, and shared by every sigma that keeps
/// the obstacle; each kept term costs one vectorised exp (fast_exp2 in boundary_fields.cpp,
/// within a few ulp plus about 1e-16 of the obstacle's peak density), summed in obstacle order
/// like the reference. So the fields differ from the reference by that plus the skipped terms,
/// and RL choices agree except at ties within that margin (none in 1.68 million step x cell
/// pairs; tests/controllers/boundary_fields_test.cpp checks 42,000 of them).
class BoundaryFieldEvaluator {
 public:
  /// `sigmas` must be positive and finite and `cutoff_exponent` positive (std::invalid_argument
  /// otherwise); the list may be empty (then only the attractive field is filled). The cutoff
  /// applies to kFast only; infinity keeps every term.
  explicit BoundaryFieldEvaluator(std::vector<double> sigmas,
                                  FieldEvaluation field_evaluation = FieldEvaluation::kFast,
                                  double cutoff_exponent = kDefaultCutoffExponent);

  const std::vector<double>& sigmas() const { return sigmas_; }
  FieldEvaluation field_evaluation() const { return field_evaluation_; }

  /// Fills `fields` (resized as needed) for robot position `position`, obstacles at decision
  /// time and goal. Returns the number of Gaussian terms evaluated (for cost accounting).
  long long evaluate(const Vec2& position, const Points& obstacles, const Vec2& goal,
                     BoundaryFields& fields) const;

  /// evaluate() without the attractive field (fields.attractive is left as it is), for callers
  /// that vary sigma over states whose attractive field they already hold (the likelihood).
  long long evaluate_repulsive(const Vec2& position, const Points& obstacles,
                               BoundaryFields& fields) const;

 private:
  long long evaluate_fast(const Vec2& position, const Points& obstacles,
                          BoundaryFields& fields) const;
  long long evaluate_reference(const Vec2& position, const Points& obstacles,
                               BoundaryFields& fields) const;

  std::vector<double> sigmas_;
  FieldEvaluation field_evaluation_;
  double cutoff_exponent_;
  std::vector<FieldKernelSigma> kernel_sigmas_;  ///< one per sigma, same order
  std::vector<double> inverse_normalisers_;      ///< 1 / sqrt(2 pi sigma^2), one per sigma
  double largest_reach_squared_ = 0.0;           ///< max of FieldKernelSigma::reach_squared
};

/// The 360 x 2 matrix of unit vectors u(h), row h - 1.
const Eigen::Matrix<double, Eigen::Dynamic, 2>& heading_matrix();

}  // namespace abcirl
