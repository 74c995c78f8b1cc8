#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/error.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

bool successful_status(const std::string& status) {
  return status == "SUCCESS" || status == "XTOL_REACHED" || status == "FTOL_REACHED" ||
         status == "MAXEVAL_REACHED";
}

// The pooled MLE of the AI-1 run; also the timing SPEC.md 6's callers budget for (reported,
// not asserted: timings are not pass/fail, STYLE.md 8).
TEST(LikelihoodPooledMle, FitsTheAiOneRun) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = all_steps(run);
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const PooledFit fit = fit_pooled_mle(run, steps);
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::cout << "[ measured ] AI 1 pooled MLE: sigma " << fit.sigma << " (se " << fit.se_sigma
            << "), alpha " << fit.alpha << " (se " << fit.se_alpha << "), beta " << fit.beta
            << " (se of log beta " << fit.se_log_beta << "), NLL " << fit.nll << " (uniform "
            << fit.uniform_nll << "); " << fit.global_status << " / " << fit.status << "; "
            << fit.profile_evaluations << " profile and " << fit.nll_evaluations
            << " NLL evaluations; " << cpu << " s CPU, " << wall << " s wall\n";
  ::testing::Test::RecordProperty("fit_cpu_seconds", std::to_string(cpu));

  EXPECT_EQ(fit.n_steps, 2000);
  EXPECT_TRUE(successful_status(fit.status)) << fit.status;
  EXPECT_TRUE(successful_status(fit.global_status)) << fit.global_status;
  EXPECT_TRUE(fit.se_note.empty()) << fit.se_note;
  EXPECT_GT(fit.se_sigma, 0.0);
  EXPECT_GT(fit.se_alpha, 0.0);
  EXPECT_GT(fit.se_log_beta, 0.0);
  EXPECT_TRUE(fit.covariance.allFinite());
  // The APF controller is not the LMDP, but its sigma and alpha are recovered closely.
  EXPECT_NEAR(fit.sigma, 0.55, 0.05);
  EXPECT_NEAR(fit.alpha, 0.72, 0.05);
  EXPECT_GT(fit.beta, 1000.0);
  EXPECT_LT(fit.beta, 1e5);
  EXPECT_LT(fit.nll, 6000.0);
  EXPECT_TRUE(testing::near(fit.uniform_nll, 2000 * std::log(360.0), 1e-9));

  // The profile: reported on its grid over the global stage's steps (every 4th of 2000, for
  // LikelihoodOptions::scan_steps = 500), equal there to the weight fit on those steps; its
  // best grid sigma is one next to the optimum.
  const std::vector<double> grid = default_profile_sigmas();
  ASSERT_EQ(fit.scan_stride, 4);
  ASSERT_EQ(fit.profile.size(), grid.size());
  std::size_t best_grid = 0;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    EXPECT_EQ(fit.profile[k].first, grid[k]);
    if (fit.profile[k].second < fit.profile[best_grid].second) best_grid = k;
  }
  EXPECT_LE(std::abs(grid[best_grid] - fit.sigma), 0.1) << "best grid sigma " << grid[best_grid];
  std::vector<int> scan_steps;
  for (std::size_t k = 0; k < steps.size(); k += 4) scan_steps.push_back(steps[k]);
  LikelihoodData scan(run, scan_steps);
  scan.set_sigma(0.55);
  const WeightFit at_truth = fit_weights(scan, {}, lmdp_weights(0.5, 1.0));
  EXPECT_TRUE(testing::near(fit.profile[5].second, at_truth.nll, 1e-5));
  LikelihoodData data(run, steps);
  // A local minimum of the profile in sigma.
  for (const double offset : {-0.01, 0.01}) {
    data.set_sigma(fit.sigma + offset);
    EXPECT_GT(fit_weights(data, {}, lmdp_weights(fit.alpha, fit.beta)).nll, fit.nll);
  }
  data.set_sigma(fit.sigma);
  EXPECT_TRUE(testing::near(data.nll(lmdp_weights(fit.alpha, fit.beta)), fit.nll, 1e-6));
  EXPECT_GT(fit.profile_evaluations, static_cast<int>(grid.size()));
  EXPECT_GT(fit.nll_evaluations, fit.profile_evaluations);
}

