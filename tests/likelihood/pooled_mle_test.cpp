#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "likelihood/lmdp_samples.h"
#include "support/test_support.h"
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/error.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/scan_data.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

bool successful_status(const std::string& status) {
  return status == "SUCCESS" || status == "XTOL_REACHED" || status == "FTOL_REACHED" ||
         status == "MAXEVAL_REACHED";
}

// The pooled MLE of the AI-1 run; also the timing docs/model.md 6's callers budget for (reported,
// not asserted: a loaded machine would fail a timed test).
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
  EXPECT_EQ(fit.global_status, "skipped");  // LikelihoodOptions::global_evaluations = 0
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

  // Robust standard errors exist beside the observed-information ones; the APF demonstrator
  // is not an LMDP, so they are larger (misspecification).
  EXPECT_GT(fit.robust_se_sigma, 0.0);
  EXPECT_GT(fit.robust_se_alpha, 0.0);
  EXPECT_GT(fit.robust_se_log_beta, 0.0);
  EXPECT_GT(fit.robust_se_sigma, fit.se_sigma);
  EXPECT_TRUE(fit.robust_covariance.allFinite());
  EXPECT_TRUE(fit.sigma_identified);

  // The profile: reported on its grid over every step, from the single-precision scan, there
  // within the scan tolerance plus the certificate's margin for single precision (1e-3 + 1e-5
  // nats a step, pooled_mle.cpp) of the exact weight fit; the optimum is no worse than any grid
  // point, and the best grid sigma is next to it.
  const std::vector<double> grid = default_profile_sigmas();
  ASSERT_EQ(fit.profile.size(), grid.size());
  std::size_t best_grid = 0;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    EXPECT_EQ(fit.profile[k].first, grid[k]);
    if (fit.profile[k].second < fit.profile[best_grid].second) best_grid = k;
  }
  EXPECT_LE(std::abs(grid[best_grid] - fit.sigma), 0.1) << "best grid sigma " << grid[best_grid];
  EXPECT_LE(fit.profile_gap, 0.0);
  EXPECT_TRUE(testing::near(fit.profile_gap, fit.nll - fit.profile[best_grid].second, 1e-12));
  EXPECT_GE(fit.basins, 1);
  {
    LikelihoodData everything(run, steps);
    everything.set_sigma(0.55);
    const WeightFit at_truth = fit_weights(everything, {}, lmdp_weights(0.5, 1.0));
    const double margin = 1e-3 + 1e-5 * 2000;
    EXPECT_GE(fit.profile[5].second, at_truth.nll - margin);
    EXPECT_LE(fit.profile[5].second, at_truth.nll + LikelihoodOptions{}.scan_tolerance + margin);
  }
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

