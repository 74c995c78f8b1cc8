#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include <abcirl/abc/inference.h>
#include <abcirl/abc/smc_scheme.h>
#include <abcirl/controllers/rl_controller.h>

namespace abcirl {
namespace {

// Data from the RL controller itself, the simulator of ABC: the model is right, so the
// population should sit on the truth.
Trajectory rl_run(FieldParameters truth, int steps, std::uint64_t seed) {
  WorldOptions options;
  options.max_transitions = steps;
  RlController controller(truth);
  return simulate(options, generate_obstacle_set(seed), controller);
}

class NullSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence&, const StepPosterior& posterior, int) override {
    ++steps;
    total_probability += posterior.log_probability.array().exp().sum();
    on_support = on_support || posterior.on_support;
  }
  int steps = 0;
  double total_probability = 0.0;
  bool on_support = false;
};

std::unique_ptr<Scheme> smc(const std::string& label) {
  register_builtin_methods();
  return SchemeRegistry::instance().create(label, "test");
}

RunPosterior fit(const Trajectory& run, const std::string& label, NullSink* sink = nullptr) {
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(smc(label));
  NullSink own;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, sink ? *sink : own);
  return *schemes.front()->run_posterior();
}

struct Moments {
  FieldParameters mean{0.0, 0.0};
  FieldParameters sd{0.0, 0.0};
};

Moments moments(const RunPosterior& posterior) {
  Moments m;
  const Eigen::VectorXd w = posterior.log_weights.array().exp();
  for (std::size_t i = 0; i < posterior.particles.size(); ++i) {
    m.mean.sigma += w(static_cast<Eigen::Index>(i)) * posterior.particles[i].sigma;
    m.mean.alpha += w(static_cast<Eigen::Index>(i)) * posterior.particles[i].alpha;
  }
  for (std::size_t i = 0; i < posterior.particles.size(); ++i) {
    m.sd.sigma +=
        w(static_cast<Eigen::Index>(i)) * std::pow(posterior.particles[i].sigma - m.mean.sigma, 2);
    m.sd.alpha +=
        w(static_cast<Eigen::Index>(i)) * std::pow(posterior.particles[i].alpha - m.mean.alpha, 2);
  }
  m.sd.sigma = std::sqrt(m.sd.sigma);
  m.sd.alpha = std::sqrt(m.sd.alpha);
  return m;
}

TEST(SmcScheme, LabelNamesEveryParameterAndTheDefaultListUsesTheStudysKernelOnly) {
  register_builtin_methods();
  EXPECT_EQ(SchemeRegistry::instance().parse("smc/exponential", "test").label(),
            "smc:ess=0.5:moves=2:particles=160:seed=1:shown=8:steps=48/exponential:gamma=10");
  int smc_methods = 0;
  for (const std::string& method : SchemeRegistry::instance().default_methods()) {
    if (method.rfind("smc", 0) == 0) ++smc_methods;
  }
  EXPECT_EQ(smc_methods, 1);
}

TEST(SmcScheme, RecoversAnOffGridThetaFromRlDataWithinItsPosteriorSpread) {
  // Off the grid in both coordinates (the nearest cell is (0.85, 0.65)), on two obstacle sets.
  const FieldParameters truth{0.83, 0.62};
  for (const std::uint64_t set : {1u, 4u}) {
    const RunPosterior posterior =
        fit(rl_run(truth, 400, set), "smc:particles=200:steps=40/exponential");
    const Moments m = moments(posterior);
    SCOPED_TRACE("set " + std::to_string(set));
    // Importance weights normalised, ESS at least the stage target.
    EXPECT_NEAR(posterior.log_weights.array().exp().sum(), 1.0, 1e-12);
    EXPECT_GE(posterior.effective_sample_size, 0.5 * 200 - 1e-9);
    EXPECT_LE(posterior.effective_sample_size, 200.0 + 1e-9);
    // The truth within 4 posterior standard deviations (plus the prior box's 1% for a spread
    // that the RL argmax's plateaus can make very small), and the population far narrower
    // than the prior (sd of U(0.05, 1.4) is 0.39, of U(0, 1) 0.29).
    EXPECT_LT(std::abs(m.mean.sigma - truth.sigma), 4.0 * m.sd.sigma + 0.014);
    EXPECT_LT(std::abs(m.mean.alpha - truth.alpha), 4.0 * m.sd.alpha + 0.01);
    EXPECT_LT(m.sd.sigma, 0.15);
    EXPECT_LT(m.sd.alpha, 0.1);
  }
}