// The global stage on every 4th step (the default) and on every step lead the polish, which
// always uses every step, to the same optimum, within the polish's tolerance in sigma.
TEST(LikelihoodPooledMle, ScanOnASubsampleFindsTheSameOptimum) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = all_steps(run);
  const PooledFit subsampled = fit_pooled_mle(run, steps);
  LikelihoodOptions every_step;
  every_step.scan_steps = 0;
  const PooledFit full = fit_pooled_mle(run, steps, every_step);
  EXPECT_EQ(subsampled.scan_stride, 4);
  EXPECT_EQ(full.scan_stride, 1);
  EXPECT_NEAR(subsampled.sigma, full.sigma, 2 * every_step.sigma_tolerance);
  EXPECT_TRUE(testing::near(subsampled.alpha, full.alpha, 1e-3));
  EXPECT_TRUE(testing::near(subsampled.beta, full.beta, 0.0, 0.01));
  EXPECT_TRUE(testing::near(subsampled.nll, full.nll, 0.01));
  // Fewer field terms: the scan's 23 sigmas cost a quarter each.
  EXPECT_LT(subsampled.field_terms, full.field_terms);
  std::cout << "[ measured ] scan on every 4th step: sigma " << subsampled.sigma << ", NLL "
            << subsampled.nll << ", " << subsampled.field_terms << " field terms; on every step: "
            << "sigma " << full.sigma << ", NLL " << full.nll << ", " << full.field_terms << "\n";
}

TEST(LikelihoodPooledMle, EmptySubsetGivesNanEstimatesWithANote) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> none;
  const PooledFit fit = fit_pooled_mle(run, none);
  EXPECT_EQ(fit.n_steps, 0);
  EXPECT_TRUE(std::isnan(fit.sigma) && std::isnan(fit.alpha) && std::isnan(fit.beta));
  EXPECT_TRUE(std::isnan(fit.nll) && std::isnan(fit.se_sigma) && std::isnan(fit.se_log_beta));
  EXPECT_EQ(fit.status, "no-steps");
  EXPECT_FALSE(fit.note.empty());
  EXPECT_TRUE(fit.profile.empty());
  EXPECT_EQ(fit.nll_evaluations, 0);
  // Experiment 1 has no secondary steps: the subset the pipeline hands over is empty.
  EXPECT_TRUE(steps_of(run, ControllerRole::kSecondary).empty());
}

TEST(LikelihoodPooledMle, RejectsBadOptions) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = {0, 1, 2};
  const auto rejects = [&](auto change) {
    LikelihoodOptions options;
    change(options);
    EXPECT_THROW(options.validate(), InputError);
    EXPECT_THROW(fit_pooled_mle(run, steps, options), InputError);
  };
  rejects([](LikelihoodOptions& o) { o.global_algorithm = "LD_LBFGS"; });
  rejects([](LikelihoodOptions& o) { o.global_algorithm = "GN_NO_SUCH_THING"; });
  rejects([](LikelihoodOptions& o) { o.global_algorithm = "GN_MLSL"; });
  rejects([](LikelihoodOptions& o) { o.local_algorithm = "GN_DIRECT_L"; });
  rejects([](LikelihoodOptions& o) { o.sigma_max = o.sigma_min; });
  rejects([](LikelihoodOptions& o) { o.sigma_min = 0.0; });
  rejects([](LikelihoodOptions& o) { o.weights.alpha_max = 1.5; });
  rejects([](LikelihoodOptions& o) { o.weights.beta_min = 0.0; });
  rejects([](LikelihoodOptions& o) { o.local_evaluations = 0; });
  rejects([](LikelihoodOptions& o) { o.sigma_tolerance = -1.0; });
  rejects([](LikelihoodOptions& o) { o.profile_sigmas = {0.5, -0.1}; });
  rejects([](LikelihoodOptions& o) { o.scan_steps = -1; });
  try {
    LikelihoodOptions options;
    options.local_algorithm = "LN_NOPE";
    options.validate();
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("local_algorithm"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("LN_NOPE"), std::string::npos);
  }
  const std::vector<int> outside = {run.size()};
  EXPECT_THROW(fit_pooled_mle(run, outside), InputError);
}

