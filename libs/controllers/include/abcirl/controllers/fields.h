#pragma once

#include <abcirl/world/geometry.h>

namespace abcirl {

/// theta = (sigma, alpha) of docs/model.md 2.
struct FieldParameters {
  double sigma;  ///< width of each obstacle's repulsion, > 0
  double alpha;  ///< weight of repulsion against attraction, in [0, 1]
};

/// Gaussian density N_sigma(u) = exp(-u^2 / (2 sigma^2)) / sqrt(2 pi sigma^2) of a squared
/// distance u^2 (docs/model.md 2).
double gaussian_density(double squared_distance, double sigma);

/// r_sigma(p) = sum_j N_sigma(|p - o_j|) (docs/model.md 2; the report prints a form that cannot
/// repel, see docs/model.md).
double repulsive_field(const Vec2& point, const Points& obstacles, double sigma);

/// grad r_sigma(p) = sum_j -(p - o_j) / sigma^2 N_sigma(|p - o_j|) (docs/model.md 3).
Vec2 repulsive_gradient(const Vec2& point, const Points& obstacles, double sigma);

/// g(p) = |p - G| (docs/model.md 2).
double attractive_field(const Vec2& point, const Vec2& goal);

/// grad g = (p - G) / |p - G|; zero at the goal itself.
Vec2 attractive_gradient(const Vec2& point, const Vec2& goal);

/// v_theta(p) = alpha r_sigma(p) + (1 - alpha) g(p), a cost (docs/model.md 2).
double value(const Vec2& point, const Points& obstacles, const Vec2& goal,
             const FieldParameters& parameters);

/// grad v_theta(p).
Vec2 value_gradient(const Vec2& point, const Points& obstacles, const Vec2& goal,
                    const FieldParameters& parameters);

}  // namespace abcirl
