#pragma once

#include <abcirl/world/geometry.h>

#include <Eigen/Core>
#include <string_view>
#include <vector>

namespace abcirl {

/// The fields at the 360 boundary states b_h = x + 0.13 u(h) of one decision (SPEC.md 3).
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
/// that include the goal distance, at double precision (SPEC.md 3; issue 3).
inline constexpr double kDefaultCutoffExponent = 41.58883083359672;  // 60 ln 2

/// Evaluates r_sigma at all 360 boundary states for a fixed list of sigmas at once: the hot
/// path of ABC (every cell of the grid shares its sigma's column across alphas) and of the
/// likelihood baseline. Thread-safe: evaluate() is const and keeps no state.
class BoundaryFieldEvaluator {
 public:
  /// `sigmas` must be positive. `cutoff_exponent` applies to kFast only.
  explicit BoundaryFieldEvaluator(std::vector<double> sigmas,
                                  FieldEvaluation mode = FieldEvaluation::kFast,
                                  double cutoff_exponent = kDefaultCutoffExponent);

  const std::vector<double>& sigmas() const { return sigmas_; }
  FieldEvaluation mode() const { return mode_; }

  /// Fills `fields` (resized as needed) for robot position `position`, obstacles at decision
  /// time and goal. Returns the number of Gaussian terms evaluated (for cost accounting).
  long long evaluate(const Vec2& position, const Points& obstacles, const Vec2& goal,
                     BoundaryFields& fields) const;

 private:
  long long evaluate_fast(const Vec2& position, const Points& obstacles,
                          BoundaryFields& fields) const;
  long long evaluate_reference(const Vec2& position, const Points& obstacles,
                               BoundaryFields& fields) const;

  std::vector<double> sigmas_;
  FieldEvaluation mode_;
  double cutoff_exponent_;
  double largest_sigma_ = 0.0;
};

/// The 360 x 2 matrix of unit vectors u(h), row h - 1.
const Eigen::Matrix<double, Eigen::Dynamic, 2>& heading_matrix();

}  // namespace abcirl
