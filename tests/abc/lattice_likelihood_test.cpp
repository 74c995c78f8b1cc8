#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/heading_envelope.h>
#include <abcirl/abc/lattice_likelihood.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/random.h>

namespace abcirl {
namespace {

const Trajectory& apf_run() {
  static const Trajectory run = [] {
    WorldOptions options;
    options.max_transitions = 300;
    ApfController controller({0.55, 0.72});
    return simulate(options, generate_obstacle_set(1), controller);
  }();
  return run;
}

int heading_in(const std::vector<HeadingPiece>& pieces, double alpha) {
  for (std::size_t k = 0; k + 1 < pieces.size(); ++k) {
    if (alpha < pieces[k].alpha_end) return pieces[k].heading;
  }
  return pieces.back().heading;
}

TEST(HeadingEnvelope, AgreesWithTheRlControllerAtRandomAlphasOnRealisticFields) {
  const BoundaryFieldEvaluator evaluator({0.1, 0.3, 0.55, 1.0, 1.4});
  BoundaryFields fields;
  HeadingEnvelope envelope;
  std::vector<HeadingPiece> pieces;
  std::mt19937_64 generator(5);
  long long checks = 0;
  long long mismatches = 0;
  long long total_pieces = 0;
  const Trajectory& run = apf_run();
  for (int t = 0; t < run.size(); t += 3) {
    const Transition& step = run.transitions[static_cast<std::size_t>(t)];
    evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(t)], step.goal,
                       fields);
    for (Eigen::Index c = 0; c < fields.repulsive.cols(); ++c) {
      envelope.compute(fields.repulsive.col(c), fields.attractive, 0.0, 1.0, pieces);
      total_pieces += static_cast<long long>(pieces.size());
      // Ordered, inside the interval, the last ending at its top, neighbours different.
      ASSERT_DOUBLE_EQ(pieces.back().alpha_end, 1.0);
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        ASSERT_GE(pieces[k].heading, 1);
        ASSERT_LE(pieces[k].heading, 360);
        if (k == 0) continue;
        ASSERT_LT(pieces[k - 1].alpha_end, pieces[k].alpha_end);
        ASSERT_NE(pieces[k - 1].heading, pieces[k].heading);
      }
      for (int k = 0; k < 40; ++k) {
        const double alpha = portable_uniform(generator);
        ++checks;
        if (heading_in(pieces, alpha) !=
            rl_heading(fields.repulsive.col(c), fields.attractive, alpha)) {
          ++mismatches;
        }
      }
    }
  }
  // 20,000 draws; a mismatch can only fall within rounding of a crossing.
  EXPECT_EQ(checks, 100 * 5 * 40);
  EXPECT_LE(mismatches, 1) << mismatches << " of " << checks;
  EXPECT_GT(total_pieces, 500 * 2);  // the heading does change with alpha on these steps
}

TEST(HeadingEnvelope, ASubIntervalGivesTheSameHeadingsAndNoRepulsionGivesOnePiece) {
  const Trajectory& run = apf_run();
  const Transition& step = run.transitions[40];
  const BoundaryFieldEvaluator evaluator({0.8});
  BoundaryFields fields;
  evaluator.evaluate(step.position, run.obstacles[40], step.goal, fields);
  const auto whole = rl_headings_over_alpha(fields.repulsive.col(0), fields.attractive, 0.0, 1.0);
  const auto part = rl_headings_over_alpha(fields.repulsive.col(0), fields.attractive, 0.3, 0.7);
  EXPECT_DOUBLE_EQ(part.back().alpha_end, 0.7);
  for (int k = 0; k <= 400; ++k) {
    const double alpha = 0.3 + 0.001 * k;
    EXPECT_EQ(heading_in(part, alpha), heading_in(whole, alpha)) << alpha;
  }
  // Far from every obstacle the field is zero, and every alpha below 1 heads for the goal.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(360);
  const auto alone = rl_headings_over_alpha(zero, fields.attractive, 0.0, 1.0);
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_EQ(alone.front().heading, rl_heading(zero, fields.attractive, 0.5));
}

