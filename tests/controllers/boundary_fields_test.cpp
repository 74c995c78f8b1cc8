#include <algorithm>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/csv.h>
#include <abcirl/world/simulation.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {
namespace {

const std::vector<double> kGridSigmas = {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65,
                                         0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35};
const std::vector<double> kGridAlphas = {0.05, 0.15, 0.25, 0.35, 0.45,
                                         0.55, 0.65, 0.75, 0.85, 0.95};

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

// evaluate_repulsive() is evaluate() without the attractive field, in both modes.
TEST(BoundaryFields, RepulsiveOnlyLeavesTheAttractiveFieldAlone) {
  const Points obstacles = generate_obstacle_set(3).positions;
  const Vec2 position(-3.0, 4.0);
  for (const FieldEvaluation field_evaluation :
       {FieldEvaluation::kFast, FieldEvaluation::kReference}) {
    const BoundaryFieldEvaluator evaluator({0.35, 1.15}, field_evaluation);
    BoundaryFields both;
    const long long terms = evaluator.evaluate(position, obstacles, Vec2(20.0, 0.0), both);
    BoundaryFields repulsive_only;
    repulsive_only.attractive = Eigen::VectorXd::Constant(kHeadingCount, -1.0);
    EXPECT_EQ(evaluator.evaluate_repulsive(position, obstacles, repulsive_only), terms);
    EXPECT_EQ(repulsive_only.repulsive, both.repulsive);
    EXPECT_EQ(repulsive_only.attractive, Eigen::VectorXd::Constant(kHeadingCount, -1.0));
  }
}

// The RL headings of every grid cell at transitions 184-188 of the fixture run (docs/model.md 4).
TEST(BoundaryFields, RlHeadingsReproduceTheAbcFixture) {
  const Trajectory fixture = testing::fixture_trajectory();
  const CsvTable abc =
      CsvTable::read(testing::data_path("fixtures/ai1-exp1-set1-abc-t184-188.csv"));
  for (const FieldEvaluation field_evaluation :
       {FieldEvaluation::kFast, FieldEvaluation::kReference}) {
    BoundaryFieldEvaluator evaluator(kGridSigmas, field_evaluation);
    int last_t = -1;
    BoundaryFields fields;
    for (const CsvRow& row : abc.rows()) {
      const auto t = static_cast<int>(row.integer(0));
      if (t != last_t) {
        const auto step =
            std::find_if(fixture.transitions.begin(), fixture.transitions.end(),
                         [t](const Transition& transition) { return transition.t == t; });
        ASSERT_NE(step, fixture.transitions.end()) << "t " << t;
        const auto k = static_cast<std::size_t>(step - fixture.transitions.begin());
        evaluator.evaluate(step->position, fixture.obstacles[k], step->goal, fields);
        last_t = t;
      }
      const auto cell = static_cast<int>(row.integer(1));
      EXPECT_EQ(rl_heading(fields.repulsive.col(cell / 10), fields.attractive, row.number(3)),
                row.integer(4))
          << "t " << t << " cell " << cell;
    }
  }
}

// The fast path's vectorised exp (boundary_fields.cpp) must stay within a few ulp of std::exp
// wherever the grid uses it: one obstacle swept from the robot's position out to the cutoff
// and beyond, for every grid sigma, against the reference's term-by-term std::exp.
TEST(BoundaryFields, FastTermsMatchStdExpToAFewUlp) {
  BoundaryFieldEvaluator fast(kGridSigmas, FieldEvaluation::kFast);
  BoundaryFieldEvaluator reference(kGridSigmas, FieldEvaluation::kReference);
  BoundaryFields a;
  BoundaryFields b;
  const Vec2 position(3.0, -4.0);
  for (double offset = 0.0; offset < 13.0; offset += 0.0173) {
    Points obstacle(2, 1);
    obstacle.col(0) = position + Vec2(offset, 0.3 * offset);
    fast.evaluate(position, obstacle, Vec2(0, 0), a);
    reference.evaluate(position, obstacle, Vec2(0, 0), b);
    for (Eigen::Index s = 0; s < a.repulsive.cols(); ++s) {
      const double peak = 1.0 / std::sqrt(2 * M_PI * kGridSigmas[s] * kGridSigmas[s]);
      for (Eigen::Index h = 0; h < a.repulsive.rows(); ++h) {
        // Skipped terms are below 2^-60 of the peak; kept ones within 4 ulp plus the rounding
        // of the exponent itself (|exponent| ulp of the term, at most 1e-16 of the peak).
        const double expected = b.repulsive(h, s);
        const double tolerance = 4 * std::numeric_limits<double>::epsilon() * expected +
                                 1e-16 * peak + std::ldexp(peak, -60);
        ASSERT_NEAR(a.repulsive(h, s), expected, tolerance)
            << "offset " << offset << " sigma " << kGridSigmas[s] << " heading " << h + 1;
      }
    }
  }
}

// Sigmas far below the grid's, and an infinite cutoff, take the std::exp2 fallback of the fast
// path (their far-side exponents leave the vectorised exp's domain); the result is the same.
TEST(BoundaryFields, FastFallsBackForTinySigmasAndNoCutoff) {
  const std::vector<double> sigmas = {0.001, 0.55};
  const Points obstacles = generate_obstacle_set(3).positions;
  // Heading 180's boundary state lies 0.001 from obstacle 7, so even sigma = 0.001 has a
  // sizeable term (and far-side terms that underflow).
  const Vec2 position = obstacles.col(7) + Vec2(kStepLength, 0.001);
  BoundaryFields reference_fields;
  BoundaryFieldEvaluator(sigmas, FieldEvaluation::kReference)
      .evaluate(position, obstacles, Vec2(0, 0), reference_fields);
  for (const double cutoff : {kDefaultCutoffExponent, std::numeric_limits<double>::infinity()}) {
    BoundaryFields fields;
    const long long terms = BoundaryFieldEvaluator(sigmas, FieldEvaluation::kFast, cutoff)
                                .evaluate(position, obstacles, Vec2(0, 0), fields);
    if (std::isinf(cutoff)) {
      EXPECT_EQ(terms, 2LL * 360 * 120);
    }
    for (Eigen::Index s = 0; s < 2; ++s) {
      const double peak = 1.0 / std::sqrt(2 * M_PI * sigmas[s] * sigmas[s]);
      const double scale = reference_fields.repulsive.col(s).cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 1e-3 * peak);
      EXPECT_LE((fields.repulsive.col(s) - reference_fields.repulsive.col(s)).cwiseAbs().maxCoeff(),
                1e-14 * scale + 1e-16 * peak)
          << "cutoff " << cutoff << " sigma " << sigmas[s];
    }
  }
  EXPECT_THROW(BoundaryFieldEvaluator(sigmas, FieldEvaluation::kFast, 0.0), std::invalid_argument);
}