// A failure inside the optimisation reaches the caller as NumericalError with its reason, not
// as a number.
TEST(LikelihoodPooledMle, SolverFailureThrowsNumericalError) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = testing::spread_steps(100, run.size());
  LikelihoodOptions options;
  options.weight_solver.max_iterations = 1;
  try {
    fit_pooled_mle(run, steps, options);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("no convergence"), std::string::npos) << error.what();
  }
  options = {};
  options.profile_sigmas.clear();  // the first failure then happens inside NLopt's callback
  options.weight_solver.max_iterations = 1;
  EXPECT_THROW(fit_pooled_mle(run, steps, options), NumericalError);
}

// Any set of step indices: a window gives the same fit as a trajectory of just those steps.
TEST(LikelihoodPooledMle, FitsAnySubsetOfSteps) {
  const Trajectory& run = testing::ai1_run();
  std::vector<int> window(300);
  std::iota(window.begin(), window.end(), 700);
  Trajectory part;
  for (const int k : window) {
    part.transitions.push_back(run.transitions[static_cast<std::size_t>(k)]);
    part.obstacles.push_back(run.obstacles[static_cast<std::size_t>(k)]);
  }
  LikelihoodOptions options;
  options.profile_sigmas = {0.25, 0.55, 0.85};
  const PooledFit on_window = fit_pooled_mle(run, window, options);
  const PooledFit on_part = fit_pooled_mle(part, all_steps(part), options);
  EXPECT_EQ(on_window.n_steps, 300);
  EXPECT_EQ(on_window.sigma, on_part.sigma);
  EXPECT_EQ(on_window.alpha, on_part.alpha);
  EXPECT_EQ(on_window.nll, on_part.nll);
  EXPECT_EQ(on_window.profile.size(), 3u);

  // steps_of splits a switching run into its two controllers' steps.
  SwitchingController controller({0.55, 0.72}, {0.55, 1.0});
  WorldOptions world;
  world.max_transitions = 400;
  const Trajectory switching = simulate(world, generate_obstacle_set(1), controller);
  const std::vector<int> primary = steps_of(switching, ControllerRole::kPrimary);
  const std::vector<int> secondary = steps_of(switching, ControllerRole::kSecondary);
  EXPECT_EQ(primary.size() + secondary.size(), static_cast<std::size_t>(switching.size()));
  EXPECT_FALSE(secondary.empty());
}

TEST(LikelihoodPooledMle, StandardErrorsAreNotAvailableOnABound) {
  const Trajectory sample = testing::resample_headings(
      testing::ai1_run(), testing::spread_steps(200, 2000), {0.55, 0.72}, 3000.0, 7);
  const std::vector<int> steps = all_steps(sample);
  LikelihoodOptions options;
  options.profile_sigmas.clear();
  options.sigma_min = 0.7;  // the truth, 0.55, lies below
  const PooledFit on_sigma_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_NEAR(on_sigma_bound.sigma, 0.7, 2e-4);
  EXPECT_TRUE(std::isnan(on_sigma_bound.se_sigma) && std::isnan(on_sigma_bound.se_alpha));
  EXPECT_NE(on_sigma_bound.se_note.find("sigma at its bound"), std::string::npos);
  EXPECT_NE(on_sigma_bound.note.find(on_sigma_bound.se_note), std::string::npos);
  options = {};
  options.profile_sigmas.clear();
  options.weights.alpha_max = 0.5;
  const PooledFit on_alpha_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_NEAR(on_alpha_bound.alpha, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(on_alpha_bound.se_log_beta));
  EXPECT_NE(on_alpha_bound.se_note.find("alpha at its bound"), std::string::npos);
}

// Headings drawn from the LMDP's own policy at known (sigma, alpha, beta), at the AI-1 run's
// states: the MLE recovers them, within a tolerance that shrinks as 1 / sqrt(n).
struct TrueParameters {
  double sigma;
  double alpha;
  double beta;
  // About five standard errors at n = 2000 (measured), for sigma, alpha and log beta.
  double sigma_tolerance;
  double alpha_tolerance;
  double log_beta_tolerance;
};