// Several sets of one run fitted at once (sharing the scan's fields) give what each set gives
// alone: the shared scan is an optimisation, not a different estimator.
TEST(LikelihoodPooledMle, JointFitsEqualSeparateFits) {
  const Trajectory& run = testing::ai1_run();
  std::vector<int> first(600);
  std::iota(first.begin(), first.end(), 0);
  std::vector<int> late(400);
  std::iota(late.begin(), late.end(), 1500);
  LikelihoodOptions options;
  const std::vector<PooledFit> joint =
      fit_pooled_mles(run, {{first, true}, {late, true}, {{}, true}, {first, false}}, options);
  ASSERT_EQ(joint.size(), 4u);
  const PooledFit alone[2] = {fit_pooled_mle(run, first, options),
                              fit_pooled_mle(run, late, options)};
  for (int k = 0; k < 2; ++k) {
    const PooledFit& a = joint[static_cast<std::size_t>(k)];
    const PooledFit& b = alone[k];
    EXPECT_EQ(a.n_steps, b.n_steps);
    EXPECT_NEAR(a.sigma, b.sigma, 1e-9) << k;
    EXPECT_TRUE(testing::near(a.alpha, b.alpha, 1e-9)) << k;
    EXPECT_TRUE(testing::near(a.beta, b.beta, 1e-9)) << k;
    EXPECT_TRUE(testing::near(a.nll, b.nll, 1e-9)) << k;
    EXPECT_TRUE(testing::near(a.se_sigma, b.se_sigma, 1e-6)) << k;
    EXPECT_TRUE(testing::near(a.robust_se_alpha, b.robust_se_alpha, 1e-6)) << k;
    ASSERT_EQ(a.profile.size(), b.profile.size());
    for (std::size_t p = 0; p < a.profile.size(); ++p) {
      EXPECT_TRUE(testing::near(a.profile[p].second, b.profile[p].second, 1e-9)) << k;
    }
  }
  EXPECT_EQ(joint[2].status, "no-steps");
  // A grid-only request stops at the scan's best grid point, solved again to the weight
  // solver's tolerance (so at most the scan tolerance below its scanned value): the refined fit
  // of the same steps is at least as good, and shares its profile.
  EXPECT_EQ(joint[3].status.rfind("grid", 0), 0u) << joint[3].status;
  EXPECT_TRUE(std::isnan(joint[3].se_sigma));
  EXPECT_LE(joint[0].nll, joint[3].nll);
  EXPECT_LE(joint[3].profile_gap, 0.0);
  EXPECT_GE(joint[3].profile_gap, -options.scan_tolerance);
  // One field evaluation per scanned sigma for all sets together: fewer terms than apart.
  long long joint_terms = 0;
  for (const PooledFit& fit : joint) joint_terms += fit.field_terms;
  EXPECT_LT(joint_terms, alone[0].field_terms + alone[1].field_terms +
                             fit_pooled_mle(run, first, options).field_terms);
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
  rejects([](LikelihoodOptions& o) { o.max_basins = 0; });
  rejects([](LikelihoodOptions& o) { o.profile_sigmas.clear(); });
  LikelihoodOptions unknown;
  unknown.local_algorithm = "LN_NOPE";
  const std::string message = testing::input_error_of([&] { unknown.validate(); });
  EXPECT_NE(message.find("local_algorithm"), std::string::npos);
  EXPECT_NE(message.find("LN_NOPE"), std::string::npos);
  const std::vector<int> outside = {run.size()};
  EXPECT_THROW(fit_pooled_mle(run, outside), InputError);
}