// What ABC consumes is the RL heading of each grid cell (docs/model.md 4), so the fast path must
// pick the reference's heading on (practically) every (step, cell) pair of realistic runs: three
// whole 2000-step runs of different AIs and obstacle sets. The reference costs about 10 ms a
// step (Release), so every 20th step of each run is compared (300 steps, 42,000 pairs), spread
// over the whole run. The two paths differ by a few ulp plus terms below 2^-60 of a peak, so
// a disagreement needs a near-exact tie between two headings.
TEST(BoundaryFields, FastAndReferenceAgreeOnRlHeadingsOverWholeRuns) {
  struct Run {
    FieldParameters ai;
    std::uint64_t obstacle_set;
  };
  const Run runs[] = {{{0.55, 0.72}, 1}, {{1.40, 0.75}, 2}, {{0.62, 0.98}, 3}};
  constexpr int kStride = 20;
  const BoundaryFieldEvaluator fast(kGridSigmas, FieldEvaluation::kFast);
  const BoundaryFieldEvaluator reference(kGridSigmas, FieldEvaluation::kReference);
  BoundaryFields fast_fields;
  BoundaryFields reference_fields;
  long long pairs = 0;
  long long disagreements = 0;
  std::ostringstream listing;  // every disagreement, shown if there are too many
  for (const Run& run : runs) {
    ApfController controller(run.ai);
    const Trajectory trajectory =
        simulate(WorldOptions{}, generate_obstacle_set(run.obstacle_set), controller);
    ASSERT_EQ(trajectory.size(), 2000) << "obstacle set " << run.obstacle_set;
    for (int k = 0; k < trajectory.size(); k += kStride) {
      const Transition& step = trajectory.transitions[static_cast<std::size_t>(k)];
      const Points& obstacles = trajectory.obstacles[static_cast<std::size_t>(k)];
      fast.evaluate(step.position, obstacles, step.goal, fast_fields);
      reference.evaluate(step.position, obstacles, step.goal, reference_fields);
      for (Eigen::Index s = 0; s < fast_fields.repulsive.cols(); ++s) {
        for (const double alpha : kGridAlphas) {
          const int expected =
              rl_heading(reference_fields.repulsive.col(s), reference_fields.attractive, alpha);
          const int actual =
              rl_heading(fast_fields.repulsive.col(s), fast_fields.attractive, alpha);
          if (actual != expected) {
            ++disagreements;
            listing << "\n  obstacle set " << run.obstacle_set << " step " << k << " sigma "
                    << kGridSigmas[s] << " alpha " << alpha << ": fast " << actual << ", reference "
                    << expected;
          }
          ++pairs;
        }
      }
    }
  }
  EXPECT_EQ(pairs, 3LL * (2000 / kStride) * 140);
  EXPECT_LE(disagreements * 10000, pairs) << disagreements << " of " << pairs << listing.str();
}

}  // namespace
}  // namespace abcirl
