#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/inference.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/csv.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// docs/model.md 4: posteriors of transitions 184-188 for the three kernels, reproduced within 1e-12
// by both field evaluations.
TEST(FixturePosteriors, AllThreeKernelsReproduceTheFixture) {
  const Trajectory trajectory = testing::fixture_trajectory();
  const GridPrior prior = GridPrior::study_grid();
  const CsvTable fixture =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-abc-t184-188.csv"));
  ASSERT_EQ(fixture.rows().size(), 5u * 140u);
  const ExponentialKernel exponential(10.0);
  const GaussianKernel gaussian;
  const GaussianVarianceKernel gaussian_variance;
  const std::vector<const Kernel*> kernels = {&exponential, &gaussian, &gaussian_variance};
  const std::vector<std::string> kernel_names = {"exponential", "gaussian", "gaussian-variance"};
  for (const FieldEvaluation field_evaluation :
       {FieldEvaluation::kFast, FieldEvaluation::kReference}) {
    const StepSimulator simulator(prior.support(), field_evaluation);
    for (int t = 184; t <= 188; ++t) {
      StepEvidence evidence;
      simulator.evaluate(trajectory, t - 180, evidence);
      ASSERT_EQ(evidence.transition->t, t);
      for (std::size_t k = 0; k < kernels.size(); ++k) {
        Eigen::VectorXd log_posterior;
        kernels[k]->log_weights(evidence.distances, log_posterior);
        normalise_log_weights(log_posterior);
        for (int cell = 0; cell < 140; ++cell) {
          const CsvRow& row = fixture.rows()[static_cast<std::size_t>((t - 184) * 140 + cell)];
          ASSERT_EQ(row.integer(0), t);
          ASSERT_EQ(row.integer(1), cell);
          EXPECT_EQ(prior.support()[cell].sigma, row.number(2));
          EXPECT_EQ(prior.support()[cell].alpha, row.number(3));
          EXPECT_EQ(evidence.headings[cell], row.integer(4)) << "t " << t << " cell " << cell;
          EXPECT_TRUE(testing::near(evidence.distances(cell), row.number(5), 1e-12));
          EXPECT_TRUE(testing::near(std::exp(log_posterior(cell)), row.number(6 + k), 1e-12))
              << "t " << t << " cell " << cell << " kernel " << kernel_names[k];
        }
      }
    }
  }
}

}  // namespace
}  // namespace abcirl
