#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/core/error.h>
#include <abcirl/numerics/fast_exp.h>
#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

using HeadingArray = std::array<double, kHeadingCount>;

/// One decision's input to the fast path's kernel: the robot's position, the 360 boundary
/// states (x and y apart), the obstacles (2 x obstacle_count, column-major) and the sigmas.
struct FieldKernelInput {
  double position_x;
  double position_y;
  const double* boundary_x;
  const double* boundary_y;
  const double* obstacles;
  long obstacle_count;
  const FieldKernelSigma* sigmas;
  std::size_t sigma_count;
  double largest_reach_squared;  ///< max of the sigmas' reach_squared
};

/// column[h] += 2^(scale * squared_distance[h]) for the 360 headings: the inner loop of the
/// fast path, one vectorised exp per term. Needs every argument in fast_exp2's domain.
ABCIRL_KERNEL_BODY void add_gaussian_terms(const double* __restrict squared_distance, double scale,
                                           double* __restrict column) {
  for (int h = 0; h < kHeadingCount; ++h)
    column[h] += fast_math::fast_exp2(squared_distance[h] * scale);
}

/// The same with std::exp2, for sigmas whose far-side terms leave fast_exp2's domain.
ABCIRL_KERNEL_BODY void add_gaussian_terms_libm(const double* __restrict squared_distance,
                                                double scale, double* __restrict column) {
  for (int h = 0; h < kHeadingCount; ++h) column[h] += std::exp2(squared_distance[h] * scale);
}

/// The terms of every obstacle that some sigma keeps, added to `repulsive` (360 x the sigmas,
/// column-major, zeroed by the caller): the body of BoundaryFieldEvaluator::evaluate_fast
/// without Eigen, so that its two variants (isa_dispatch.h) give the same bits. Obstacle-major,
/// so each obstacle's 360 squared distances serve every sigma that keeps it and each column
/// still sums its terms in obstacle order, as the reference does. Returns the terms added.
ABCIRL_KERNEL_BODY long long add_kept_terms_body(const FieldKernelInput& in, double* repulsive) {
  alignas(64) HeadingArray squared_distance;
  long long terms = 0;
  for (long j = 0; j < in.obstacle_count; ++j) {
    const double obstacle_x = in.obstacles[2 * j];
    const double obstacle_y = in.obstacles[2 * j + 1];
    // The nearest boundary state lies max(0, |x - o| - 0.13) from the obstacle (|x - o| formed
    // as Eigen's norm() forms it: the square root of x^2 + y^2, without FMA).
    const double dx0 = in.position_x - obstacle_x;
    const double dy0 = in.position_y - obstacle_y;
    const double nearest = std::max(0.0, std::sqrt(dx0 * dx0 + dy0 * dy0) - kStepLength);
    const double nearest_squared = nearest * nearest;
    if (nearest_squared > in.largest_reach_squared) continue;
    for (std::size_t h = 0; h < squared_distance.size(); ++h) {
      const double dx = in.boundary_x[h] - obstacle_x;
      const double dy = in.boundary_y[h] - obstacle_y;
      squared_distance[h] = dx * dx + dy * dy;
    }
    for (std::size_t s = 0; s < in.sigma_count; ++s) {
      const FieldKernelSigma& sigma = in.sigmas[s];
      if (nearest_squared > sigma.reach_squared) continue;
      double* column = repulsive + s * kHeadingCount;
      if (sigma.fast_exp_domain) {
        add_gaussian_terms(squared_distance.data(), sigma.exponent_scale, column);
      } else {
        add_gaussian_terms_libm(squared_distance.data(), sigma.exponent_scale, column);
      }
      terms += kHeadingCount;
    }
  }
  return terms;
}

long long add_kept_terms_baseline(const FieldKernelInput& in, double* repulsive) {
  return add_kept_terms_body(in, repulsive);
}

ABCIRL_TARGET_AVX512 long long add_kept_terms_avx512(const FieldKernelInput& in,
                                                     double* repulsive) {
  return add_kept_terms_body(in, repulsive);
}

// The AVX-512 variant where the build has one and the CPU runs it, else the baseline; both give
// the same bits (isa_dispatch.h; tests/likelihood/isa_variants_test.cpp).
long long add_kept_terms(const FieldKernelInput& in, double* repulsive) {
  return cpu_runs_avx512_variant() ? add_kept_terms_avx512(in, repulsive)
                                   : add_kept_terms_baseline(in, repulsive);
}

}  // namespace

const Eigen::Matrix<double, Eigen::Dynamic, 2>& heading_matrix() {
  static const Eigen::Matrix<double, Eigen::Dynamic, 2> matrix = [] {
    Eigen::Matrix<double, Eigen::Dynamic, 2> m(kHeadingCount, 2);
    for (int h = 1; h <= kHeadingCount; ++h) m.row(h - 1) = heading_vector(h).transpose();
    return m;
  }();
  return matrix;
}