// A failure inside the optimisation is the fit's result, with its reason, not an exception
// that loses every other set and run, and never a number.
TEST(LikelihoodPooledMle, SolverFailureIsAFailedFitWithItsReason) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> steps = testing::spread_steps(100, run.size());
  LikelihoodOptions options;
  options.weight_solver.max_iterations = 1;
  const PooledFit failed = fit_pooled_mle(run, steps, options);
  EXPECT_EQ(failed.status, "failed");
  EXPECT_TRUE(std::isnan(failed.sigma) && std::isnan(failed.alpha) && std::isnan(failed.nll));
  EXPECT_TRUE(std::isnan(failed.se_sigma));
  EXPECT_EQ(failed.n_steps, 100);
  EXPECT_NE(failed.note.find("no convergence"), std::string::npos) << failed.note;
  // The optional NLopt global stage runs when asked, and cannot make the optimum worse.
  options = {};
  options.global_evaluations = 8;
  const PooledFit with_global = fit_pooled_mle(run, steps, options);
  EXPECT_TRUE(successful_status(with_global.global_status)) << with_global.global_status;
  EXPECT_LE(with_global.nll, fit_pooled_mle(run, steps).nll + 1e-9);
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
  options.profile_sigmas = {0.7, 1.0, 1.3};
  options.sigma_min = 0.7;  // the truth, 0.55, lies below
  const PooledFit on_sigma_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_NEAR(on_sigma_bound.sigma, 0.7, 2e-4);
  EXPECT_TRUE(on_sigma_bound.sigma_at_bound);
  EXPECT_TRUE(std::isnan(on_sigma_bound.se_sigma) && std::isnan(on_sigma_bound.se_alpha));
  EXPECT_TRUE(std::isnan(on_sigma_bound.robust_se_sigma));
  EXPECT_NE(on_sigma_bound.se_note.find("sigma at its bound"), std::string::npos);
  EXPECT_NE(on_sigma_bound.note.find(on_sigma_bound.se_note), std::string::npos);
  // The limit is named in the status itself, not only as the optimiser's XTOL_REACHED.
  EXPECT_NE(on_sigma_bound.status.find("sigma at its lower bound 0.7"), std::string::npos)
      << on_sigma_bound.status;
  options = {};
  options.weights.alpha_max = 0.5;
  const PooledFit on_alpha_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_NEAR(on_alpha_bound.alpha, 0.5, 1e-12);
  EXPECT_TRUE(on_alpha_bound.alpha_at_bound);
  EXPECT_TRUE(std::isnan(on_alpha_bound.se_log_beta));
  EXPECT_NE(on_alpha_bound.se_note.find("alpha at its bound"), std::string::npos);
  EXPECT_NE(on_alpha_bound.status.find("alpha at its upper bound 0.5"), std::string::npos)
      << on_alpha_bound.status;
  // Deterministic demonstrations: beta runs to its upper bound, read as the argmax limit.
  options = {};
  options.weights.beta_max = 50.0;  // far below the 3000 that generated the headings
  const PooledFit on_beta_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_TRUE(on_beta_bound.beta_at_bound);
  EXPECT_NE(on_beta_bound.status.find("deterministic limit"), std::string::npos)
      << on_beta_bound.status;
}