TEST(SmcScheme, PerStepOutputIsNormalisedAndOffTheSupport) {
  NullSink sink;
  fit(rl_run({0.55, 0.72}, 120, 2), "smc:particles=50:steps=10:shown=5/gaussian", &sink);
  EXPECT_EQ(sink.steps, 120);
  EXPECT_NEAR(sink.total_probability, 120.0, 1e-9);
  EXPECT_FALSE(sink.on_support);
}

TEST(SmcScheme, SameSeedSameBytesWhateverRunsBesideItAndAnotherSeedDiffers) {
  const Trajectory run = rl_run({0.55, 0.72}, 200, 3);
  const std::string label = "smc:particles=60:steps=16/exponential";
  const RunPosterior alone = fit(run, label);
  RunPosterior first;
  RunPosterior second;
  std::thread a([&] { first = fit(run, label); });
  std::thread b([&] { second = fit(run, label); });
  a.join();
  b.join();
  for (const RunPosterior* other : {&first, &second}) {
    ASSERT_EQ(other->particles.size(), alone.particles.size());
    for (std::size_t i = 0; i < alone.particles.size(); ++i) {
      EXPECT_EQ(other->particles[i].sigma, alone.particles[i].sigma);
      EXPECT_EQ(other->particles[i].alpha, alone.particles[i].alpha);
    }
    EXPECT_EQ(other->log_weights, alone.log_weights);
  }
  const RunPosterior reseeded = fit(run, "smc:particles=60:seed=2:steps=16/exponential");
  EXPECT_NE(reseeded.particles.front().sigma, alone.particles.front().sigma);
}

TEST(SmcScheme, SystematicResamplingKeepsEachParticleWithinOneOfItsExpectedCount) {
  Eigen::VectorXd weights(4);
  weights << 0.1, 0.45, 0.05, 0.4;
  std::mt19937_64 generator(7);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<int> picks = systematic_resample(weights, 20, generator);
    ASSERT_EQ(picks.size(), 20u);
    for (int i = 0; i < 4; ++i) {
      const auto count = std::count(picks.begin(), picks.end(), i);
      EXPECT_LE(std::abs(static_cast<double>(count) - 20 * weights(i)), 1.0);
    }
  }
}

TEST(UniformPrior, HullOfTheStudyGridAndItsDraws) {
  const UniformPrior hull = GridPrior::study_grid().hull();
  EXPECT_DOUBLE_EQ(hull.sigma_low(), 0.05);
  EXPECT_NEAR(hull.sigma_high(), 1.4, 1e-12);
  EXPECT_DOUBLE_EQ(hull.alpha_low(), 0.0);
  EXPECT_NEAR(hull.alpha_high(), 1.0, 1e-12);
  std::mt19937_64 generator(3);
  const auto draws = hull.sample(2000, generator);
  double mean_alpha = 0.0;
  for (const FieldParameters& theta : draws) {
    EXPECT_TRUE(hull.contains(theta));
    mean_alpha += theta.alpha / 2000;
  }
  // Mean of U(0, 1) from 2000 draws: standard error 0.0065; 4 of them.
  EXPECT_NEAR(mean_alpha, 0.5, 0.026);
  EXPECT_TRUE(std::isinf(hull.log_density({0.01, 0.5})));
  EXPECT_THROW(UniformPrior(0.0, 1.0, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace abcirl
