#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/prior.h>
#include <abcirl/core/error.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

using testing::first_steps;

TEST(LikelihoodScheme, RegistersOnceAfterTheBuiltInMethods) {
  register_likelihood_methods();
  register_likelihood_methods();  // idempotent
  const SchemeRegistry& registry = SchemeRegistry::instance();
  ASSERT_TRUE(registry.contains("likelihood"));
  EXPECT_TRUE(registry.contains("grid"));
  const std::vector<std::string> names = registry.names();
  EXPECT_EQ(std::count(names.begin(), names.end(), "likelihood"), 1);
  EXPECT_LT(std::find(names.begin(), names.end(), "grid") - names.begin(),
            std::find(names.begin(), names.end(), "likelihood") - names.begin());
  const std::vector<std::string> methods = registry.default_methods();
  EXPECT_EQ(std::count(methods.begin(), methods.end(), "likelihood"), 1);
  EXPECT_FALSE(registry.summary("likelihood").empty());
  const std::unique_ptr<Scheme> scheme = registry.create("likelihood", "--method");
  EXPECT_EQ(registry.parse("likelihood", "--method").label(), "likelihood");
  EXPECT_NE(dynamic_cast<LikelihoodScheme*>(scheme.get()), nullptr);
  EXPECT_THROW(registry.create("likelihood/exponential", "--method"), InputError);
  EXPECT_THROW(registry.create("likelihood:beta=3", "--method"), InputError);
}

// Checks every posterior of the run and keeps a few for comparison.
class CheckingSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence& evidence, const StepPosterior& posterior,
               int) override {
    ++steps;
    ASSERT_EQ(posterior.log_probability.size(), 140);
    EXPECT_TRUE(posterior.log_probability.allFinite()) << "step " << evidence.index;
    EXPECT_NEAR(posterior.log_probability.array().exp().sum(), 1.0, 1e-12);
    EXPECT_NEAR(log_sum_exp(posterior.log_probability), 0.0, 1e-12);
    EXPECT_TRUE(posterior.on_support);
    EXPECT_EQ(posterior.particles, &evidence.simulator->support());
    EXPECT_EQ(posterior.headings, evidence.headings);
    if (evidence.index % 25 == 0) kept[evidence.index] = posterior.log_probability;
  }
  int steps = 0;
  std::map<int, Eigen::VectorXd> kept;
};