// alpha near 0: the repulsive field barely enters, the profile over sigma is flat, and sigma
// is flagged as not identified instead of being reported as a recovery.
TEST(LikelihoodPooledMle, SigmaWithoutTheFieldIsNotIdentified) {
  const Trajectory goal_only = testing::resample_headings(
      testing::ai1_run(), testing::spread_steps(300, 2000), {0.55, 0.0}, 3000.0, 17);
  LikelihoodOptions options;
  options.weights.alpha_max = 1e-6;
  const PooledFit fit = fit_pooled_mle(goal_only, all_steps(goal_only), options);
  EXPECT_FALSE(fit.sigma_identified) << fit.note;
  EXPECT_NE(fit.note.find("sigma not identified"), std::string::npos) << fit.note;
  // With the field in the data it is identified.
  const Trajectory with_field = testing::resample_headings(
      testing::ai1_run(), testing::spread_steps(300, 2000), {0.55, 0.72}, 3000.0, 17);
  EXPECT_TRUE(fit_pooled_mle(with_field, all_steps(with_field)).sigma_identified);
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

// Over 100 fixed-seed samples of the LMDP's own policy (the model well specified, the headings
// drawn independently given the states), the 95% intervals cover the truth in 90-98% of them
// for every kind: Wald intervals estimate +- 1.96 se with the observed-information, robust,
// HAC and block-bootstrap standard errors, for each parameter, and the profile-likelihood
// interval of sigma. (95% of 100 is 95 with a binomial sd of 2.2.) The measured rates are
// printed and recorded in docs/performance.md.
TEST(LikelihoodConsistency, StandardErrorsCoverTheTruth) {
  const Trajectory& run = testing::ai1_run();
  const TrueParameters truth{0.55, 0.72, 3000.0, 0, 0, 0};
  constexpr int kReplicates = 100;
  constexpr int kSteps = 300;
  constexpr int kKinds = 4;
  const std::vector<int> states = testing::spread_steps(kSteps, run.size());
  int covered[kKinds][3] = {};
  double squared[kKinds][3] = {};
  int profile_covered = 0;
  for (int r = 0; r < kReplicates; ++r) {
    const Trajectory sample = testing::resample_headings(
        run, states, {truth.sigma, truth.alpha}, truth.beta, 5000 + static_cast<unsigned>(r));
    const PooledFit fit = fit_pooled_mle(sample, all_steps(sample));
    ASSERT_TRUE(fit.se_note.empty()) << "replicate " << r << ": " << fit.se_note;
    const double error[3] = {fit.sigma - truth.sigma, fit.alpha - truth.alpha,
                             std::log(fit.beta) - std::log(truth.beta)};
    const double se[kKinds][3] = {
        {fit.se_sigma, fit.se_alpha, fit.se_log_beta},
        {fit.robust_se_sigma, fit.robust_se_alpha, fit.robust_se_log_beta},
        {fit.hac_se_sigma, fit.hac_se_alpha, fit.hac_se_log_beta},
        {fit.bootstrap_se_sigma, fit.bootstrap_se_alpha, fit.bootstrap_se_log_beta}};
    for (int kind = 0; kind < kKinds; ++kind) {
      for (int i = 0; i < 3; ++i) {
        const double z = error[i] / se[kind][i];
        covered[kind][i] += std::abs(z) <= 1.959964 ? 1 : 0;
        squared[kind][i] += z * z;
      }
    }
    ASSERT_LT(fit.profile_lower_sigma, fit.sigma) << "replicate " << r;
    ASSERT_GT(fit.profile_upper_sigma, fit.sigma) << "replicate " << r;
    profile_covered +=
        fit.profile_lower_sigma <= truth.sigma && truth.sigma <= fit.profile_upper_sigma ? 1 : 0;
  }
  const char* names[3] = {"sigma", "alpha", "log beta"};
  const char* kinds[kKinds] = {"observed-information", "robust", "HAC", "block-bootstrap"};
  for (int kind = 0; kind < kKinds; ++kind) {
    for (int i = 0; i < 3; ++i) {
      const double rms = std::sqrt(squared[kind][i] / kReplicates);
      std::cout << "[ measured ] " << kinds[kind] << " " << names[i] << ": " << covered[kind][i]
                << "/" << kReplicates << " 95% intervals cover the truth, rms z " << rms << "\n";
      EXPECT_GE(covered[kind][i], 90) << kinds[kind] << " " << names[i];
      EXPECT_LE(covered[kind][i], 98) << kinds[kind] << " " << names[i];
    }
  }
  std::cout << "[ measured ] profile-likelihood sigma: " << profile_covered << "/" << kReplicates
            << " 95% intervals cover the truth\n";
  EXPECT_GE(profile_covered, 90);
  EXPECT_LE(profile_covered, 98);
}

// The profile-likelihood interval of sigma cuts the exact profile at 1.92 nats above the
// optimum (within the 0.02 nats its ends are found to), is close to the Wald interval where the
// profile is about quadratic, and reaches the search bound where the profile stays within the
// cut up to it.
TEST(LikelihoodPooledMle, ProfileIntervalCutsTheProfileAtTheChiSquareQuantile) {
  const Trajectory sample = testing::resample_headings(
      testing::ai1_run(), testing::spread_steps(2000, 2000), {0.55, 0.72}, 3000.0, 31);
  const std::vector<int> steps = all_steps(sample);
  const PooledFit fit = fit_pooled_mle(sample, steps);
  LikelihoodData data(sample, steps);
  for (const double end : {fit.profile_lower_sigma, fit.profile_upper_sigma}) {
    data.set_sigma(end);
    const double rise = fit_weights(data, {}, lmdp_weights(fit.alpha, fit.beta)).nll - fit.nll;
    EXPECT_NEAR(rise, 1.92, 0.021) << "end " << end;
  }
  const double half_width = 0.5 * (fit.profile_upper_sigma - fit.profile_lower_sigma);
  EXPECT_NEAR(half_width / (1.959964 * fit.se_sigma), 1.0, 0.15);
  std::cout << "[ measured ] profile interval [" << fit.profile_lower_sigma << ", "
            << fit.profile_upper_sigma << "] around " << fit.sigma << ", Wald +- "
            << 1.959964 * fit.se_sigma << "; " << fit.profile_evaluations << " sigmas\n";

  LikelihoodOptions options;
  options.profile_sigmas = {0.7, 1.0, 1.3};
  options.sigma_min = 0.7;  // the truth, 0.55, lies below
  const PooledFit on_bound = fit_pooled_mle(sample, steps, options);
  EXPECT_TRUE(on_bound.sigma_at_bound);
  EXPECT_EQ(on_bound.profile_lower_sigma, 0.7);
  EXPECT_GT(on_bound.profile_upper_sigma, 0.7);
  EXPECT_LT(on_bound.profile_upper_sigma, 1.0);
}

// The fit is the global maximum on all the data: at 12 parameter points drawn with a fixed
// seed (sigma in [0.1, 1.5], alpha in [0.05, 0.95], beta log-uniform in [10, 1e4]) and two
// lengths, the fit's NLL is at most the least value of a brute-force dense profile (sigma every
// 0.01 over the whole search interval, each with the exact weight solve) + 1e-6, and at most
// the NLL at the parameters that generated the data.
TEST(LikelihoodConsistency, FitIsTheGlobalOptimumOfADenseProfile) {
  const Trajectory& run = testing::ai1_run();
  std::mt19937_64 generator(20261216);
  const LikelihoodOptions options;
  int case_index = 0;
  for (int draw = 0; draw < 12; ++draw) {
    const double sigma = 0.1 + 1.4 * testing::portable_uniform(generator);
    const double alpha = 0.05 + 0.9 * testing::portable_uniform(generator);
    const double beta = std::pow(10.0, 1.0 + 3.0 * testing::portable_uniform(generator));
    for (const int n : {300, 2000}) {
      const Trajectory sample =
          testing::resample_headings(run, testing::spread_steps(n, run.size()), {sigma, alpha},
                                     beta, 900 + static_cast<unsigned>(case_index++));
      const std::vector<int> steps = all_steps(sample);
      const PooledFit fit = fit_pooled_mle(sample, steps, options);
      LikelihoodData data(sample, steps);
      double dense_best = std::numeric_limits<double>::infinity();
      double dense_sigma = 0.0;
      LmdpWeights start = lmdp_weights(0.5, 1.0);
      for (int k = 0; k <= 145; ++k) {
        const double s = 0.05 + 0.01 * k;
        data.set_sigma(s);
        const WeightFit weights = fit_weights(data, options.weights, start, options.weight_solver);
        start = weights.weights;
        if (weights.nll < dense_best) {
          dense_best = weights.nll;
          dense_sigma = s;
        }
      }
      data.set_sigma(sigma);
      const double at_truth = data.nll(lmdp_weights(alpha, beta));
      const std::string label = "truth (" + std::to_string(sigma) + ", " + std::to_string(alpha) +
                                ", " + std::to_string(beta) + "), n = " + std::to_string(n);
      std::cout << "[ measured ] " << label << ": fit sigma " << fit.sigma << " NLL " << fit.nll
                << "; dense best sigma " << dense_sigma << " NLL " << dense_best << "; at truth "
                << at_truth << "; " << fit.basins << " basins, status " << fit.status << "\n";
      EXPECT_LE(fit.nll, dense_best + 1e-6) << label;
      EXPECT_LE(fit.nll, at_truth) << label;
      EXPECT_LE(fit.profile_gap, 0.0) << label;
    }
  }
}

// The scan runs in single precision (ScanData) and only has to rank basins: on the cases of the
// dense-profile test above, the single-precision scan and the same scan in double precision
// (LikelihoodData, same sigmas, same warm starts, same tolerance) have the same local minima in
// the same order, so the polish starts from the same basins; their values differ by far less
// than the certificate's margin (1e-3 + 1e-5 nats a step).
TEST(LikelihoodConsistency, SinglePrecisionScanFindsTheBasinsOfTheDoubleScan) {
  const Trajectory& run = testing::ai1_run();
  std::mt19937_64 generator(20261216);
  const LikelihoodOptions options;
  const std::vector<double> sigmas = scan_sigmas(options);
  double largest_difference = 0.0;
  int case_index = 0;
  for (int draw = 0; draw < 12; ++draw) {
    const double sigma = 0.1 + 1.4 * testing::portable_uniform(generator);
    const double alpha = 0.05 + 0.9 * testing::portable_uniform(generator);
    const double beta = std::pow(10.0, 1.0 + 3.0 * testing::portable_uniform(generator));
    for (const int n : {300, 2000}) {
      const Trajectory sample =
          testing::resample_headings(run, testing::spread_steps(n, run.size()), {sigma, alpha},
                                     beta, 900 + static_cast<unsigned>(case_index++));
      const std::vector<int> steps = all_steps(sample);
      LikelihoodData exact(sample, steps);
      ScanData single(sample, steps, nullptr, FieldEvaluation::kFast);
      WeightSolverOptions solver;
      solver.tolerance = options.scan_tolerance;
      std::vector<double> values[2];
      LmdpWeights start[2] = {lmdp_weights(0.5, 1.0), lmdp_weights(0.5, 1.0)};
      for (auto s = sigmas.rbegin(); s != sigmas.rend(); ++s) {
        exact.set_sigma(*s);
        single.set_sigma(*s);
        const WeightFit fits[2] = {
            fit_weights(exact, exact.all_columns(), options.weights, start[0], solver),
            fit_weights(single, exact.all_columns(), options.weights, start[1], solver)};
        for (int k = 0; k < 2; ++k) {
          values[k].insert(values[k].begin(), fits[k].nll);
          start[k] = fits[k].weights;
        }
      }
      std::vector<std::size_t> minima[2];
      for (int k = 0; k < 2; ++k) {
        std::vector<std::pair<double, std::size_t>> found;
        for (std::size_t i = 0; i < sigmas.size(); ++i) {
          const bool left = i == 0 || values[k][i] < values[k][i - 1];
          const bool right = i + 1 == sigmas.size() || values[k][i] <= values[k][i + 1];
          if (left && right) found.emplace_back(values[k][i], i);
        }
        std::stable_sort(found.begin(), found.end());
        for (const auto& [value, index] : found) minima[k].push_back(index);
      }
      double difference = 0.0;
      for (std::size_t i = 0; i < sigmas.size(); ++i) {
        difference = std::max(difference, std::abs(values[0][i] - values[1][i]));
      }
      largest_difference = std::max(largest_difference, difference);
      const std::string label = "truth (" + std::to_string(sigma) + ", " + std::to_string(alpha) +
                                ", " + std::to_string(beta) + "), n = " + std::to_string(n);
      EXPECT_EQ(minima[0], minima[1]) << label;
      EXPECT_LT(difference, 1e-3 + 1e-5 * n) << label;
    }
  }
  std::cout << "[ measured ] single against double scan: largest profile difference "
            << largest_difference << " nats\n";
}

// A fit takes at most kMaxFitSteps steps (its memory grows with them): more is an InputError
// that names the limit, before anything is allocated.
TEST(LikelihoodPooledMle, RefusesMoreStepsThanTheLimit) {
  const Trajectory& run = testing::ai1_run();
  const std::vector<int> too_many(static_cast<std::size_t>(kMaxFitSteps) + 1, 0);
  const std::string message = testing::input_error_of([&] {
    fit_pooled_mles(run, {{too_many, true}});
  });
  EXPECT_NE(message.find(std::to_string(kMaxFitSteps)), std::string::npos) << message;
  EXPECT_THROW(LikelihoodData(run, too_many), InputError);
  EXPECT_THROW(ScanData(run, too_many, nullptr, FieldEvaluation::kFast), InputError);
}

}  // namespace
}  // namespace abcirl
