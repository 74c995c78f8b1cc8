#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>

#include <gtest/gtest.h>

#include "particle_test_support.h"
#include "support/test_support.h"
#include <abcirl/abc/smc_scheme.h>
#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {
namespace {

using testing::expect_same_bytes_per_seed;
using testing::fit;
using testing::moments;
using testing::Moments;
using testing::NullSink;
using testing::rl_run;

TEST(SmcScheme, LabelNamesEveryParameterAndTheDefaultListUsesTheStudysKernelOnly) {
  register_builtin_methods();
  EXPECT_EQ(SchemeRegistry::instance().parse("smc/exponential", "test").label(),
            "smc:ess=0.5:moves=4:particles=400:seed=1:shown=8:spacing=1/exponential:gamma=10");
  int smc_methods = 0;
  for (const std::string& method : SchemeRegistry::instance().default_methods()) {
    if (method.rfind("smc:", 0) == 0) ++smc_methods;
  }
  EXPECT_EQ(smc_methods, 1);
}

TEST(SmcScheme, RefusesAPopulationAboveItsLargest) {
  register_builtin_methods();
  const std::string too_many = "smc:particles=" + std::to_string(kMaxSmcParticles + 1);
  EXPECT_NE(testing::input_error_of([&] {
              SchemeRegistry::instance().parse(too_many + "/exponential", "test");
            }).find(std::to_string(kMaxSmcParticles + 1)),
            std::string::npos);
  EXPECT_NO_THROW(SchemeRegistry::instance().parse(
      "smc:particles=" + std::to_string(kMaxSmcParticles) + "/exponential", "test"));
}

TEST(SmcScheme, RecoversAnOffGridThetaFromRlDataWithinItsPosteriorSpread) {
  // Off the grid in both coordinates (the nearest cell is (0.85, 0.65)), on two obstacle sets.
  const FieldParameters truth{0.83, 0.62};
  for (const std::uint64_t set : {1u, 4u}) {
    const RunPosterior posterior = fit(rl_run(truth, 400, set), "smc/exponential");
    const Moments m = moments(posterior);
    SCOPED_TRACE("set " + std::to_string(set));
    // Importance weights normalised, ESS at least the resampling threshold.
    EXPECT_NEAR(posterior.log_weights.array().exp().sum(), 1.0, 1e-12);
    EXPECT_GE(posterior.effective_sample_size, 0.5 * 400 - 1e-9);
    EXPECT_LE(posterior.effective_sample_size, 400.0 + 1e-9);
    // The truth within 4 posterior standard deviations (plus the prior box's 1% for a spread
    // that the RL argmax's plateaus can make very small), and the population far narrower
    // than the prior (sd of U(0.05, 1.4) is 0.39, of U(0, 1) 0.29).
    EXPECT_LT(std::abs(m.mean.sigma - truth.sigma), 4.0 * m.sd.sigma + 0.014);
    EXPECT_LT(std::abs(m.mean.alpha - truth.alpha), 4.0 * m.sd.alpha + 0.01);
    EXPECT_LT(m.sd.sigma, 0.15);
    EXPECT_LT(m.sd.alpha, 0.1);
  }
}

// Checks every step's output against the RL controller run afresh at its particles.
class HeadingCheckingSink : public NullSink {
 public:
  void consume(std::size_t method, const StepEvidence& evidence, const StepPosterior& posterior,
               int one_step_ahead) override {
    NullSink::consume(method, evidence, posterior, one_step_ahead);
    const std::vector<int> fresh = evidence.simulate(*posterior.particles);
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      ++headings;
      if (fresh[i] != posterior.headings[i]) ++mismatches;
    }
    outputs.push_back(posterior.log_probability);
    particles.push_back(*posterior.particles);
  }
  long long headings = 0;
  long long mismatches = 0;
  std::vector<Eigen::VectorXd> outputs;
  std::vector<std::vector<FieldParameters>> particles;
};

TEST(SmcScheme, PerStepOutputIsNormalisedOffTheSupportWithTheRlHeadingsOfItsParticles) {
  HeadingCheckingSink sink;
  fit(rl_run({0.55, 0.72}, 120, 2), "smc:particles=50:shown=5/gaussian", &sink);
  EXPECT_EQ(sink.steps, 120);
  EXPECT_NEAR(sink.total_probability, 120.0, 1e-9);
  EXPECT_FALSE(sink.on_support);
  // The headings come from the lattice's pieces in alpha, the fresh ones from rl_heading: they
  // differ only within rounding of a crossing of two boundary states' values.
  EXPECT_GE(sink.headings, 120);
  EXPECT_LE(sink.mismatches, sink.headings / 1000) << sink.mismatches << " of " << sink.headings;
}

TEST(SmcScheme, EachStepsOutputSeesOnlyTheStepsUpToIt) {
  // Data tempering: the output at step t is the posterior of steps 0..t, so a run cut after
  // step 59 gives the same outputs for steps 0..59 as the whole run.
  const Trajectory run = rl_run({0.7, 0.6}, 150, 3);
  Trajectory cut = run;
  cut.transitions.resize(60);
  cut.obstacles.resize(60);
  HeadingCheckingSink whole;
  HeadingCheckingSink part;
  fit(run, "smc:particles=80/exponential", &whole);
  fit(cut, "smc:particles=80/exponential", &part);
  ASSERT_EQ(part.outputs.size(), 60u);
  for (std::size_t t = 0; t < 60; ++t) {
    EXPECT_EQ(part.outputs[t], whole.outputs[t]) << "step " << t;
    ASSERT_EQ(part.particles[t].size(), whole.particles[t].size());
    for (std::size_t i = 0; i < part.particles[t].size(); ++i) {
      EXPECT_EQ(part.particles[t][i].sigma, whole.particles[t][i].sigma);
      EXPECT_EQ(part.particles[t][i].alpha, whole.particles[t][i].alpha);
    }
  }
}

TEST(SmcScheme, SameSeedSameBytesWhateverRunsBesideItAndAnotherSeedDiffers) {
  expect_same_bytes_per_seed(rl_run({0.55, 0.72}, 200, 3), "smc:particles=60/exponential",
                             "smc:particles=60:seed=2/exponential");
}

TEST(SmcScheme, ALargePopulationStopsWithinASecondOfAnInterrupt) {
  // In a child process (the interrupt flag is process-wide and stays set): the largest
  // population on a 2000-step run, SIGINT after 1 s; the run must end in Interrupted within
  // 1 s of the signal.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_interrupt_handlers();
        const Trajectory run = rl_run({0.55, 0.72}, 2000, 1);
        const std::string label =
            "smc:particles=" + std::to_string(kMaxSmcParticles) + "/exponential";
        std::chrono::steady_clock::time_point sent;
        std::thread interrupter([&] {
          std::this_thread::sleep_for(std::chrono::milliseconds(1000));
          sent = std::chrono::steady_clock::now();
          std::raise(SIGINT);
        });
        int code = 2;  // finished without noticing
        try {
          fit(run, label);
        } catch (const Interrupted&) {
          const auto late = std::chrono::steady_clock::now() - sent;
          code = late < std::chrono::seconds(1) ? 0 : 1;
        }
        interrupter.join();
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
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