// p_t(i) is proportional to pi_{theta_i}(b_t | x_t) at the beta fitted on the steps before the
// last checkpoint T_k <= t (docs/model.md 6), uniform before the first checkpoint.
TEST(LikelihoodScheme, PosteriorIsTheNormalisedPolicyAtALookAheadFreeBeta) {
  const Trajectory part = first_steps(250);
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  const auto* scheme = static_cast<const LikelihoodScheme*>(schemes.front().get());
  CheckingSink sink;
  run_inference(part, prior, schemes, FieldEvaluation::kFast, sink);
  EXPECT_EQ(sink.steps, part.size());

  // The scheme's all-steps fit is the pooled MLE on all steps; checkpoints at 50 and 200
  // (RunFitOptions: first 50, growth 4).
  const RunFits& fits = scheme->fits();
  const PooledFit refit = fit_pooled_mle(part, all_steps(part));
  EXPECT_EQ(fits.all.n_steps, part.size());
  EXPECT_EQ(fits.all.beta, refit.beta);
  EXPECT_EQ(fits.all.sigma, refit.sigma);
  ASSERT_EQ(fits.checkpoints, (std::vector<int>{50, 200}));
  ASSERT_EQ(fits.checkpoint_betas.size(), 2u);
  // Each checkpoint's beta is the grid fit of the steps before it.
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<int> prefix(static_cast<std::size_t>(fits.checkpoints[k]));
    for (std::size_t j = 0; j < prefix.size(); ++j) prefix[j] = static_cast<int>(j);
    const PooledFit grid_fit = fit_pooled_mles(part, {{prefix, false}}).front();
    EXPECT_EQ(fits.checkpoint_betas[k], grid_fit.beta);
  }
  EXPECT_TRUE(std::isnan(fits.beta_before(49)));
  EXPECT_EQ(fits.beta_before(50), fits.checkpoint_betas[0]);
  EXPECT_EQ(fits.beta_before(199), fits.checkpoint_betas[0]);
  EXPECT_EQ(fits.beta_before(249), fits.checkpoint_betas[1]);

  const std::vector<FieldParameters>& cells = prior.support();
  for (const auto& [index, log_posterior] : sink.kept) {
    const Transition& step = part.transitions[static_cast<std::size_t>(index)];
    const double beta = fits.beta_before(index);
    Eigen::VectorXd expected(static_cast<Eigen::Index>(cells.size()));
    if (std::isnan(beta)) {
      expected.setConstant(-std::log(140.0));
    } else {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const BoundaryFieldEvaluator evaluator({cells[i].sigma});
        BoundaryFields fields;
        evaluator.evaluate(step.position, part.obstacles[static_cast<std::size_t>(index)],
                           step.goal, fields);
        Eigen::VectorXd log_policy;
        lmdp_log_policy(fields.repulsive.col(0), fields.attractive,
                        lmdp_weights(cells[i].alpha, beta), log_policy);
        expected(static_cast<Eigen::Index>(i)) = log_policy(step.heading - 1);
      }
      normalise_log_weights(expected);
    }
    for (Eigen::Index i = 0; i < expected.size(); ++i) {
      EXPECT_TRUE(testing::near(log_posterior(i), expected(i), 1e-8, 1e-10))
          << "step " << index << " cell " << i;
    }
  }

  const auto facts = scheme->run_facts();
  ASSERT_EQ(facts.size(), 7u);
  EXPECT_EQ(facts[0].first, "pooled_sigma");
  EXPECT_EQ(facts[2].first, "pooled_beta");
  EXPECT_EQ(std::stod(facts[2].second), fits.all.beta);
  EXPECT_EQ(facts[4].second, fits.all.status);
  EXPECT_EQ(facts[5].first, "beta_before_step_50");
}

// Keeps every posterior and forecast of each scheme.
class RecordingSink : public PosteriorSink {
 public:
  void consume(std::size_t scheme, const StepEvidence&, const StepPosterior& posterior,
               int) override {
    posteriors[scheme].push_back(posterior.log_probability);
  }
  void consume_forecast(std::size_t scheme, const ForecastEvidence&,
                        const HeadingForecast& forecast) override {
    forecasts[scheme].push_back(forecast.probabilities());
  }
  std::map<std::size_t, std::vector<Eigen::VectorXd>> posteriors;
  std::map<std::size_t, std::vector<std::array<double, kHeadingCount>>> forecasts;
};

// Without the subset fits the per-step posteriors and forecasts are the same bits (they use
// the prefix fits only), and the subsets' fits say they were not made.
TEST(LikelihoodScheme, SkippedSubsetFitsChangeNoPosteriorOrForecast) {
  const Trajectory part = first_steps(250);
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  std::vector<std::unique_ptr<Scheme>> skipped_only;
  skipped_only.push_back(std::make_unique<LikelihoodScheme>());
  skip_likelihood_subset_fits(skipped_only);
  static_cast<LikelihoodScheme*>(schemes[1].get())->set_fit_subsets(false);
  RecordingSink sink;
  run_inference(part, prior, schemes, FieldEvaluation::kFast, sink);
  ASSERT_EQ(sink.posteriors[0].size(), static_cast<std::size_t>(part.size()));
  EXPECT_EQ(sink.posteriors[0], sink.posteriors[1]);
  ASSERT_EQ(sink.forecasts[0].size(), static_cast<std::size_t>(part.size()));
  EXPECT_EQ(sink.forecasts[0], sink.forecasts[1]);
  const RunFits& fitted = static_cast<const LikelihoodScheme*>(schemes[0].get())->fits();
  const RunFits& skipped = static_cast<const LikelihoodScheme*>(schemes[1].get())->fits();
  EXPECT_EQ(fitted.all.status.substr(0, 4), "XTOL");
  EXPECT_EQ(skipped.checkpoint_betas, fitted.checkpoint_betas);
  for (const PooledFit* fit : {&skipped.all, &skipped.primary, &skipped.secondary}) {
    EXPECT_EQ(fit->status, "not-fitted");
    EXPECT_TRUE(std::isnan(fit->sigma) && std::isnan(fit->alpha) && std::isnan(fit->beta));
    EXPECT_TRUE(std::isnan(fit->se_sigma) && std::isnan(fit->robust_se_alpha));
  }
  const auto facts = schemes[1]->run_facts();
  EXPECT_EQ(facts[0].second, "n/a");
  EXPECT_EQ(facts[4].second, "not-fitted");
  // The helper reaches the scheme through the Scheme interface.
  RecordingSink other;
  run_inference(part, prior, skipped_only, FieldEvaluation::kFast, other);
  EXPECT_EQ(static_cast<const LikelihoodScheme*>(skipped_only[0].get())->fits().all.status,
            "not-fitted");
  EXPECT_EQ(other.posteriors[0], sink.posteriors[0]);
}

