#include <algorithm>
#include <array>

#include <abcirl/controllers/rl_controller.h>

namespace abcirl {

int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha) {
  alignas(64) std::array<double, kHeadingCount> values;
  return rl_heading(repulsive, attractive, alpha, values.data());
}

int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha, double* __restrict values) {
  // Instead of a scalar running argmin, which serialises on its comparison and was the larger
  // part of an ABC step (docs/performance.md): one vectorised pass forms the values
  // alpha r + (1 - alpha) g (rounded as everywhere else, docs/model.md 3) and their minimum in 8
  // lanes with a plain select (a std::min reduction is not vectorised without
  // -ffinite-math-only; a minimum is exact in any order); then a short search finds the first
  // heading that attains it (ties go to the smallest h, as a running argmin's would).
  constexpr int kLanes = 8;
  static_assert(kHeadingCount % kLanes == 0);
  const double* __restrict r = repulsive.data();
  const double* __restrict g = attractive.data();
  const double beta = 1.0 - alpha;
  alignas(64) std::array<double, kLanes> partial;
#pragma omp simd
  for (int lane = 0; lane < kLanes; ++lane) {
    values[lane] = alpha * r[lane] + beta * g[lane];
    partial[lane] = values[lane];
  }
  for (int k = kLanes; k < kHeadingCount; k += kLanes) {
#pragma omp simd
    for (int lane = 0; lane < kLanes; ++lane) {
      const double value = alpha * r[k + lane] + beta * g[k + lane];
      values[k + lane] = value;
      partial[lane] = value < partial[lane] ? value : partial[lane];
    }
  }
  double lowest = partial[0];
  for (int lane = 1; lane < kLanes; ++lane) lowest = std::min(lowest, partial[lane]);
  // Only the lanes that hold the minimum can hold its first heading, and each is searched
  // along its own headings (45, not up to 360).
  int first = kHeadingCount;
  for (int lane = 0; lane < kLanes; ++lane) {
    if (partial[lane] != lowest) continue;
    for (int k = lane; k < first; k += kLanes) {
      if (values[k] == lowest) {
        first = k;
        break;
      }
    }
  }
  return first + 1;
}

RlController::RlController(FieldParameters parameters, FieldEvaluation field_evaluation)
    : parameters_(parameters), evaluator_({parameters.sigma}, field_evaluation) {}

Decision RlController::decide(const DecisionContext& context) {
  evaluator_.evaluate(context.position, context.obstacles, context.goal, fields_);
  return {rl_heading(fields_.repulsive.col(0), fields_.attractive, parameters_.alpha),
          ControllerRole::kPrimary};
}

}  // namespace abcirl
