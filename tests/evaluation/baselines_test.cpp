#include <cmath>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/abc/exponential.h>
#include <abcirl/abc/forecast_scores.h>
#include <abcirl/abc/inference.h>
#include <abcirl/evaluation/baselines.h>
#include <abcirl/evaluation/oracle_plug_in.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/pooled_mle.h>

namespace abcirl {
namespace {

using testing::first_steps;

TEST(CheckpointSchedule, FirstTimesPowersOfTheGrowth) {
  const CheckpointSchedule schedule{50, 4};
  EXPECT_FALSE(schedule.is_checkpoint(0));
  EXPECT_FALSE(schedule.is_checkpoint(49));
  EXPECT_TRUE(schedule.is_checkpoint(50));
  EXPECT_TRUE(schedule.is_checkpoint(200));
  EXPECT_TRUE(schedule.is_checkpoint(800));
  EXPECT_FALSE(schedule.is_checkpoint(400));
}

// Along the ray of a known alpha the NLL is convex in beta: the fitted beta is where its
// derivative vanishes, and it beats every beta of a fine scan; data drawn from the LMDP at a
// known beta give that beta back within the spread of such a fit.
TEST(FitBetaAlongRays, MinimisesTheNllAlongTheRay) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = testing::spread_steps(300, run.size());
  const FieldParameters theta{0.55, 0.72};
  const Trajectory drawn = testing::resample_headings(run, steps, theta, 3000.0, 5);
  LikelihoodData data(drawn, all_steps(drawn));
  data.set_sigma(theta.sigma);
  const std::vector<RayColumns> rays = {{theta.alpha, data.all_columns()}};
  const double beta = fit_beta_along_rays(data, rays);
  const auto nll = [&](double b) {
    return data.nll(b * Eigen::Vector2d(theta.alpha, 1 - theta.alpha));
  };
  for (double b = 500.0; b <= 20000.0; b *= 1.05) EXPECT_LE(nll(beta), nll(b) + 1e-9) << b;
  EXPECT_GT(beta, 3000.0 / 1.3);
  EXPECT_LT(beta, 3000.0 * 1.3);
  // fit_weights with alpha held fixed reaches the same beta.
  const WeightFit fixed =
      fit_weights(data, {theta.alpha, theta.alpha, 1e-2, 1e6}, lmdp_weights(theta.alpha, 100.0));
  EXPECT_TRUE(testing::near(beta, fixed.beta, 0.0, 1e-6));
  // Two rays: each half of the steps with its own alpha.
  std::vector<int> first, second;
  for (const int column : data.all_columns()) (column % 2 == 0 ? first : second).push_back(column);
  const double split = fit_beta_along_rays(data, {{theta.alpha, first}, {theta.alpha, second}});
  EXPECT_TRUE(testing::near(split, beta, 0.0, 1e-9));
  EXPECT_EQ(fit_beta_along_rays(data, {}), 1e-2);
}

// Records a baseline's forecasts and scores along a run, and shows it each step afterwards.
class BaselineSink : public PosteriorSink {
 public:
  explicit BaselineSink(BaselineForecaster& baseline) : baseline_(baseline) {}
  void begin_step(const StepEvidence& evidence) override {
    HeadingForecast forecast;
    baseline_.forecast(forecast_evidence(evidence), evidence.transition->controller, forecast);
    scores.add(forecast, evidence.transition->heading, 0.5);
    log_scores.push_back(forecast.log_probability(evidence.transition->heading));
    temperatures.push_back(forecast.temperature().known() ? forecast.temperature().value : 0.0);
    total.push_back(0.0);
    for (const double q : forecast.probabilities()) total.back() += q;
    baseline_.observe(evidence);
  }
  void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
  ForecastScoreSums scores;
  std::vector<double> log_scores, temperatures, total;

