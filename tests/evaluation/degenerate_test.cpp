// Degenerate inputs must give finite results or an explicit n/a with a note, never NaN or
// infinity in a result file (docs/model.md 4 and 5; docs/formats.md, n/a).
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::vector<std::string> kGridMethods = {"grid/exponential", "grid/gaussian",
                                               "grid/gaussian-variance"};

// Every method's results for `run`, as `abcirl` computes them.
std::vector<MethodResults> analyse(const Trajectory& run,
                                   const std::vector<std::string>& methods = kGridMethods) {
  register_builtin_methods();
  std::vector<std::unique_ptr<Scheme>> schemes;
  std::vector<std::string> labels;
  for (const std::string& method : methods) {
    const MethodSpec spec = SchemeRegistry::instance().parse(method, "test");
    schemes.push_back(SchemeRegistry::instance().create(spec));
    labels.push_back(spec.label());
  }
  RunAnalysis analysis(run, labels);
  const GridPrior prior = GridPrior::study_grid();
  run_inference(run, prior, schemes, FieldEvaluation::kFast, analysis);
  return analysis.finish();
}

struct Tables {
  std::string r2, epsilon, entropy, estimates, steps;
  std::string all() const { return r2 + epsilon + entropy + estimates + steps; }
};

Tables tables_of(const std::vector<MethodResults>& results) {
  const RunLabel label{"degenerate", "1", "1"};
  std::ostringstream r2, epsilon, entropy, estimates, steps;
  write_r2_table(r2, label, results, true);
  write_epsilon_table(epsilon, label, results, true);
  write_entropy_table(entropy, label, results, true);
  write_estimates_table(estimates, label, RunTruth{{0.55, 0.72}, FieldParameters{0.55, 1.0}},
                        results, {}, true);
  for (const MethodResults& method : results) write_steps_table(steps, method);
  return {r2.str(), epsilon.str(), entropy.str(), estimates.str(), steps.str()};
}

// No cell spells a non-finite number: std::to_chars would write "nan", "inf" or "-inf".
void expect_no_non_finite_text(const std::string& text) {
  EXPECT_THAT(text, Not(HasSubstr("nan")));
  EXPECT_THAT(text, Not(HasSubstr("inf")));
}

TEST(Degenerate, ZeroVarianceDistancesGiveAUniformFinitePosterior) {
  register_builtin_methods();
  const double spacing = std::nextafter(0.1, 1.0) - 0.1;
  for (const std::string name : {"gaussian", "gaussian-variance", "exponential"}) {
    const std::unique_ptr<Kernel> kernel = KernelRegistry::instance().create(name, "test");
    for (const double distance : {0.0, 0.13, 0.26}) {
      // Every cell predicts the same point: s = 0 for the Gaussian kernels (docs/model.md 4).
      const Eigen::VectorXd distances = Eigen::VectorXd::Constant(140, distance);
      Eigen::VectorXd log_weights;
      kernel->log_weights(distances, log_weights);
      normalise_log_weights(log_weights);
      ASSERT_EQ(log_weights.size(), 140);
      ASSERT_TRUE(log_weights.allFinite()) << name;
      for (Eigen::Index i = 0; i < 140; ++i) {
        EXPECT_TRUE(testing::near(log_weights(i), -std::log(140.0), 1e-13)) << name << " " << i;
      }
      EXPECT_TRUE(testing::near(entropy_bits(log_weights), std::log2(140.0), 1e-12)) << name;
    }
    // Nearly zero variance (distances one ulp apart): s is about 1e-17, so d^2 / s is about
    // -1e15; the posterior must still be finite and normalised.
    Eigen::VectorXd distances = Eigen::VectorXd::Constant(140, 0.1);
    for (Eigen::Index i = 0; i < 140; i += 2) distances(i) += spacing;
    Eigen::VectorXd log_weights;
    kernel->log_weights(distances, log_weights);
    normalise_log_weights(log_weights);
    EXPECT_FALSE(log_weights.hasNaN()) << name;
    EXPECT_TRUE(testing::near(log_weights.array().exp().sum(), 1.0, 1e-12)) << name;
    EXPECT_TRUE(std::isfinite(entropy_bits(log_weights))) << name;
  }
}

TEST(Degenerate, RSquaredOfTooFewStepsIsNaWithANote) {
  const std::vector<Vec2> none;
  const std::vector<Vec2> one = {{0.13, 0.0}};
  for (const Measured& r2 : {r_squared(none, none), r_squared(one, one)}) {
    EXPECT_FALSE(r2.exists());
    EXPECT_EQ(r2.note, "fewer than 2 steps");
    EXPECT_EQ(cell(r2), "n/a");  // what the table writes
  }
}

