#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/csv.h>
#include <abcirl/world/trajectory.h>
#include <gtest/gtest.h>

#include <map>

#include "support/test_support.h"

namespace abcirl {
namespace {

const std::vector<double> kGridSigmas = {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65,
                                         0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35};

TEST(BoundaryFields, ReferenceMatchesThePointwiseField) {
  const Points obstacles = generate_obstacle_set(2).positions;
  const Vec2 position(1.0, -2.0);
  const Vec2 goal(25.0, 25.0);
  BoundaryFieldEvaluator evaluator(kGridSigmas, FieldEvaluation::kReference);
  BoundaryFields fields;
  EXPECT_EQ(evaluator.evaluate(position, obstacles, goal, fields), 14LL * 360 * 120);
  for (int h : {1, 90, 181, 360}) {
    const Vec2 boundary = position + kStepLength * heading_vector(h);
    EXPECT_EQ(fields.attractive(h - 1), attractive_field(boundary, goal));
    EXPECT_EQ(fields.repulsive(h - 1, 5), repulsive_field(boundary, obstacles, 0.55));
  }
}

TEST(BoundaryFields, FastAgreesWithReferenceAndSkipsMostTerms) {
  BoundaryFieldEvaluator fast(kGridSigmas, FieldEvaluation::kFast);
  BoundaryFieldEvaluator reference(kGridSigmas, FieldEvaluation::kReference);
  const std::vector<Points> track = obstacle_track(generate_obstacle_set(4), 300);
  BoundaryFields a;
  BoundaryFields b;
  long long fast_terms = 0;
  long long reference_terms = 0;
  for (int t = 0; t < 300; t += 7) {
    const Vec2 position(-15.0 + 0.1 * t, 10.0 - 0.05 * t);
    fast_terms += fast.evaluate(position, track[t], Vec2(0, 0), a);
    reference_terms += reference.evaluate(position, track[t], Vec2(0, 0), b);
    EXPECT_EQ(a.attractive, b.attractive);
    for (Eigen::Index s = 0; s < a.repulsive.cols(); ++s) {
      // What is skipped is below 2^-60 of one obstacle's peak density, per obstacle.
      const double peak = 1.0 / std::sqrt(2 * M_PI * kGridSigmas[s] * kGridSigmas[s]);
      const double difference = (a.repulsive.col(s) - b.repulsive.col(s)).cwiseAbs().maxCoeff();
      EXPECT_LE(difference, 120 * peak * 1e-18 + 1e-14 * b.repulsive.col(s).maxCoeff())
          << "t " << t << " sigma " << kGridSigmas[s];
    }
  }
  EXPECT_LT(fast_terms * 10, reference_terms);  // about 17x fewer terms on this dense path
}

// The RL headings of every grid cell at transitions 184-188 of the fixture run (SPEC.md 4).
TEST(BoundaryFields, RlHeadingsReproduceTheAbcFixture) {
  const CsvTable transitions =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-transitions.csv"));
  const CsvTable obstacle_rows =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-obstacles-t180-199.csv"));
  std::map<int, std::vector<Vec2>> obstacles;
  for (const CsvRow& row : obstacle_rows.rows()) {
    obstacles[static_cast<int>(row.integer(0))].emplace_back(row.number(2), row.number(3));
  }
  const CsvTable abc =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-abc-t184-188.csv"));
  for (const FieldEvaluation mode : {FieldEvaluation::kFast, FieldEvaluation::kReference}) {
    BoundaryFieldEvaluator evaluator(kGridSigmas, mode);
    int last_t = -1;
    BoundaryFields fields;
    for (const CsvRow& row : abc.rows()) {
      const auto t = static_cast<int>(row.integer(0));
      if (t != last_t) {
        const CsvRow& step = transitions.rows()[static_cast<std::size_t>(t)];
        Points positions(2, static_cast<Eigen::Index>(obstacles[t].size()));
        for (std::size_t j = 0; j < obstacles[t].size(); ++j) {
          positions.col(static_cast<Eigen::Index>(j)) = obstacles[t][j];
        }
        evaluator.evaluate(Vec2(step.number(1), step.number(2)), positions,
                           Vec2(step.number(6), step.number(7)), fields);
        last_t = t;
      }
      const auto cell = static_cast<int>(row.integer(1));
      EXPECT_EQ(rl_heading(fields.repulsive.col(cell / 10), fields.attractive, row.number(3)),
                row.integer(4))
          << "t " << t << " cell " << cell;
    }
  }
}

}  // namespace
}  // namespace abcirl
