#include <map>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/grid_schemes.h>
#include <abcirl/abc/inference.h>
#include <abcirl/abc/kernels.h>
#include <abcirl/core/csv.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// The fixture's transitions 180-199 with the obstacle positions recorded for them.
Trajectory fixture_trajectory() {
  const CsvTable transitions =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-transitions.csv"));
  const CsvTable obstacles =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-obstacles-t180-199.csv"));
  std::map<int, std::vector<Vec2>> by_step;
  for (const CsvRow& row : obstacles.rows()) {
    by_step[static_cast<int>(row.integer(0))].emplace_back(row.number(2), row.number(3));
  }
  Trajectory trajectory;
  for (const auto& [t, positions] : by_step) {
    const CsvRow& row = transitions.rows()[static_cast<std::size_t>(t)];
    Transition step;
    step.t = t;
    step.position = Vec2(row.number(1), row.number(2));
    step.heading = static_cast<int>(row.integer(3));
    step.next_position = Vec2(row.number(4), row.number(5));
    step.goal = Vec2(row.number(6), row.number(7));
    trajectory.transitions.push_back(step);
    Points points(2, static_cast<Eigen::Index>(positions.size()));
    for (std::size_t j = 0; j < positions.size(); ++j) {
      points.col(static_cast<Eigen::Index>(j)) = positions[j];
    }
    trajectory.obstacles.push_back(points);
  }
  return trajectory;
}

// docs/model.md 4: posteriors of transitions 184-188 for the three kernels, reproduced within 1e-12
// by both field evaluations.
TEST(FixturePosteriors, AllThreeKernelsReproduceTheFixture) {
  const Trajectory trajectory = fixture_trajectory();
  const GridPrior prior = GridPrior::study_grid();
  const CsvTable fixture =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-abc-t184-188.csv"));
  ASSERT_EQ(fixture.rows().size(), 5u * 140u);
  const ExponentialKernel exponential(10.0);
  const GaussianKernel gaussian;
  const GaussianVarianceKernel gaussian_variance;
  const std::vector<const Kernel*> kernels = {&exponential, &gaussian, &gaussian_variance};
  const std::vector<std::string> kernel_names = {"exponential", "gaussian", "gaussian-variance"};
  for (const FieldEvaluation mode : {FieldEvaluation::kFast, FieldEvaluation::kReference}) {
    const StepSimulator simulator(prior.support(), mode);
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
