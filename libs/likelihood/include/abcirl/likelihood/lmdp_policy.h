#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// The LMDP's optimal stochastic policy as a demonstrator (docs/model.md 6): at each decision a
/// heading h drawn from pi(b_h | x) = exp(-v(b_h)) / sum_b exp(-v(b)), v = beta (alpha r_sigma
/// + (1 - alpha) g), by inversion of its cumulative sum with one portable uniform
/// (core/random.h). The model the likelihood baseline fits, so data from it are well specified
/// for that baseline, unlike the APF controller's. Use a fresh object per run.
class LmdpPolicy : public Policy {
 public:
  /// `beta` > 0 and finite, else std::invalid_argument. `seed` seeds the policy's generator.
  LmdpPolicy(FieldParameters parameters, double beta, std::uint64_t seed,
             FieldEvaluation field_evaluation = FieldEvaluation::kFast);
  Decision decide(const DecisionContext& context) override;

 private:
  FieldParameters parameters_;
  double beta_;
  std::mt19937_64 generator_;
  BoundaryFieldEvaluator evaluator_;
  BoundaryFields fields_;
  Eigen::VectorXd log_policy_;
};

}  // namespace abcirl
