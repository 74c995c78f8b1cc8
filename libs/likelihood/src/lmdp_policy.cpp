#include <cmath>
#include <stdexcept>

#include <abcirl/core/random.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/lmdp_policy.h>

namespace abcirl {

LmdpPolicy::LmdpPolicy(FieldParameters parameters, double beta, std::uint64_t seed,
                       FieldEvaluation field_evaluation)
    : parameters_(parameters),
      beta_(beta),
      generator_(seed),
      evaluator_({parameters.sigma}, field_evaluation) {
  if (!(beta_ > 0.0) || !std::isfinite(beta_)) {
    throw std::invalid_argument("LmdpPolicy: beta must be > 0 and finite");
  }
}

Decision LmdpPolicy::decide(const DecisionContext& context) {
  evaluator_.evaluate(context.position, context.obstacles, context.goal, fields_);
  lmdp_log_policy(fields_.repulsive.col(0), fields_.attractive,
                  lmdp_weights(parameters_.alpha, beta_), log_policy_);
  const double u = portable_uniform(generator_);
  double cumulative = 0.0;
  int heading = static_cast<int>(log_policy_.size());  // rounding can leave the sum below u
  for (Eigen::Index h = 0; h < log_policy_.size(); ++h) {
    cumulative += std::exp(log_policy_(h));
    if (u < cumulative) {
      heading = static_cast<int>(h) + 1;
      break;
    }
  }
  return {heading, ControllerRole::kPrimary};
}

}  // namespace abcirl