// A run longer than the bank holds is fitted in begin_run; without the subset fits only its
// prefixes are, each as fit_run() fits it.
TEST(LikelihoodScheme, SkippedSubsetFitsOfALongRunFitOnlyThePrefixes) {
  Trajectory run = first_steps(250);
  // Repeat the decisions until the run is longer than the bank (each keeps its own obstacles).
  const Trajectory part = run;
  while (run.size() <= kMaxBankedSteps) {
    run.transitions.insert(run.transitions.end(), part.transitions.begin(), part.transitions.end());
    run.obstacles.insert(run.obstacles.end(), part.obstacles.begin(), part.obstacles.end());
  }
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  skip_likelihood_subset_fits(schemes);
  RecordingSink sink;
  run_inference(run, prior, schemes, FieldEvaluation::kFast, sink);
  const RunFits& fits = static_cast<const LikelihoodScheme*>(schemes[0].get())->fits();
  EXPECT_EQ(fits.all.status, "not-fitted");
  ASSERT_EQ(fits.checkpoints, run_checkpoints(run.size(), RunFitOptions{}));
  ASSERT_EQ(fits.checkpoint_betas.size(), fits.checkpoints.size());
  for (std::size_t k = 0; k < fits.checkpoints.size(); ++k) {
    std::vector<int> prefix(static_cast<std::size_t>(fits.checkpoints[k]));
    for (std::size_t j = 0; j < prefix.size(); ++j) prefix[j] = static_cast<int>(j);
    EXPECT_EQ(fits.checkpoint_betas[k], fit_pooled_mles(run, {{prefix, false}}).front().beta);
  }
}

// No look-ahead: changing the headings from step 100 on changes nothing the posterior uses
// before step 100.
TEST(LikelihoodScheme, LaterStepsDoNotChangeEarlierPosteriors) {
  const Trajectory part = first_steps(150);
  Trajectory changed = part;
  for (std::size_t k = 100; k < changed.transitions.size(); ++k) {
    Transition& step = changed.transitions[k];
    step.heading = step.heading % 360 + 90 > 360 ? step.heading - 270 : step.heading + 90;
    step.next_position = step.position + kStepLength * heading_vector(step.heading);
  }
  const GridPrior prior = GridPrior::study_grid();
  std::map<int, Eigen::VectorXd> kept[2];
  std::vector<double> betas[2];
  for (int version = 0; version < 2; ++version) {
    std::vector<std::unique_ptr<Scheme>> schemes;
    schemes.push_back(std::make_unique<LikelihoodScheme>());
    CheckingSink sink;
    run_inference(version == 0 ? part : changed, prior, schemes, FieldEvaluation::kFast, sink);
    kept[version] = sink.kept;
    betas[version] =
        static_cast<const LikelihoodScheme*>(schemes.front().get())->fits().checkpoint_betas;
  }
  EXPECT_EQ(betas[0], betas[1]);
  for (const auto& [index, log_posterior] : kept[0]) {
    if (index >= 100) continue;
    EXPECT_EQ(log_posterior, kept[1].at(index)) << "step " << index;
  }
  // The all-steps fit does see the change (it is not a look-ahead-free quantity).
  EXPECT_NE(fit_pooled_mle(part, all_steps(part)).nll,
            fit_pooled_mle(changed, all_steps(changed)).nll);
}