TEST(Degenerate, RSquaredOfIdenticalObservationsIsNaWithANote) {
  const Vec2 step = kStepLength * heading_vector(180);
  const std::vector<Vec2> same(25, step);
  std::vector<Vec2> other(25, kStepLength * heading_vector(90));
  const Measured r2 = r_squared(same, other);
  EXPECT_FALSE(r2.exists());
  EXPECT_THAT(r2.note, HasSubstr("zero spread"));
  EXPECT_EQ(cell(r2), "n/a");
}

// A run in which every decision is the same heading from the same point: every cell predicts
// the observed step (all distances 0, a uniform posterior under every kernel) and the
// observations have zero spread, so every R-squared is n/a with its note.
TEST(Degenerate, ARunOfIdenticalStepsGivesUniformPosteriorsAndNaRSquared) {
  Trajectory run;
  const Vec2 start(25.0, 0.0);
  Points far_away(2, 1);
  far_away << -1e4, -1e4;  // no repulsion at all: every cell heads for the goal
  for (int t = 0; t < 30; ++t) {
    Transition step;
    step.t = t;
    step.position = start;
    step.heading = 180;
    step.next_position = start + kStepLength * heading_vector(180);
    step.goal = Vec2(0.0, 0.0);
    run.transitions.push_back(step);
    run.obstacles.push_back(far_away);
  }
  const std::vector<MethodResults> results = analyse(run);
  ASSERT_EQ(results.size(), kGridMethods.size());
  for (const MethodResults& method : results) {
    for (const StepRecord& step : method.steps) {
      EXPECT_TRUE(testing::near(step.entropy, std::log2(140.0), 1e-12)) << method.method;
      EXPECT_TRUE(testing::near(step.p_eps0, 1.0, 1e-12)) << method.method;
    }
    const SubsetMetrics& all = method.subsets[static_cast<std::size_t>(Subset::kAll)];
    EXPECT_EQ(all.n_steps, 30);
    EXPECT_EQ(all.near_max_share, 1.0);
    for (const Predictor predictor : kPredictors) {
      const auto p = static_cast<std::size_t>(predictor);
      EXPECT_FALSE(all.r2[p].exists()) << method.method << " " << to_string(predictor);
      EXPECT_THAT(all.r2[p].note, HasSubstr("zero spread"));
      EXPECT_FALSE(all.r2_positions[p].exists());
    }
  }
  const Tables tables = tables_of(results);
  EXPECT_THAT(tables.r2,
              HasSubstr("grid/gaussian,all,map,30,n/a,n/a,observations have zero spread"));
  EXPECT_THAT(tables.r2, HasSubstr(",all,one-step-ahead,29,n/a,n/a,"));
  expect_no_non_finite_text(tables.all());
}

// Experiment 2 or 3 with a secondary controller that never takes over: the secondary subset is
// empty, so it has no rows in epsilon.csv, entropy.csv or estimates.csv, and n/a rows with the
// note in r2.csv.
TEST(Degenerate, ASecondaryThatNeverEngagesGivesAnEmptySecondarySubset) {
  WorldOptions world;
  world.max_transitions = 80;
  SwitchingOptions never;
  never.trigger_distance = 1e-12;  // no obstacle ever comes this close
  SwitchingController controller({0.55, 0.72}, {0.55, 1.0}, never);
  const Trajectory run = simulate(world, generate_obstacle_set(1), controller);
  EXPECT_EQ(summarize(run, world).primary_share, 1.0);

  const std::vector<MethodResults> results = analyse(run);
  for (const MethodResults& method : results) {
    const SubsetMetrics& secondary = method.subsets[static_cast<std::size_t>(Subset::kSecondary)];
    EXPECT_EQ(secondary.n_steps, 0);
    for (const Predictor predictor : kPredictors) {
      EXPECT_EQ(secondary.r2[static_cast<std::size_t>(predictor)].note, "fewer than 2 steps");
    }
    EXPECT_TRUE(method.subsets[static_cast<std::size_t>(Subset::kPrimary)].r2[0].exists());
  }
  const Tables tables = tables_of(results);
  EXPECT_THAT(tables.epsilon, Not(HasSubstr(",secondary,")));
  EXPECT_THAT(tables.entropy, Not(HasSubstr(",secondary,")));
  EXPECT_THAT(tables.estimates, Not(HasSubstr(",secondary,")));
  EXPECT_THAT(tables.epsilon, HasSubstr(",primary,80,"));
  for (const std::string method : {"grid/exponential:gamma=10", "grid/gaussian"}) {
    for (const std::string predictor : {"map", "predictive-mode", "one-step-ahead"}) {
      EXPECT_THAT(tables.r2, HasSubstr(method + ",secondary," + predictor +
                                       ",0,n/a,n/a,fewer than 2 steps\n"));
    }
  }
  expect_no_non_finite_text(tables.all());
}

}  // namespace
}  // namespace abcirl
