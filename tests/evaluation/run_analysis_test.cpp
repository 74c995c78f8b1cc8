#include <sstream>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/tables.h>

namespace abcirl {
namespace {

TEST(RunAnalysis, SubsetsWithoutStepsAreMissingNotNan) {
  WorldOptions options;
  options.max_transitions = 60;
  ApfController controller({0.55, 0.72});
  const Trajectory run = simulate(options, generate_obstacle_set(1), controller);
  register_builtin_methods();
  std::vector<std::unique_ptr<Scheme>> schemes;
  const MethodSpec method = SchemeRegistry::instance().parse("grid/exponential", "test");
  schemes.push_back(SchemeRegistry::instance().create(method));
  RunAnalysis analysis(run, {method.label()});
  const GridPrior prior = GridPrior::study_grid();
  run_inference(run, prior, schemes, FieldEvaluation::kFast, analysis);
  const std::vector<MethodResults> results = analysis.finish();
  ASSERT_EQ(results.size(), 1u);
  const SubsetMetrics& all = results[0].subsets[0];
  const SubsetMetrics& secondary = results[0].subsets[2];
  EXPECT_EQ(all.n_steps, 60);
  EXPECT_EQ(all.predictor_steps[2], 59);  // one-step-ahead starts at t = 1
  EXPECT_TRUE(all.r2[0].exists());
  EXPECT_EQ(secondary.n_steps, 0);
  EXPECT_EQ(secondary.r2[0].note, "fewer than 2 steps");
  EXPECT_FALSE(secondary.pooled.has_value());
  ASSERT_TRUE(all.pooled.has_value());
  double total = 0.0;
  for (const double p : all.epsilon) total += p;
  EXPECT_TRUE(testing::near(total, 1.0, 1e-12));

  std::ostringstream r2;
  write_r2_table(r2, {"e", "1", "1"}, results, true);
  EXPECT_NE(r2.str().find("secondary,map,0,n/a,n/a,fewer than 2 steps"), std::string::npos);
  EXPECT_EQ(r2.str().find("nan"), std::string::npos);
  std::ostringstream entropy;
  write_entropy_table(entropy, {"e", "1", "1"}, results, true);
  EXPECT_EQ(entropy.str().find(",secondary,"), std::string::npos);  // no steps: no row
}

TEST(Tables, MethodSlugsAreFileNames) {
  EXPECT_EQ(method_slug("grid/exponential:gamma=10"), "grid_exponential_gamma-10");
  EXPECT_EQ(method_slug("windowed:w=5/gaussian"), "windowed_w-5_gaussian");
}

}  // namespace
}  // namespace abcirl