TEST(LikelihoodConsistency, RecoversTheParametersOfItsOwnPolicy) {
  const Trajectory& run = testing::ai1_run();
  const TrueParameters cases[] = {{0.55, 0.72, 3000.0, 0.015, 0.010, 0.16},
                                  {1.00, 0.50, 500.0, 0.15, 0.06, 0.20},
                                  {0.30, 0.90, 8000.0, 0.012, 0.025, 0.30}};
  std::uint64_t seed = 11;
  for (const TrueParameters& truth : cases) {
    std::vector<double> se_sigma;
    for (const int n : {300, 2000}) {
      const Trajectory sample =
          testing::resample_headings(run, testing::spread_steps(n, run.size()),
                                     {truth.sigma, truth.alpha}, truth.beta, seed++);
      const PooledFit fit = fit_pooled_mle(sample, all_steps(sample));
      const double scale = std::sqrt(2000.0 / n);
      const std::string label = "truth (" + std::to_string(truth.sigma) + ", " +
                                std::to_string(truth.alpha) + ", " + std::to_string(truth.beta) +
                                "), n = " + std::to_string(n);
      EXPECT_NEAR(fit.sigma, truth.sigma, truth.sigma_tolerance * scale) << label;
      EXPECT_NEAR(fit.alpha, truth.alpha, truth.alpha_tolerance * scale) << label;
      EXPECT_NEAR(std::log(fit.beta), std::log(truth.beta), truth.log_beta_tolerance * scale)
          << label;
      EXPECT_TRUE(fit.se_note.empty()) << label << ": " << fit.se_note;
      se_sigma.push_back(fit.se_sigma);
      std::cout << "[ measured ] " << label << ": sigma " << fit.sigma << " +- " << fit.se_sigma
                << ", alpha " << fit.alpha << " +- " << fit.se_alpha << ", beta " << fit.beta
                << " (log +- " << fit.se_log_beta << ")\n";
    }
    // Standard errors shrink about as 1 / sqrt(n) (sqrt(300 / 2000) = 0.39).
    EXPECT_LT(se_sigma[1], 0.7 * se_sigma[0]);
  }
}

// Over repeated fixed-seed samples, the 95% intervals estimate +- 1.96 se cover the truth at
// about the stated rate, and the standardised errors have about unit spread.
TEST(LikelihoodConsistency, StandardErrorsCoverTheTruth) {
  const Trajectory& run = testing::ai1_run();
  const TrueParameters truth{0.55, 0.72, 3000.0, 0, 0, 0};
  constexpr int kReplicates = 30;
  constexpr int kSteps = 300;
  const std::vector<int> states = testing::spread_steps(kSteps, run.size());
  int covered[3] = {0, 0, 0};
  double squared[3] = {0.0, 0.0, 0.0};
  for (int r = 0; r < kReplicates; ++r) {
    const Trajectory sample = testing::resample_headings(
        run, states, {truth.sigma, truth.alpha}, truth.beta, 5000 + static_cast<unsigned>(r));
    const PooledFit fit = fit_pooled_mle(sample, all_steps(sample));
    ASSERT_TRUE(fit.se_note.empty()) << "replicate " << r << ": " << fit.se_note;
    const double z[3] = {(fit.sigma - truth.sigma) / fit.se_sigma,
                         (fit.alpha - truth.alpha) / fit.se_alpha,
                         (std::log(fit.beta) - std::log(truth.beta)) / fit.se_log_beta};
    for (int i = 0; i < 3; ++i) {
      covered[i] += std::abs(z[i]) <= 1.959964 ? 1 : 0;
      squared[i] += z[i] * z[i];
    }
  }
  // 95% of 30 is 28.5 with a binomial sd of 1.19; at least 24 (3.8 sd below) must cover.
  const char* names[3] = {"sigma", "alpha", "log beta"};
  for (int i = 0; i < 3; ++i) {
    const double rms = std::sqrt(squared[i] / kReplicates);
    std::cout << "[ measured ] " << names[i] << ": " << covered[i] << "/" << kReplicates
              << " intervals cover the truth, rms z " << rms << "\n";
    EXPECT_GE(covered[i], 24) << names[i];
    EXPECT_GT(rms, 0.6) << names[i];
    EXPECT_LT(rms, 1.5) << names[i];
  }
}

}  // namespace
}  // namespace abcirl
