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

namespace abcirl {
namespace {

/// a * b + c, fused (one rounding) when the target has FMA, else two roundings. Only
/// fast_exp uses it, so the build flags change fast_exp's last bit and nothing else here.
inline double multiply_add(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Lowest argument of fast_exp: exp(-708) = 3.3e-308 is still a normal double, so the
/// exponent arithmetic below cannot underflow (n >= -1021).
constexpr double kFastExpFloor = -708.0;

/// exp(x) for x in [kFastExpFloor, 0], branch-free so that the loops calling it vectorise
/// (4 lanes with AVX2, 8 with AVX-512; docs/performance.md). Within 2 ulp of std::exp on
/// that interval (1 ulp with FMA). exp(0) = 1 exactly.
///
/// x = n ln 2 + r with n = round(x / ln 2), |r| <= ln 2 / 2: adding 1.5 * 2^52 rounds x / ln 2
/// to an integer held in the low mantissa bits (the usual shifter trick); ln 2 is split in
/// fdlibm's high and low parts (n * high is exact), so r carries no cancellation error. e^r is
/// the degree-11 Chebyshev fit on [-ln 2 / 2, ln 2 / 2] (mpmath chebyfit; error 3e-18, below
/// the double rounding of its coefficients), and 2^n enters by adding n to the exponent bits.
inline double fast_exp(double x) {
  constexpr double kShifter = 0x1.8p52;
  constexpr double kLog2E = 0x1.71547652b82fep0;
  constexpr double kLn2High = 0x1.62e42feep-1;
  constexpr double kLn2Low = 0x1.a39ef35793c76p-33;
  const double shifted = multiply_add(x, kLog2E, kShifter);
  const double n = shifted - kShifter;
  double r = multiply_add(n, -kLn2High, x);
  r = multiply_add(n, -kLn2Low, r);
  double p = 0x1.af631d0059becp-26;
  p = multiply_add(p, r, 0x1.28b4057f44145p-22);
  p = multiply_add(p, r, 0x1.71ddf5749d126p-19);
  p = multiply_add(p, r, 0x1.a01991ac8730ap-16);
  p = multiply_add(p, r, 0x1.a01a01b14378fp-13);
  p = multiply_add(p, r, 0x1.6c16c187fbe02p-10);
  p = multiply_add(p, r, 0x1.111111110f225p-7);
  p = multiply_add(p, r, 0x1.555555554f0cfp-5);
  p = multiply_add(p, r, 0x1.555555555555ap-3);
  p = multiply_add(p, r, 0x1.0000000000011p-1);
  p = multiply_add(p, r, 1.0);
  p = multiply_add(p, r, 1.0);
  // The low 52 bits of `shifted` are n (two's complement); shifted into the exponent field
  // they add n to p's binary exponent. Unsigned, so a negative n wraps as intended.
  const std::uint64_t exponent = std::bit_cast<std::uint64_t>(shifted) << 52;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(p) + exponent);
}

using HeadingArray = std::array<double, kHeadingCount>;

/// column[h] += exp(scale * squared_distance[h]) for the 360 headings: the inner loop of the
/// fast path, one vectorised exp per term. Needs every argument in fast_exp's domain.
inline void add_gaussian_terms(const double* __restrict squared_distance, double scale,
                               double* __restrict column) {
  for (int h = 0; h < kHeadingCount; ++h) column[h] += fast_exp(squared_distance[h] * scale);
}

/// The same with std::exp, for sigmas whose far-side terms leave fast_exp's domain.
inline void add_gaussian_terms_libm(const double* __restrict squared_distance, double scale,
                                    double* __restrict column) {
  for (int h = 0; h < kHeadingCount; ++h) column[h] += std::exp(squared_distance[h] * scale);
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

BoundaryFieldEvaluator::BoundaryFieldEvaluator(std::vector<double> sigmas, FieldEvaluation mode,
                                               double cutoff_exponent)
    : sigmas_(std::move(sigmas)), mode_(mode), cutoff_exponent_(cutoff_exponent) {
  if (!(cutoff_exponent_ > 0.0)) {
    throw std::invalid_argument("BoundaryFieldEvaluator: cutoff exponent must be positive");
  }
  for (const double sigma : sigmas_) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument("BoundaryFieldEvaluator: sigma must be positive and finite");
    }
    const double variance = sigma * sigma;
    SigmaTerms terms{};
    terms.reach_squared = 2.0 * variance * cutoff_exponent_;
    terms.exponent_scale = -1.0 / (2.0 * variance);
    terms.normaliser = std::sqrt(2.0 * std::numbers::pi * variance);  // as gaussian_density
    // A kept obstacle's nearest boundary state lies within sqrt(reach_squared); the farthest
    // lies at most one diameter (2 * 0.13) beyond it.
    const double farthest = std::sqrt(terms.reach_squared) + 2.0 * kStepLength;
    terms.fast_exp_domain = farthest * farthest * terms.exponent_scale >= kFastExpFloor;
    sigma_terms_.push_back(terms);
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
  fields.repulsive.resize(kHeadingCount, static_cast<Eigen::Index>(sigmas_.size()));
  return mode_ == FieldEvaluation::kFast ? evaluate_fast(position, obstacles, fields)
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
  alignas(64) HeadingArray squared_distance;
  long long terms = 0;
  // Obstacle-major, so each obstacle's 360 squared distances serve every sigma that keeps it
  // and each column still sums its terms in obstacle order, as the reference does.
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    const double obstacle_x = obstacles(0, j);
    const double obstacle_y = obstacles(1, j);
    // The nearest boundary state lies max(0, |x - o| - 0.13) from the obstacle.
    const double nearest = std::max(0.0, (position - obstacles.col(j)).norm() - kStepLength);
    const double nearest_squared = nearest * nearest;
    if (nearest_squared > largest_reach_squared_) continue;
    for (std::size_t h = 0; h < squared_distance.size(); ++h) {
      const double dx = boundary_x[h] - obstacle_x;
      const double dy = boundary_y[h] - obstacle_y;
      squared_distance[h] = dx * dx + dy * dy;
    }
    for (std::size_t s = 0; s < sigma_terms_.size(); ++s) {
      const SigmaTerms& sigma = sigma_terms_[s];
      if (nearest_squared > sigma.reach_squared) continue;
      double* column = fields.repulsive.col(static_cast<Eigen::Index>(s)).data();
      if (sigma.fast_exp_domain) {
        add_gaussian_terms(squared_distance.data(), sigma.exponent_scale, column);
      } else {
        add_gaussian_terms_libm(squared_distance.data(), sigma.exponent_scale, column);
      }
      terms += kHeadingCount;
    }
  }
  for (std::size_t s = 0; s < sigma_terms_.size(); ++s) {
    fields.repulsive.col(static_cast<Eigen::Index>(s)) /= sigma_terms_[s].normaliser;
  }
  return terms;
}

}  // namespace abcirl
