#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/fitted_exponential_scheme.h>
#include <abcirl/abc/grid_scheme.h>
#include <abcirl/abc/inference.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

Trajectory simulated_run(int steps, std::uint64_t seed) {
  WorldOptions options;
  options.max_transitions = steps;
  SwitchingController controller({0.55, 0.72}, {0.55, 1.0});
  return simulate(options, generate_obstacle_set(seed), controller);
}

// Collects every method's posteriors.
class Recorder : public PosteriorSink {
 public:
  void consume(std::size_t method, const StepEvidence& evidence, const StepPosterior& posterior,
               int one_step_ahead) override {
    if (posteriors.size() <= method) {
      posteriors.resize(method + 1);
      headings.resize(method + 1);
      one_step_ahead_headings.resize(method + 1);
    }
    posteriors[method].push_back(posterior.log_probability);
    headings[method].push_back(evidence.headings);
    one_step_ahead_headings[method].push_back(one_step_ahead);
  }
  std::vector<std::vector<Eigen::VectorXd>> posteriors;
  std::vector<std::vector<std::vector<int>>> headings;
  std::vector<std::vector<int>> one_step_ahead_headings;
};

TEST(Kernels, GaussianKernelsGiveAUniformPosteriorWhenEveryDistanceIsEqual) {
  const Eigen::VectorXd equal = Eigen::VectorXd::Constant(140, 0.13);
  for (const Kernel* kernel :
       std::initializer_list<const Kernel*>{new GaussianKernel, new GaussianVarianceKernel}) {
    Eigen::VectorXd log_weights;
    kernel->log_weights(equal, log_weights);
    normalise_log_weights(log_weights);
    ASSERT_TRUE(log_weights.allFinite());
    EXPECT_TRUE(testing::near(log_weights.array().exp().sum(), 1.0, 1e-12));
    EXPECT_TRUE(testing::near(std::exp(log_weights(17)), 1.0 / 140, 1e-15));
    delete kernel;
  }
}

TEST(Kernels, LogSpaceNormalisationSurvivesDistancesThatUnderflowLinearWeights) {
  Eigen::VectorXd distances = Eigen::VectorXd::LinSpaced(140, 80.0, 200.0);
  Eigen::VectorXd log_weights;
  ExponentialKernel(10.0).log_weights(distances, log_weights);  // exp(-800) underflows
  normalise_log_weights(log_weights);
  ASSERT_TRUE(log_weights.allFinite());
  EXPECT_TRUE(testing::near(log_weights.array().exp().sum(), 1.0, 1e-12));
  EXPECT_GT(log_weights(0), log_weights(1));
}

TEST(Kernels, PopulationStandardDeviationDividesByN) {
  Eigen::VectorXd values(4);
  values << 1.0, 2.0, 3.0, 4.0;
  EXPECT_TRUE(testing::near(population_standard_deviation(values), std::sqrt(1.25), 1e-15));
}

std::vector<std::unique_ptr<Scheme>> schemes_of(std::initializer_list<const char*> methods) {
  register_builtin_methods();
  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const char* method : methods)
    schemes.push_back(SchemeRegistry::instance().create(method, "test"));
  return schemes;
}

TEST(Schemes, WindowedWithWOneIsTheStudysMethodExactly) {
  const Trajectory run = simulated_run(300, 2);
  auto schemes = schemes_of(
      {"grid/exponential", "windowed:w=1/exponential", "grid/gaussian", "windowed:w=1/gaussian"});
  Recorder recorder;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, recorder);
  for (std::size_t k = 0; k < recorder.posteriors[0].size(); ++k) {
    EXPECT_EQ(recorder.posteriors[0][k], recorder.posteriors[1][k]) << k;
    EXPECT_EQ(recorder.posteriors[2][k], recorder.posteriors[3][k]) << k;
  }
}

TEST(Schemes, WindowedCombinesTheLastWSteps) {
  const Trajectory run = simulated_run(40, 3);
  auto schemes = schemes_of({"grid/exponential", "windowed:w=3/exponential"});
  Recorder recorder;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, recorder);
  const auto& single = recorder.posteriors[0];
  for (std::size_t k = 2; k < single.size(); ++k) {
    Eigen::VectorXd expected = single[k] + single[k - 1] + single[k - 2];
    normalise_log_weights(expected);
    const double difference = (expected - recorder.posteriors[1][k]).cwiseAbs().maxCoeff();
    EXPECT_LT(difference, 1e-9) << k;
  }
}

