#include <cmath>
#include <numbers>

#include <abcirl/controllers/fields.h>

namespace abcirl {

double gaussian_density(double squared_distance, double sigma) {
  const double variance = sigma * sigma;
  return std::exp(-squared_distance / (2.0 * variance)) /
         std::sqrt(2.0 * std::numbers::pi * variance);
}

double repulsive_field(const Vec2& point, const Points& obstacles, double sigma) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    sum += gaussian_density((point - obstacles.col(j)).squaredNorm(), sigma);
  }
  return sum;
}

Vec2 repulsive_gradient(const Vec2& point, const Points& obstacles, double sigma) {
  Vec2 gradient = Vec2::Zero();
  const double variance = sigma * sigma;
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    const Vec2 offset = point - obstacles.col(j);
    gradient -= offset / variance * gaussian_density(offset.squaredNorm(), sigma);
  }
  return gradient;
}

double attractive_field(const Vec2& point, const Vec2& goal) { return (point - goal).norm(); }

Vec2 attractive_gradient(const Vec2& point, const Vec2& goal) {
  const Vec2 offset = point - goal;
  const double distance = offset.norm();
  return distance > 0.0 ? Vec2(offset / distance) : Vec2::Zero();
}

double value(const Vec2& point, const Points& obstacles, const Vec2& goal,
             const FieldParameters& parameters) {
  return parameters.alpha * repulsive_field(point, obstacles, parameters.sigma) +
         (1.0 - parameters.alpha) * attractive_field(point, goal);
}

Vec2 value_gradient(const Vec2& point, const Points& obstacles, const Vec2& goal,
                    const FieldParameters& parameters) {
  return parameters.alpha * repulsive_gradient(point, obstacles, parameters.sigma) +
         (1.0 - parameters.alpha) * attractive_gradient(point, goal);
}

}  // namespace abcirl