// Compares each forecast with the posterior mixture of the cells' policies summed directly in
// log space over every cell and heading, and each posterior with cell_log_likelihoods().
class ForecastChecker : public PosteriorSink {
 public:
  ForecastChecker(const LikelihoodScheme& scheme, const GridPrior& prior)
      : scheme_(scheme), prior_(prior) {}
  void consume(std::size_t, const StepEvidence& evidence, const StepPosterior& posterior,
               int) override {
    const double beta = scheme_.fits().beta_before(evidence.index);
    if (!std::isnan(beta)) {
      Eigen::VectorXd expected;
      cell_log_likelihoods(evidence, beta, expected);
      normalise_log_weights(expected);
      EXPECT_EQ(posterior.log_probability, expected) << "step " << evidence.index;
    }
    previous_ = posterior.log_probability;
  }
  void consume_forecast(std::size_t, const ForecastEvidence& evidence,
                        const HeadingForecast& forecast) override {
    const double beta = scheme_.fits().beta_before(evidence.index);
    std::vector<double> logs(kHeadingCount);
    for (int h = 1; h <= kHeadingCount; ++h)
      logs[static_cast<std::size_t>(h - 1)] = forecast.log_probability(h);
    if (std::isnan(beta)) {
      for (const double l : logs) EXPECT_EQ(l, -std::log(360.0));
      return;
    }
    ++checked;
    const std::vector<FieldParameters>& cells = prior_.support();
    Eigen::MatrixXd terms(static_cast<Eigen::Index>(cells.size()), kHeadingCount);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      Eigen::VectorXd log_policy;
      lmdp_log_policy(evidence.fields->repulsive.col((*evidence.sigma_column)[i]),
                      evidence.fields->attractive, lmdp_weights(cells[i].alpha, beta), log_policy);
      terms.row(static_cast<Eigen::Index>(i)) =
          (log_policy.array() + previous_(static_cast<Eigen::Index>(i))).transpose();
    }
    for (int h = 1; h <= kHeadingCount; ++h) {
      const double expected = log_sum_exp(Eigen::VectorXd(terms.col(h - 1)));
      smallest = std::min(smallest, expected);
      EXPECT_TRUE(testing::near(logs[static_cast<std::size_t>(h - 1)], expected, 1e-9, 1e-12))
          << "step " << evidence.index << " heading " << h;
      EXPECT_TRUE(testing::near(forecast.probability(h), std::exp(expected), 1e-15, 1e-9));
    }
  }
  int checked = 0;
  double smallest = 0.0;  ///< the least log probability forecast

 private:
  const LikelihoodScheme& scheme_;
  const GridPrior& prior_;
  Eigen::VectorXd previous_;
};

// The forecast is the posterior mixture of the policies at the step's beta, exact in the tails
// (log probabilities far below the smallest double), and the posteriors are those of
// cell_log_likelihoods() bit for bit although the step reuses the forecast's normalisers.
TEST(LikelihoodScheme, ForecastIsThePosteriorMixtureOfTheCellsPolicies) {
  const Trajectory part = first_steps(70);
  const GridPrior prior = GridPrior::study_grid();
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(std::make_unique<LikelihoodScheme>());
  ForecastChecker checker(*static_cast<const LikelihoodScheme*>(schemes.front().get()), prior);
  run_inference(part, prior, schemes, FieldEvaluation::kFast, checker);
  EXPECT_EQ(checker.checked, 20);
  EXPECT_LT(checker.smallest, -745.0);  // exp() of it is 0 in double precision
}