TEST(Schemes, OneStepAheadUsesThePreviousStepsMapCell) {
  const Trajectory run = simulated_run(50, 4);
  auto schemes = schemes_of({"grid/exponential"});
  Recorder recorder;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, recorder);
  EXPECT_EQ(recorder.one_step_ahead_headings[0][0], 0);
  for (std::size_t k = 1; k < recorder.posteriors[0].size(); ++k) {
    const int map = argmax(recorder.posteriors[0][k - 1]);
    EXPECT_EQ(recorder.one_step_ahead_headings[0][k], recorder.headings[0][k][map]);
  }
}

// The fast evaluation may not change the answer: over whole runs the RL choices of
// at least 99.99% of (step, cell) pairs and every posterior within 1e-9.
TEST(Schemes, FastAndReferenceEvaluationsAgreeOverAWholeRun) {
  const Trajectory run = simulated_run(2000, 5);
  const GridPrior prior = GridPrior::study_grid();
  Recorder fast;
  Recorder reference;
  auto fast_schemes = schemes_of({"grid/exponential", "grid/gaussian", "grid/gaussian-variance"});
  auto reference_schemes =
      schemes_of({"grid/exponential", "grid/gaussian", "grid/gaussian-variance"});
  run_inference(run, prior, fast_schemes, FieldEvaluation::kFast, fast);
  run_inference(run, prior, reference_schemes, FieldEvaluation::kReference, reference);
  long long pairs = 0;
  long long same = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < fast.headings[0].size(); ++k) {
    for (std::size_t i = 0; i < 140; ++i) {
      ++pairs;
      if (fast.headings[0][k][i] == reference.headings[0][k][i]) ++same;
    }
    for (std::size_t m = 0; m < 3; ++m) {
      const Eigen::VectorXd a = fast.posteriors[m][k].array().exp();
      const Eigen::VectorXd b = reference.posteriors[m][k].array().exp();
      worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_EQ(pairs, 2000LL * 140);
  EXPECT_GE(static_cast<double>(same), 0.9999 * static_cast<double>(pairs));
  EXPECT_LE(worst, 1e-9);
  RecordProperty("rl_choice_agreement", std::to_string(same) + "/" + std::to_string(pairs));
}

// The fitted gamma maximises -gamma m - log Z(gamma): the kernel's own mean distance over the
// 360 boundary states, E_gamma[d] = -d log Z / d gamma, equals the mean distance m it was fitted
// to (moment matching), and is larger for a smaller m.
TEST(Schemes, FittedGammaMatchesTheMeanDistance) {
  const auto kernel_mean = [](double gamma) {
    double weights = 0.0;
    double moment = 0.0;
    const Vec2 reference = kStepLength * heading_vector(360);
    for (int h = 1; h <= 360; ++h) {
      const double d = (kStepLength * heading_vector(h) - reference).norm();
      weights += std::exp(-gamma * d);
      moment += d * std::exp(-gamma * d);
    }
    return moment / weights;
  };
  double previous = 0.0;
  for (const double m : {0.12, 0.05, 0.02, 0.005}) {
    const double gamma = FittedExponentialScheme::fit_gamma(m);
    EXPECT_TRUE(testing::near(kernel_mean(gamma), m, 1e-6)) << "m " << m << " gamma " << gamma;
    EXPECT_GT(gamma, previous);
    previous = gamma;
  }
  EXPECT_EQ(FittedExponentialScheme::fit_gamma(0.0), FittedExponentialScheme::kGammaMax);
}

// Before the first checkpoint the posterior is uniform; from checkpoint T on it is the
// exponential kernel at the gamma fitted to the least mean distance of the steps before T, and
// changing later steps changes nothing before them.
TEST(Schemes, FittedExponentialUsesOnlyEarlierSteps) {
  const Trajectory run = simulated_run(60, 4);
  auto schemes = schemes_of({"fitted-exponential:first=20:growth=2", "grid/exponential"});
  // Labels are canonical: every parameter, defaults included (docs/extending.md).
  EXPECT_EQ(SchemeRegistry::instance().parse("fitted-exponential:first=20:growth=2", "t").label(),
            "fitted-exponential:first=20:growth=2");
  EXPECT_EQ(SchemeRegistry::instance().parse("fitted-exponential", "t").label(),
            "fitted-exponential:first=50:growth=4");
  Recorder recorder;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, recorder);
  // Distances of every step: the fixed-gamma kernel's log weights divided by -10.
  std::vector<Eigen::VectorXd> distances;
  const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  for (int t = 0; t < run.size(); ++t) {
    StepEvidence evidence;
    simulator.evaluate(run, t, evidence);
    distances.push_back(evidence.distances);
  }
  for (int t = 0; t < run.size(); ++t) {
    const Eigen::VectorXd& posterior = recorder.posteriors[0][static_cast<std::size_t>(t)];
    if (t < 20) {
      EXPECT_TRUE((posterior.array() == -std::log(140.0)).all()) << t;
      continue;
    }
    const int checkpoint = t < 40 ? 20 : 40;
    Eigen::VectorXd sums = Eigen::VectorXd::Zero(140);
    for (int s = 0; s < checkpoint; ++s) sums += distances[static_cast<std::size_t>(s)];
    const double gamma = FittedExponentialScheme::fit_gamma(sums.minCoeff() / checkpoint);
    Eigen::VectorXd expected = -gamma * distances[static_cast<std::size_t>(t)];
    normalise_log_weights(expected);
    EXPECT_LT((expected - posterior).cwiseAbs().maxCoeff(), 1e-12) << t;
  }
  const auto facts = schemes[0]->run_facts();
  ASSERT_EQ(facts.size(), 2u);
  EXPECT_EQ(facts[0].first, "gamma_before_step_20");
  EXPECT_EQ(facts[1].first, "gamma_before_step_40");
}