TEST(LatticeLikelihood, NestedLevelsReadSigmaWithinHalfASpacing) {
  const ExponentialKernel kernel(10.0);
  const UniformPrior box(0.05, 1.4, 0.0, 1.0);
  const LatticeLikelihood lattice(apf_run(), kernel, box, FieldEvaluation::kFast);
  EXPECT_EQ(lattice.points(), kLatticeBaseIntervals * (1 << kLatticeFinestLevel) + 1);
  EXPECT_NEAR(lattice.sigma(0), 0.05, 1e-15);
  EXPECT_NEAR(lattice.sigma(lattice.points() - 1), 1.4, 1e-12);
  std::mt19937_64 generator(9);
  for (int level = 0; level <= kLatticeFinestLevel; ++level) {
    if (level > 0) {
      EXPECT_DOUBLE_EQ(lattice.spacing(level - 1), 2.0 * lattice.spacing(level));
    }
    const int stride = 1 << (kLatticeFinestLevel - level);
    for (int k = 0; k < 200; ++k) {
      const double sigma = 0.05 + 1.35 * portable_uniform(generator);
      const int point = lattice.point(sigma, level);
      ASSERT_EQ(point % stride, 0);  // a point of this level, as a finest-level index
      EXPECT_LE(std::abs(std::log(sigma) - std::log(lattice.sigma(point))),
                0.5 * lattice.spacing(level) + 1e-12);
    }
  }
}

TEST(LatticeLikelihood, IsTheSumOfTheKernelsLogWeightsOfTheRlHeadingAtTheLatticeSigma) {
  const Trajectory& run = apf_run();
  const ExponentialKernel kernel(10.0);
  const UniformPrior box(0.05, 1.4, 0.0, 1.0);
  LatticeLikelihood lattice(run, kernel, box, FieldEvaluation::kFast);
  const std::vector<int> points = {lattice.point(0.3, 3), lattice.point(0.55, 5),
                                   lattice.point(1.2, 8)};
  lattice.extend(points, 120);
  EXPECT_EQ(lattice.field_columns(), 3 * 120);
  lattice.extend(points, 120);  // nothing new
  lattice.extend({points.data(), 1}, 150);
  EXPECT_EQ(lattice.field_columns(), 3 * 120 + 30);
  EXPECT_EQ(lattice.steps_at(points[0]), 150);
  EXPECT_EQ(lattice.steps_at(points[1]), 120);
  std::mt19937_64 generator(2);
  for (const int point : points) {
    const BoundaryFieldEvaluator evaluator({lattice.sigma(point)});
    BoundaryFields fields;
    for (int k = 0; k < 5; ++k) {
      const double alpha = portable_uniform(generator);
      double direct = 0.0;
      for (int t = 0; t < 120; ++t) {
        const Transition& step = run.transitions[static_cast<std::size_t>(t)];
        evaluator.evaluate(step.position, run.obstacles[static_cast<std::size_t>(t)], step.goal,
                           fields);
        const int heading = rl_heading(fields.repulsive.col(0), fields.attractive, alpha);
        EXPECT_EQ(lattice.heading(point, alpha, t), heading);
        direct -= 10.0 * predicted_distance(step, heading);
      }
      EXPECT_NEAR(lattice.log_likelihood(point, alpha, 120), direct, 1e-9 * std::abs(direct));
    }
  }
}

TEST(LatticeLikelihood, AScaleKernelReadsTheStepsReferenceDistancesBesideTheParticles) {
  const Trajectory& run = apf_run();
  const GaussianKernel kernel;
  const UniformPrior box(0.05, 1.4, 0.0, 1.0);
  LatticeLikelihood lattice(run, kernel, box, FieldEvaluation::kFast);
  const Eigen::VectorXd reference = Eigen::VectorXd::LinSpaced(140, 0.0, 0.26);
  lattice.set_reference(0, reference);
  const int point = lattice.point(0.7, 4);
  lattice.extend({&point, 1}, 1);
  const int heading = lattice.heading(point, 0.6, 0);
  Eigen::VectorXd distances(141);
  distances.head(140) = reference;
  distances(140) = predicted_distance(run.transitions[0], heading);
  Eigen::VectorXd weights;
  kernel.log_weights(distances, weights);
  EXPECT_DOUBLE_EQ(lattice.step_log_weight(point, 0.6, 0), weights(140));
}

}  // namespace
}  // namespace abcirl
