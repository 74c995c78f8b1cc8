#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/kernels.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/evaluation/tables.h>

namespace abcirl {
namespace {

TEST(HeadingPredictive, SmoothedLogScoreOfHitsAndMisses) {
  const HeadingPredictive point = HeadingPredictive::point(90);
  EXPECT_EQ(point.mode(), 90);
  EXPECT_DOUBLE_EQ(point.log_score(90), std::log(1.0 - kPredictiveFloor + kPredictiveFloor / 360));
  EXPECT_DOUBLE_EQ(point.log_score(91), std::log(kPredictiveFloor / 360));
  // Two cells on heading 10, one on 20: mass 2/3 and 1/3; the mode is the heavier heading.
  const Eigen::VectorXd probability = Eigen::VectorXd::Constant(3, 1.0 / 3.0);
  const std::vector<int> headings = {20, 10, 10};
  const HeadingPredictive spread(probability, headings);
  EXPECT_EQ(spread.mode(), 10);
  EXPECT_NEAR(spread.log_score(20),
              std::log((1.0 - kPredictiveFloor) / 3.0 + kPredictiveFloor / 360), 1e-15);
}

TEST(GaussianKernels, BandwidthMultipleScalesTheWidth) {
  const Eigen::VectorXd d = (Eigen::VectorXd(4) << 0.0, 0.1, 0.2, 0.26).finished();
  const double s = population_standard_deviation(d);
  Eigen::VectorXd out;
  GaussianKernel(2.0).log_weights(d, out);
  EXPECT_NEAR(out(2), -0.04 / (2.0 * s), 1e-15);
  GaussianVarianceKernel(0.5).log_weights(d, out);
  EXPECT_NEAR(out(3), -0.26 * 0.26 / (2.0 * 0.25 * s * s), 1e-14);
  // The study's kernels keep their labels; a bandwidth appears in the label only when given.
  register_builtin_methods();
  const SchemeRegistry& registry = SchemeRegistry::instance();
  EXPECT_EQ(registry.parse("grid/gaussian", "test").label(), "grid/gaussian");
  EXPECT_EQ(registry.parse("grid/gaussian:bandwidth=0.25", "test").label(),
            "grid/gaussian:bandwidth=0.25");
  EXPECT_EQ(registry.parse("grid/gaussian-variance:bandwidth=4", "test").label(),
            "grid/gaussian-variance:bandwidth=4");
}

// The out-of-sample predictive of step t is step t - 1's posterior pushed through step t's RL
// headings; the in-sample score uses step t's own posterior, so it can only be better for a
// kernel that sharpens on the observed step.
TEST(RunAnalysis, OutOfSampleScoresUseThePreviousPosterior) {
  WorldOptions options;
  options.max_transitions = 80;
  ApfController controller({0.55, 0.72});
  const Trajectory run = simulate(options, generate_obstacle_set(2), controller);
  register_builtin_methods();
  const MethodSpec method_spec =
      SchemeRegistry::instance().parse("grid/exponential:gamma=100", "test");
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(SchemeRegistry::instance().create(method_spec));
  AnalysisOptions analysis_options;
  analysis_options.true_primary = FieldParameters{0.55, 0.72};
  analysis_options.keep_posteriors = true;
  RunAnalysis analysis(run, {method_spec.label()}, analysis_options);
  const GridPrior prior = GridPrior::study_grid();
  run_inference(run, prior, schemes, FieldEvaluation::kFast, analysis);
  const std::vector<MethodResults> results = analysis.finish();
  const MethodResults& method = results.front();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  StepEvidence evidence;
  double sum = 0.0;
  for (int k = 1; k < run.size(); ++k) {
    simulator.evaluate(run, k, evidence);
    const HeadingPredictive predictive(method.posteriors[static_cast<std::size_t>(k - 1)],
                                       evidence.headings);
    const double expected =
        predictive.log_score(run.transitions[static_cast<std::size_t>(k)].heading);
    EXPECT_NEAR(method.steps[static_cast<std::size_t>(k)].predictive_log_score, expected, 1e-6);
    sum += expected;
  }
  const SubsetMetrics& all = method.subsets[0];
  EXPECT_EQ(all.predictive.n, run.size() - 1);
  EXPECT_NEAR(all.predictive.log_score, sum, 1e-4);
  EXPECT_GT(all.in_sample_log_score, all.predictive.log_score);
  ASSERT_EQ(analysis.baselines().size(), 2u);
  EXPECT_EQ(analysis.baselines()[0].name, "uniform-prior");
  EXPECT_EQ(analysis.baselines()[1].subsets[0].n, run.size() - 1);

  std::ostringstream table;
  write_scores_table(table, {"e", "1", "1"}, results, analysis.baselines(), true);
  EXPECT_NE(table.str().find("e,1,1,true-theta,all,79,"), std::string::npos);
  EXPECT_EQ(table.str().find(",secondary,"), std::string::npos);  // no steps: no row
}

}  // namespace
}  // namespace abcirl
