#include <abcirl/controllers/rl_controller.h>

namespace abcirl {

int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha) {
  int best = 0;
  double best_value = alpha * repulsive(0) + (1.0 - alpha) * attractive(0);
  for (int k = 1; k < kHeadingCount; ++k) {
    const double v = alpha * repulsive(k) + (1.0 - alpha) * attractive(k);
    if (v < best_value) {  // strict: ties keep the smallest heading
      best_value = v;
      best = k;
    }
  }
  return best + 1;
}

RlController::RlController(FieldParameters parameters, FieldEvaluation mode)
    : parameters_(parameters), evaluator_({parameters.sigma}, mode) {}

Decision RlController::decide(const DecisionContext& context) {
  evaluator_.evaluate(context.position, context.obstacles, context.goal, fields_);
  return {rl_heading(fields_.repulsive.col(0), fields_.attractive, parameters_.alpha),
          ControllerRole::kPrimary};
}

}  // namespace abcirl
