// The AVX-512 variants of the hot kernels (isa_dispatch.h) give the same bits as the build's
// own: the fields, the NLL with its derivatives in double and in single precision, and the
// policies of values. Skipped where the CPU or the build has no AVX-512 variant.

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/scan_data.h>
#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

// Restores the dispatch that follows the CPU when a test ends, whatever it asserted.
struct FollowTheCpu {
  ~FollowTheCpu() { use_baseline_variants(false); }
};

bool same_bits(const NllEvaluation& a, const NllEvaluation& b) {
  return std::memcmp(&a.nll, &b.nll, sizeof a.nll) == 0 &&
         std::memcmp(a.gradient.data(), b.gradient.data(), sizeof(double) * 2) == 0 &&
         std::memcmp(a.hessian.data(), b.hessian.data(), sizeof(double) * 4) == 0;
}

TEST(IsaVariants, FieldsAreTheSameBits) {
  if (!avx512_variants_available()) GTEST_SKIP() << "no AVX-512 variant on this CPU or build";
  const FollowTheCpu restore;
  const Trajectory run = testing::first_steps(60);
  // The study's sigmas, one far below them (std::exp2 terms) and a wide one.
  const BoundaryFieldEvaluator evaluator({0.01, 0.05, 0.35, 0.55, 0.95, 1.35, 3.0});
  BoundaryFields wide;
  BoundaryFields baseline;
  for (int t = 0; t < run.size(); ++t) {
    const Transition& step = run.transitions[static_cast<std::size_t>(t)];
    const Points& obstacles = run.obstacles[static_cast<std::size_t>(t)];
    use_baseline_variants(false);
    ASSERT_TRUE(cpu_runs_avx512_variant());
    const long long wide_terms = evaluator.evaluate(step.position, obstacles, step.goal, wide);
    use_baseline_variants(true);
    const long long terms = evaluator.evaluate(step.position, obstacles, step.goal, baseline);
    ASSERT_EQ(wide_terms, terms) << t;
    ASSERT_GT(terms, 0) << t;
    ASSERT_EQ(std::memcmp(wide.repulsive.data(), baseline.repulsive.data(),
                          sizeof(double) * static_cast<std::size_t>(baseline.repulsive.size())),
              0)
        << "step " << t;
  }
}

TEST(IsaVariants, LikelihoodInDoubleAndSingleIsTheSameBits) {
  if (!avx512_variants_available()) GTEST_SKIP() << "no AVX-512 variant on this CPU or build";
  const FollowTheCpu restore;
  const Trajectory run = testing::first_steps(200);
  const std::vector<int> steps = testing::spread_steps(200, run.size());
  LikelihoodData data(run, steps);
  ScanData scan(run, steps, nullptr, FieldEvaluation::kFast);
  const std::vector<int> columns = data.all_columns();
  for (const double sigma : {0.15, 0.55, 1.2}) {
    data.set_sigma(sigma);
    scan.set_sigma(sigma);
    // Weights from the uniform policy to the near-deterministic one, where most blocks drop.
    for (const double beta : {0.5, 40.0, 3000.0, 1e5}) {
      const LmdpWeights weights = lmdp_weights(0.7, beta);
      use_baseline_variants(false);
      const NllEvaluation wide = data.evaluate(weights, columns);
      const NllEvaluation wide_scan = scan.evaluate(weights, columns);
      use_baseline_variants(true);
      const NllEvaluation baseline = data.evaluate(weights, columns);
      const NllEvaluation baseline_scan = scan.evaluate(weights, columns);
      EXPECT_TRUE(same_bits(wide, baseline)) << "sigma " << sigma << ", beta " << beta;
      EXPECT_TRUE(same_bits(wide_scan, baseline_scan)) << "sigma " << sigma << ", beta " << beta;
    }
  }
}

TEST(IsaVariants, PoliciesOfValuesAreTheSameBits) {
  if (!avx512_variants_available()) GTEST_SKIP() << "no AVX-512 variant on this CPU or build";
  const FollowTheCpu restore;
  const Trajectory run = testing::first_steps(30);
  const BoundaryFieldEvaluator evaluator({0.55});
  BoundaryFields fields;
  for (int t = 0; t < run.size(); ++t) {
    const Transition& step = run.transitions[static_cast<std::size_t>(t)];
    evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(t)], step.goal,
                       fields);
    std::vector<double> values(kHeadingCount);
    double lowest = 1e300;
    for (int b = 0; b < kHeadingCount; ++b) {
      values[static_cast<std::size_t>(b)] =
          0.72 * fields.repulsive(b, 0) + 0.28 * fields.attractive(b);
      lowest = std::min(lowest, values[static_cast<std::size_t>(b)]);
    }
    for (const double beta : {1.0, 300.0, 8000.0}) {
      std::vector<double> wide_masses(kHeadingCount, 0.0);
      std::vector<double> masses(kHeadingCount, 0.0);
      use_baseline_variants(false);
      const double wide_sum = lmdp_log_sum_of_values(values.data(), lowest, beta);
      const double wide_added =
          lmdp_add_policy_of_values(values.data(), lowest, beta, 0.3, wide_masses.data());
      use_baseline_variants(true);
      const double sum = lmdp_log_sum_of_values(values.data(), lowest, beta);
      const double added =
          lmdp_add_policy_of_values(values.data(), lowest, beta, 0.3, masses.data());
      EXPECT_EQ(std::memcmp(&wide_sum, &sum, sizeof sum), 0) << t << " " << beta;
      EXPECT_EQ(std::memcmp(&wide_added, &added, sizeof added), 0) << t << " " << beta;
      EXPECT_EQ(std::memcmp(wide_masses.data(), masses.data(), sizeof(double) * kHeadingCount), 0)
          << t << " " << beta;
    }
  }
}

}  // namespace
}  // namespace abcirl