FieldEvaluation parse_field_evaluation(std::string_view name) {
  if (name == "fast") return FieldEvaluation::kFast;
  if (name == "reference") return FieldEvaluation::kReference;
  throw InputError("field evaluation '" + std::string(name) + "': expected 'fast' or 'reference'");
}

BoundaryFieldEvaluator::BoundaryFieldEvaluator(std::vector<double> sigmas,
                                               FieldEvaluation field_evaluation,
                                               double cutoff_exponent)
    : sigmas_(std::move(sigmas)),
      field_evaluation_(field_evaluation),
      cutoff_exponent_(cutoff_exponent) {
  if (!(cutoff_exponent_ > 0.0)) {
    throw std::invalid_argument("BoundaryFieldEvaluator: cutoff exponent must be positive");
  }
  for (const double sigma : sigmas_) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument("BoundaryFieldEvaluator: sigma must be positive and finite");
    }
    const double variance = sigma * sigma;
    FieldKernelSigma terms{};
    terms.reach_squared = 2.0 * variance * cutoff_exponent_;
    terms.exponent_scale = -std::numbers::log2e / (2.0 * variance);
    // 1 / sqrt(2 pi sigma^2), applied once to each column's sum (the reference divides each
    // term; a multiply per column costs a fifth of a division, and differs in the last bit).
    inverse_normalisers_.push_back(1.0 / std::sqrt(2.0 * std::numbers::pi * variance));
    // A kept obstacle's nearest boundary state lies within sqrt(reach_squared); the farthest
    // lies at most one diameter (2 * 0.13) beyond it.
    const double farthest = std::sqrt(terms.reach_squared) + 2.0 * kStepLength;
    terms.fast_exp_domain = farthest * farthest * terms.exponent_scale >= fast_math::kFastExp2Floor;
    kernel_sigmas_.push_back(terms);
    largest_reach_squared_ = std::max(largest_reach_squared_, terms.reach_squared);
  }
}

long long BoundaryFieldEvaluator::evaluate(const Vec2& position, const Points& obstacles,
                                           const Vec2& goal, BoundaryFields& fields) const {
  // g(b_h) = |b_h - G| with b_h = x + 0.13 u(h) formed as the reference forms it.
  const auto& headings = heading_table();
  fields.attractive.resize(kHeadingCount);
  for (int h = 0; h < kHeadingCount; ++h) {
    const Vec2 boundary = position + kStepLength * headings[static_cast<std::size_t>(h)];
    fields.attractive(h) = (boundary - goal).norm();
  }
  return evaluate_repulsive(position, obstacles, fields);
}

long long BoundaryFieldEvaluator::evaluate_repulsive(const Vec2& position, const Points& obstacles,
                                                     BoundaryFields& fields) const {
  fields.repulsive.resize(kHeadingCount, static_cast<Eigen::Index>(sigmas_.size()));
  return field_evaluation_ == FieldEvaluation::kFast
             ? evaluate_fast(position, obstacles, fields)
             : evaluate_reference(position, obstacles, fields);
}

long long BoundaryFieldEvaluator::evaluate_reference(const Vec2& position, const Points& obstacles,
                                                     BoundaryFields& fields) const {
  long long terms = 0;
  for (std::size_t s = 0; s < sigmas_.size(); ++s) {
    for (int h = 1; h <= kHeadingCount; ++h) {
      const Vec2 boundary = position + kStepLength * heading_vector(h);
      fields.repulsive(h - 1, static_cast<Eigen::Index>(s)) =
          repulsive_field(boundary, obstacles, sigmas_[s]);
    }
    terms += static_cast<long long>(kHeadingCount) * obstacles.cols();
  }
  return terms;
}

long long BoundaryFieldEvaluator::evaluate_fast(const Vec2& position, const Points& obstacles,
                                                BoundaryFields& fields) const {
  if (kernel_sigmas_.empty()) return 0;
  // The boundary states, with the same roundings as the reference's x + 0.13 u(h), so that the
  // squared distances below are bit for bit the reference's.
  const auto& headings = heading_table();
  alignas(64) HeadingArray boundary_x;
  alignas(64) HeadingArray boundary_y;
  for (std::size_t h = 0; h < boundary_x.size(); ++h) {
    boundary_x[h] = position.x() + kStepLength * headings[h].x();
    boundary_y[h] = position.y() + kStepLength * headings[h].y();
  }
  fields.repulsive.setZero();
  const FieldKernelInput input{
      position.x(),          position.y(),          boundary_x.data(),
      boundary_y.data(),     obstacles.data(),      obstacles.cols(),
      kernel_sigmas_.data(), kernel_sigmas_.size(), largest_reach_squared_};
  const long long terms = add_kept_terms(input, fields.repulsive.data());
  for (std::size_t s = 0; s < inverse_normalisers_.size(); ++s) {
    fields.repulsive.col(static_cast<Eigen::Index>(s)) *= inverse_normalisers_[s];
  }
  return terms;
}

}  // namespace abcirl
