#include <abcirl/controllers/boundary_fields.h>

#include <abcirl/controllers/fields.h>
#include <abcirl/core/error.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace abcirl {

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
  for (const double sigma : sigmas_) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument("BoundaryFieldEvaluator: sigma must be positive and finite");
    }
    largest_sigma_ = std::max(largest_sigma_, sigma);
  }
}

long long BoundaryFieldEvaluator::evaluate(const Vec2& position, const Points& obstacles,
                                           const Vec2& goal, BoundaryFields& fields) const {
  const auto& headings = heading_matrix();
  fields.attractive =
      ((kStepLength * headings).rowwise() + (position - goal).transpose()).rowwise().norm();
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
  // |b_h - o|^2 = |x - o|^2 + 0.13^2 + 2 * 0.13 (x - o) . u(h), and the nearest boundary
  // state of obstacle o lies max(0, |x - o| - 0.13) from it. Obstacles that matter at the
  // largest sigma are sorted by that distance, so the set kept at any smaller sigma is a
  // prefix of the list.
  const double largest_reach = 2.0 * largest_sigma_ * largest_sigma_ * cutoff_exponent_;
  struct Candidate {
    double nearest_squared;
    Eigen::Index index;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(static_cast<std::size_t>(obstacles.cols()));
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    const double distance = (position - obstacles.col(j)).norm();
    const double nearest = std::max(0.0, distance - kStepLength);
    if (nearest * nearest <= largest_reach) candidates.push_back({nearest * nearest, j});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.nearest_squared < b.nearest_squared ||
           (a.nearest_squared == b.nearest_squared && a.index < b.index);
  });
  const Eigen::Index kept = static_cast<Eigen::Index>(candidates.size());
  Eigen::Matrix<double, 2, Eigen::Dynamic> cross(2, kept);
  Eigen::RowVectorXd offset_squared(kept);
  for (Eigen::Index k = 0; k < kept; ++k) {
    const Vec2 offset = position - obstacles.col(candidates[static_cast<std::size_t>(k)].index);
    cross.col(k) = 2.0 * kStepLength * offset;
    offset_squared(k) = offset.squaredNorm() + kStepLength * kStepLength;
  }
  const auto& headings = heading_matrix();
  Eigen::MatrixXd squared_distance;
  long long terms = 0;
  for (std::size_t s = 0; s < sigmas_.size(); ++s) {
    const double sigma = sigmas_[s];
    const double reach = 2.0 * sigma * sigma * cutoff_exponent_;
    const Eigen::Index count = std::distance(
        candidates.begin(),
        std::upper_bound(candidates.begin(), candidates.end(), reach,
                         [](double r, const Candidate& c) { return r < c.nearest_squared; }));
    auto column = fields.repulsive.col(static_cast<Eigen::Index>(s));
    if (count == 0) {
      column.setZero();
      continue;
    }
    squared_distance.noalias() = headings * cross.leftCols(count);
    squared_distance.rowwise() += offset_squared.head(count);
    const double scale = -1.0 / (2.0 * sigma * sigma);
    const double normaliser = 1.0 / std::sqrt(2.0 * std::numbers::pi * sigma * sigma);
    column = normaliser * (scale * squared_distance.array()).exp().rowwise().sum().matrix();
    terms += static_cast<long long>(kHeadingCount) * count;
  }
  return terms;
}

}  // namespace abcirl