 private:
  BaselineForecaster& baseline_;
};

// Runs `baseline` along `run` (no methods) into a fresh sink.
std::unique_ptr<BaselineSink> run_baseline(const Trajectory& run, BaselineForecaster& baseline) {
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> none;
  auto sink = std::make_unique<BaselineSink>(baseline);
  baseline.begin_run(run);
  run_inference(run, prior, none, FieldEvaluation::kFast, *sink);
  return sink;
}

// The APF controller made these data, so its heading is the observed one at every step: from
// the first checkpoint on gamma is at its bound and each step scores log k_1000(0).
TEST(Baselines, TheTrueControllerPredictsTheApfDataExactly) {
  const Trajectory run = first_steps(120);
  TrueControllerForecaster baseline({0.55, 0.72}, std::nullopt);
  const auto sink = run_baseline(run, baseline);
  for (int t = 0; t < 50; ++t) {
    EXPECT_TRUE(
        testing::near(sink->log_scores[static_cast<std::size_t>(t)], -std::log(360.0), 1e-12));
  }
  const double expected = -log_exponential_normaliser(1000.0);
  for (int t = 50; t < run.size(); ++t) {
    EXPECT_TRUE(testing::near(sink->log_scores[static_cast<std::size_t>(t)], expected, 1e-12)) << t;
    EXPECT_EQ(sink->temperatures[static_cast<std::size_t>(t)], 1000.0);
  }
}

TEST(Baselines, UniformAndPriorPredictiveAreDistributions) {
  const Trajectory run = first_steps(30);
  UniformHeadingForecaster uniform;
  const ForecastScoreSums flat = run_baseline(run, uniform)->scores;
  EXPECT_TRUE(testing::near(flat.log_score / flat.n, -std::log(360.0), 1e-12));
  EXPECT_TRUE(testing::near(flat.crps / flat.n, 45.0, 1e-9));
  EXPECT_TRUE(testing::near(flat.spread / flat.n, 90.0, 1e-9));
  PriorPredictiveForecaster prior;
  const auto sink = run_baseline(run, prior);
  const ForecastScoreSums& predictive = sink->scores;
  for (const double total : sink->total) EXPECT_TRUE(testing::near(total, 1.0, 1e-12));
  EXPECT_GT(predictive.log_score, flat.log_score);  // the grid's headings carry information
}

// The oracle's forecast is the LMDP policy at the truth and the beta of its last checkpoint,
// fitted on the steps before it.
TEST(Baselines, TheOraclePlugInIsThePolicyAtTheTruthAndAnEarlierBeta) {
  const Trajectory run = first_steps(120);
  const FieldParameters truth{0.55, 0.72};
  OraclePlugInForecaster baseline(truth, std::nullopt, FieldEvaluation::kFast);
  const auto sink = run_baseline(run, baseline);
  LikelihoodData data(run, std::vector<int>{[] {
                        std::vector<int> s(50);
                        for (int k = 0; k < 50; ++k) s[static_cast<std::size_t>(k)] = k;
                        return s;
                      }()});
  data.set_sigma(truth.sigma);
  const double beta = fit_beta_along_rays(data, {{truth.alpha, data.all_columns()}});
  for (int t = 0; t < 50; ++t)
    EXPECT_EQ(sink->log_scores[static_cast<std::size_t>(t)], -std::log(360.0));
  for (int t = 50; t < run.size(); ++t) {
    const auto k = static_cast<std::size_t>(t);
    EXPECT_EQ(sink->temperatures[k], beta);
    const BoundaryFieldEvaluator evaluator({truth.sigma});
    BoundaryFields fields;
    evaluator.evaluate(run.transitions[k].position, run.obstacles[k], run.transitions[k].goal,
                       fields);
    EXPECT_TRUE(testing::near(
        sink->log_scores[k],
        lmdp_log_probability(fields.repulsive.col(0), fields.attractive,
                             lmdp_weights(truth.alpha, beta), run.transitions[k].heading),
        1e-9))
        << t;
  }
}

}  // namespace
}  // namespace abcirl
