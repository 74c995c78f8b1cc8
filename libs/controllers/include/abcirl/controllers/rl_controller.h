#pragma once

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// The RL (one-step LMDP) controller's heading (docs/model.md 3): the boundary state with the
/// largest desirability z = exp(-v), i.e. h* = argmin_h alpha r(b_h) + (1 - alpha) g(b_h); ties go
/// to the smallest h. `repulsive` is one column of BoundaryFields::repulsive.
int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha);

/// The same, also leaving the 360 values alpha r(b_h) + (1 - alpha) g(b_h) in `values` (row h - 1;
/// the minimum is values[h* - 1] exactly): for callers that score the same values further, such
/// as the per-step likelihood posterior (docs/model.md 6).
int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha, double* values);

/// The RL controller as a Policy, so it can also drive the world.
class RlController : public Policy {
 public:
  explicit RlController(FieldParameters parameters,
                        FieldEvaluation field_evaluation = FieldEvaluation::kFast);
  Decision decide(const DecisionContext& context) override;

 private:
  FieldParameters parameters_;
  BoundaryFieldEvaluator evaluator_;
  BoundaryFields fields_;
};

}  // namespace abcirl