// A scheme that breaks the contract of Scheme::step: `mode` says how.
class FaultyScheme : public Scheme {
 public:
  enum class Mode { kSetsNothing, kSetsOnlyProbabilities, kUnnormalised };
  FaultyScheme(Mode mode, const std::vector<FieldParameters>& support)
      : mode_(mode), support_(&support) {}
  void step(const StepEvidence& evidence, StepPosterior& posterior) override {
    if (mode_ == Mode::kSetsNothing) return;
    const auto cells = static_cast<Eigen::Index>(support_->size());
    posterior.log_probability =
        Eigen::VectorXd::Constant(cells, -std::log(static_cast<double>(cells)));
    if (mode_ == Mode::kSetsOnlyProbabilities) return;
    posterior.log_probability.array() += 1.0;
    posterior.particles = support_;
    posterior.headings = evidence.headings;
  }
  void forecast(const ForecastEvidence&, HeadingForecast& out) const override { out.set_uniform(); }

 private:
  Mode mode_;
  const std::vector<FieldParameters>* support_;
};

// A scheme that left the posterior unset segfaulted when first, and silently inherited the
// previous method's particles and headings when not; a missing normalisation went unseen.
TEST(Inference, WhatASchemeReturnsIsCheckedWithANamedError) {
  const Trajectory run = simulated_run(5, 6);
  const GridPrior prior = GridPrior::study_grid();
  for (const auto mode :
       {FaultyScheme::Mode::kSetsNothing, FaultyScheme::Mode::kSetsOnlyProbabilities,
        FaultyScheme::Mode::kUnnormalised}) {
    std::vector<std::unique_ptr<Scheme>> schemes;
    schemes.push_back(std::make_unique<GridScheme>(std::make_unique<ExponentialKernel>(10.0)));
    schemes.push_back(std::make_unique<FaultyScheme>(mode, prior.support()));
    Recorder recorder;
    try {
      run_inference(run, prior, schemes, FieldEvaluation::kFast, recorder);
      ADD_FAILURE() << "no SchemeContractError";
    } catch (const SchemeContractError& error) {
      EXPECT_NE(std::string(error.what())
                    .find("scheme abcirl::(anonymous namespace)::FaultyScheme at step 0: "),
                std::string::npos)
          << error.what();
    }
    // First in the list, with nothing before it to inherit from.
    std::swap(schemes[0], schemes[1]);
    EXPECT_THROW(run_inference(run, prior, schemes, FieldEvaluation::kFast, recorder),
                 SchemeContractError);
  }
}

}  // namespace
}  // namespace abcirl
