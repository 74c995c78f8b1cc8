#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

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

Trajectory apf_run(int steps, std::uint64_t set) {
  WorldOptions options;
  options.max_transitions = steps;
  ApfController controller({0.55, 0.72});
  return simulate(options, generate_obstacle_set(set), controller);
}

// Records each method's log forecast probability of the observed heading.
class ForecastLogs : public PosteriorSink {
 public:
  explicit ForecastLogs(const Trajectory& run) : run_(run) {}
  void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
  void consume_forecast(std::size_t, const ForecastEvidence& evidence,
                        const HeadingForecast& forecast) override {
    logs.push_back(forecast.log_probability(
        run_.transitions[static_cast<std::size_t>(evidence.index)].heading));
  }
  std::vector<double> logs;

 private:
  const Trajectory& run_;
};

// scores.csv holds each method's own forecasts, scored on every step, and the baselines'.
TEST(RunAnalysis, ScoresEveryMethodsForecastAndTheBaselines) {
  const Trajectory run = apf_run(80, 2);
  register_builtin_methods();
  const MethodSpec method_spec =
      SchemeRegistry::instance().parse("grid/exponential:gamma=100", "test");
  AnalysisOptions analysis_options;
  analysis_options.true_primary = FieldParameters{0.55, 0.72};
  RunAnalysis analysis(run, {method_spec.label()}, analysis_options);
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(SchemeRegistry::instance().create(method_spec));
  run_inference(run, prior, schemes, FieldEvaluation::kFast, analysis);
  const std::vector<MethodResults> results = analysis.finish();
  ForecastLogs logs(run);
  std::vector<std::unique_ptr<Scheme>> again;
  again.push_back(SchemeRegistry::instance().create(method_spec));
  run_inference(run, prior, again, FieldEvaluation::kFast, logs);
  const MethodResults& method = results.front();
  double sum = 0.0;
  for (int k = 0; k < run.size(); ++k) {
    EXPECT_EQ(method.steps[static_cast<std::size_t>(k)].forecast.log_score,
              logs.logs[static_cast<std::size_t>(k)]);
    sum += logs.logs[static_cast<std::size_t>(k)];
  }
  const ForecastScoreSums& all = method.forecasts.subsets[0];
  EXPECT_EQ(all.n, run.size());
  EXPECT_TRUE(testing::near(all.log_score, sum, 1e-9));
  EXPECT_EQ(all.pit.total(), run.size());
  EXPECT_EQ(method.forecasts.temperature_name, "gamma");
  EXPECT_EQ(method.forecasts.temperature[0], 100.0);
  const std::vector<ForecastScores>& baselines = analysis.baselines();
  ASSERT_EQ(baselines.size(), 4u);
  EXPECT_EQ(baselines[0].name, "uniform-heading");
  EXPECT_EQ(baselines[1].name, "prior-predictive");
  EXPECT_EQ(baselines[2].name, "oracle-plug-in");
  EXPECT_EQ(baselines[3].name, "true-controller");
  EXPECT_TRUE(
      testing::near(baselines[0].subsets[0].log_score / run.size(), -std::log(360.0), 1e-12));
  // The true controller made these data: uniform before its first checkpoint (step 50), near 0
  // from it on.
  EXPECT_GT(baselines[3].subsets[0].log_score, baselines[0].subsets[0].log_score + 30 * 5.0);

  std::ostringstream table;
  write_scores_table(table, {"e", "1", "1"}, results, baselines, true);
  EXPECT_NE(table.str().find("e,1,1,true-controller,all,80,gamma,1000,"), std::string::npos);
  EXPECT_EQ(table.str().find(",secondary,"), std::string::npos);  // no steps: no row
}

// A results folder of two runs (obstacle sets 1 and 2 of AI 1) with the run tables the
// held-out fit reads.
void write_run_folder(const std::filesystem::path& root, std::uint64_t set,
                      const std::vector<std::string>& methods) {
  const Trajectory run = apf_run(60, set);
  const std::filesystem::path folder =
      root / "runs" / run_folder_name(1, static_cast<long long>(set));
  std::filesystem::create_directories(folder);
  AnalysisOptions options;
  options.true_primary = FieldParameters{0.55, 0.72};
  RunAnalysis analysis(run, methods, options);
  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const std::string& method : methods) {
    schemes.push_back(SchemeRegistry::instance().create(method, "test"));
  }
  const GridPrior prior = GridPrior::study_grid();  // the results point into its support
  run_inference(run, prior, schemes, FieldEvaluation::kFast, analysis);
  const std::vector<MethodResults> results = analysis.finish();
  const RunLabel label{"e", "1", std::to_string(set)};
  const RunTruth truth{{0.55, 0.72}, std::nullopt};
  std::ofstream(folder / "runs.csv") << [&] {
    std::ostringstream out;
    write_runs_table(out, label, truth, summarize(run, WorldOptions{}), true);
    return out.str();
  }();
  std::ofstream(folder / "estimates.csv") << [&] {
    std::ostringstream out;
    write_estimates_table(out, label, truth, results, {}, true);
    return out.str();
  }();
  std::ofstream(folder / "scores.csv") << [&] {
    std::ostringstream out;
    write_scores_table(out, label, results, analysis.baselines(), true);
    return out.str();
  }();
  write_trajectory(
      run, {folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"}, "");
}

// Held out, every fitted quantity comes from the training runs: two exponential kernels share
// the pooled cell (every decreasing kernel picks the same one) but not their gamma, so they
// forecast differently; a method that forecasts exactly as another is one row, listing it.
TEST(HeldOut, TheKernelTemperatureMovesTheHeldOutScore) {
  register_builtin_methods();
  const std::vector<std::string> methods = {"grid/exponential:gamma=10",
                                            "grid/exponential:gamma=30",
                                            "windowed:w=5/exponential:gamma=10"};
  testing::TemporaryFolder root;
  write_run_folder(root.path(), 1, methods);
  write_run_folder(root.path(), 2, methods);
  std::ostringstream held_out;
  write_held_out_table(held_out, root.path(), {"ai1-set01", "ai1-set02"}, FieldEvaluation::kFast);
  write_file_atomically(root.path() / "held_out.csv", held_out.str());
  const CsvTable table = CsvTable::read(root.path() / "held_out.csv");
  std::map<std::string, double> log_score;
  std::map<std::string, std::string> identical, sigma;
  for (const CsvRow& row : table.rows()) {
    if (row.text(table.column("subset")) != "all") continue;
    EXPECT_EQ(row.text(table.column("set")), "2");
    const std::string& method = row.text(table.column("method"));
    if (row.text(table.column("log_score")) != "n/a") {
      log_score[method] = row.number(table.column("log_score"));
    }
    identical[method] = row.text(table.column("identical_methods"));
    sigma[method] = row.text(table.column("sigma"));
  }
  ASSERT_TRUE(log_score.count(methods[0]) && log_score.count(methods[1]));
  EXPECT_EQ(sigma[methods[0]], sigma[methods[1]]);  // one pooled cell
  EXPECT_NE(log_score[methods[0]], log_score[methods[1]]);
  EXPECT_EQ(identical[methods[0]], methods[2]);  // the windowed scheme: the same forecast
  EXPECT_EQ(identical[methods[1]], "none");
  EXPECT_FALSE(log_score.count(methods[2]));
  for (const char* baseline :
       {"uniform-heading", "prior-predictive", "oracle-plug-in", "true-controller"}) {
    EXPECT_TRUE(log_score.count(baseline)) << baseline;
  }
}

}  // namespace
}  // namespace abcirl