// Changing the observation of step t changes no forecast up to step t.
TEST(LikelihoodScheme, AForecastDoesNotSeeTheStepItForecasts) {
  const Trajectory part = first_steps(70);
  Trajectory changed = part;
  const int t = 60;
  Transition& step = changed.transitions[static_cast<std::size_t>(t)];
  step.heading = step.heading > 270 ? step.heading - 270 : step.heading + 90;
  step.next_position = step.position + kStepLength * heading_vector(step.heading);
  const GridPrior prior = GridPrior::study_grid();
  class Recorder : public PosteriorSink {
   public:
    void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
    void consume_forecast(std::size_t, const ForecastEvidence&,
                          const HeadingForecast& forecast) override {
      std::vector<double> logs;
      for (int h = 1; h <= kHeadingCount; ++h) logs.push_back(forecast.log_probability(h));
      forecasts.push_back(logs);
    }
    std::vector<std::vector<double>> forecasts;
  };
  Recorder recorded[2];
  for (int version = 0; version < 2; ++version) {
    std::vector<std::unique_ptr<Scheme>> schemes;
    schemes.push_back(std::make_unique<LikelihoodScheme>());
    run_inference(version == 0 ? part : changed, prior, schemes, FieldEvaluation::kFast,
                  recorded[version]);
  }
  for (int k = 0; k <= t; ++k) {
    EXPECT_EQ(recorded[0].forecasts[static_cast<std::size_t>(k)],
              recorded[1].forecasts[static_cast<std::size_t>(k)])
        << "step " << k;
  }
  EXPECT_NE(recorded[0].forecasts[t + 1], recorded[1].forecasts[t + 1]);
}

TEST(LikelihoodScheme, AnEmptyRunHasNoPooledBeta) {
  const Trajectory empty;
  const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  LikelihoodScheme scheme;
  scheme.begin_run({empty, prior, simulator});
  EXPECT_EQ(scheme.fits().all.status, "no-steps");
  EXPECT_TRUE(scheme.fits().checkpoints.empty());
  const auto facts = scheme.run_facts();
  EXPECT_EQ(facts[2].second, "n/a");
  // Without a fitted beta a step gets the uniform prior.
  const Trajectory part = first_steps(1);
  StepEvidence evidence;
  simulator.evaluate(part, 0, evidence);
  StepPosterior posterior;
  scheme.step(evidence, posterior);
  ASSERT_EQ(posterior.log_probability.size(), 140);
  EXPECT_TRUE((posterior.log_probability.array() == -std::log(140.0)).all());
}

// Each cell's log-likelihood is the LMDP policy of its own sigma column and alpha
// (lmdp_log_probability), from the RL choice's values kept in the evidence or, without them,
// from the fields. The two forms round their exponents differently (beta (alpha r +
// (1 - alpha) g) against beta alpha r + beta (1 - alpha) g): at beta 2500 and values up to about
// 40 that is a few 1e-11 nats.
TEST(LikelihoodScheme, CellLogLikelihoodsUseEachCellsSigmaColumn) {
  const Trajectory& run = testing::ai1_run();
  const GridPrior prior = GridPrior::study_grid();
  const int heading = run.transitions[1234].heading;
  Eigen::VectorXd from[2];
  for (const bool keep : {true, false}) {
    const StepSimulator simulator(prior.support(), FieldEvaluation::kReference, keep);
    StepEvidence evidence;
    simulator.evaluate(run, 1234, evidence);
    EXPECT_EQ(evidence.cell_values.cols(), keep ? 140 : 0);
    Eigen::VectorXd& log_likelihood = from[keep ? 0 : 1];
    cell_log_likelihoods(evidence, 2500.0, log_likelihood);
    ASSERT_EQ(log_likelihood.size(), 140);
    EXPECT_TRUE((log_likelihood.array() <= 0.0).all());
    for (std::size_t i = 0; i < prior.support().size(); ++i) {
      const FieldParameters& cell = prior.support()[i];
      const double direct = lmdp_log_probability(
          evidence.fields.repulsive.col(evidence.sigma_column[i]), evidence.fields.attractive,
          lmdp_weights(cell.alpha, 2500.0), heading);
      EXPECT_TRUE(testing::near(log_likelihood(static_cast<Eigen::Index>(i)), direct, 1e-10))
          << "cell " << i;
    }
    const int cell = prior.cell(5, 7);  // sigma 0.55, alpha 0.75: column 5
    EXPECT_EQ(evidence.sigma_column[static_cast<std::size_t>(cell)], 5);
  }
  // The kept values are the ones the fields give, rounded alike.
  EXPECT_EQ(from[0], from[1]);
}

}  // namespace
}  // namespace abcirl
