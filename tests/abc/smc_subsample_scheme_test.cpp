#include <cmath>

#include <gtest/gtest.h>

#include "particle_test_support.h"
#include <abcirl/abc/smc_subsample_scheme.h>

namespace abcirl {
namespace {

using testing::expect_same_bytes_per_seed;
using testing::fit;
using testing::moments;
using testing::Moments;
using testing::NullSink;
using testing::rl_run;

TEST(SmcSubsampleScheme, LabelNamesEveryParameterAndTheSchemeIsNotInTheDefaultList) {
  register_builtin_methods();
  EXPECT_EQ(SchemeRegistry::instance().parse("smc-subsample/exponential", "test").label(),
            "smc-subsample:ess=0.5:moves=2:particles=160:seed=1:shown=8:steps=48/"
            "exponential:gamma=10");
  for (const std::string& method : SchemeRegistry::instance().default_methods()) {
    EXPECT_NE(method.rfind("smc-subsample", 0), 0u) << method;
  }
}

TEST(SmcSubsampleScheme, RecoversAnOffGridThetaFromRlDataWithinItsPosteriorSpread) {
  // Off the grid in both coordinates (the nearest cell is (0.85, 0.65)), on two obstacle sets.
  const FieldParameters truth{0.83, 0.62};
  for (const std::uint64_t set : {1u, 4u}) {
    const RunPosterior posterior =
        fit(rl_run(truth, 400, set), "smc-subsample:particles=200:steps=40/exponential");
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

TEST(SmcSubsampleScheme, PerStepOutputIsNormalisedAndOffTheSupport) {
  NullSink sink;
  fit(rl_run({0.55, 0.72}, 120, 2), "smc-subsample:particles=50:steps=10:shown=5/gaussian", &sink);
  EXPECT_EQ(sink.steps, 120);
  EXPECT_NEAR(sink.total_probability, 120.0, 1e-9);
  EXPECT_FALSE(sink.on_support);
}

TEST(SmcSubsampleScheme, SameSeedSameBytesWhateverRunsBesideItAndAnotherSeedDiffers) {
  expect_same_bytes_per_seed(rl_run({0.55, 0.72}, 200, 3),
                             "smc-subsample:particles=60:steps=16/exponential",
                             "smc-subsample:particles=60:seed=2:steps=16/exponential");
}

}  // namespace
}  // namespace abcirl
