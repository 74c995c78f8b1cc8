#include <cmath>

#include <gtest/gtest.h>

#include <abcirl/controllers/rl_controller.h>
#include <abcirl/likelihood/lmdp_policy.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/reference_check.h>
#include <abcirl/likelihood/reference_posterior.h>
#include <abcirl/world/obstacles.h>

namespace abcirl {
namespace {

Trajectory lmdp_run(FieldParameters theta, double beta, int steps, std::uint64_t seed) {
  WorldOptions options;
  options.max_transitions = steps;
  LmdpPolicy policy(theta, beta, seed);
  return simulate(options, generate_obstacle_set(1), policy);
}

std::vector<double> centres(double low, double high, int bins) {
  std::vector<double> values;
  for (int k = 0; k < bins; ++k) values.push_back(low + (k + 0.5) * (high - low) / bins);
  return values;
}

// The same posterior by brute force: at each sigma centre, the double integral over alpha in
// each bin (8 midpoints) and log beta in [log 1e-2, log 1e6] (the trapezoid rule, 160 points),
// every point an exact NLL.
Eigen::MatrixXd direct_posterior(const Trajectory& run, const std::vector<double>& sigmas,
                                 const std::vector<double>& alphas, int alpha_points = 8) {
  const std::vector<int> steps = all_steps(run);
  LikelihoodData data(run, steps);
  const double h = alphas[1] - alphas[0];
  constexpr int kBetaPoints = 160;
  const double low = std::log(1e-2);
  const double high = std::log(1e6);
  Eigen::MatrixXd log_mass(sigmas.size(), alphas.size());
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    data.set_sigma(sigmas[i]);
    for (std::size_t j = 0; j < alphas.size(); ++j) {
      std::vector<double> terms;
      for (int a = 0; a < alpha_points; ++a) {
        const double alpha = alphas[j] - 0.5 * h + (a + 0.5) * h / alpha_points;
        for (int b = 0; b < kBetaPoints; ++b) {
          const double l = low + b * (high - low) / (kBetaPoints - 1);
          const double end = (b == 0 || b == kBetaPoints - 1) ? std::log(0.5) : 0.0;
          terms.push_back(end - data.nll(lmdp_weights(alpha, std::exp(l))));
        }
      }
      const double top = *std::max_element(terms.begin(), terms.end());
      double sum = 0.0;
      for (const double t : terms) sum += std::exp(t - top);
      log_mass(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = top + std::log(sum);
    }
  }
  Eigen::MatrixXd p = (log_mass.array() - log_mass.maxCoeff()).exp();
  return p / p.sum();
}

TEST(ReferencePosterior, LaplaceInTheWeightsAgreesWithDirectQuadrature) {
  // A run short enough that the posterior spreads over several bins (Laplace's approximation
  // is weakest where the data are few); 6 sigma rows x 10 alpha bins around the truth.
  const Trajectory run = lmdp_run({0.6, 0.55}, 300.0, 150, 3);
  const std::vector<double> sigmas = centres(0.45, 0.75, 6);
  const std::vector<double> alphas = centres(0.4, 0.7, 10);
  const ReferencePosterior reference = reference_posterior(run, all_steps(run), sigmas, alphas);
  const Eigen::MatrixXd direct = direct_posterior(run, sigmas, alphas);
  ASSERT_NEAR(reference.probability.sum(), 1.0, 1e-12);
  // Total variation distance between the two bin distributions.
  const double tv = 0.5 * (reference.probability - direct).cwiseAbs().sum();
  EXPECT_LT(tv, 0.03);  // 0.013 measured; the delta method in alpha gave 0.041
  EXPECT_GT(reference.evaluations, 0);

  // check_reference_posterior's brute force along the bins' central rays (each ray's mode, 11
  // points 1.2 sd of log beta apart) agrees with the fixed 160-point quadrature on those rays,
  // and finds Laplace about as far from it as the 8-ray comparison above.
  const ReferenceCheck check =
      check_reference_posterior(run, all_steps(run), sigmas, alphas, reference);
  const Eigen::MatrixXd central = direct_posterior(run, sigmas, alphas, 1);
  EXPECT_LT(0.5 * (check.brute_force - central).cwiseAbs().sum(), 0.002);
  EXPECT_LT(check.total_variation, 0.03);
  EXPECT_GT(check.total_variation, 0.0);
  EXPECT_GE(check.bins, 30);
  EXPECT_GT(check.evaluations, check.bins * 11);
  EXPECT_LT(std::abs(check.mean_difference.sigma), 0.01);
  EXPECT_LT(std::abs(check.mean_difference.alpha), 0.01);
  EXPECT_LT(std::abs(check.sd_difference.sigma), 0.01);
  EXPECT_LT(std::abs(check.sd_difference.alpha), 0.01);
}

TEST(ReferencePosterior, ConcentratesOnTheTruthOfWellSpecifiedData) {
  const FieldParameters truth{0.71, 0.63};
  const Trajectory run = lmdp_run(truth, 1000.0, 300, 2);
  const std::vector<double> sigmas = centres(0.05, 1.4, 54);
  const std::vector<double> alphas = centres(0.0, 1.0, 40);
  const ReferencePosterior reference = reference_posterior(run, all_steps(run), sigmas, alphas);
  double mean_sigma = 0.0;
  double mean_alpha = 0.0;
  for (Eigen::Index i = 0; i < reference.probability.rows(); ++i) {
    for (Eigen::Index j = 0; j < reference.probability.cols(); ++j) {
      mean_sigma += reference.probability(i, j) * sigmas[static_cast<std::size_t>(i)];
      mean_alpha += reference.probability(i, j) * alphas[static_cast<std::size_t>(j)];
    }
  }
  // Within two bins of the truth (bins 0.025 wide).
  EXPECT_NEAR(mean_sigma, truth.sigma, 0.05);
  EXPECT_NEAR(mean_alpha, truth.alpha, 0.05);
}

TEST(LmdpPolicy, AtAHugeBetaItIsTheRlControllerAndItsDrawsAreSeeded) {
  WorldOptions options;
  options.max_transitions = 80;
  LmdpPolicy sharp({0.55, 0.72}, 1e9, 1);
  RlController rl({0.55, 0.72});
  const Trajectory a = simulate(options, generate_obstacle_set(4), sharp);
  const Trajectory b = simulate(options, generate_obstacle_set(4), rl);
  ASSERT_EQ(a.size(), b.size());
  for (int t = 0; t < a.size(); ++t) {
    EXPECT_EQ(a.transitions[static_cast<std::size_t>(t)].heading,
              b.transitions[static_cast<std::size_t>(t)].heading);
  }
  LmdpPolicy first({0.55, 0.72}, 50.0, 9);
  LmdpPolicy second({0.55, 0.72}, 50.0, 9);
  LmdpPolicy other({0.55, 0.72}, 50.0, 10);
  const Trajectory x = simulate(options, generate_obstacle_set(4), first);
  const Trajectory y = simulate(options, generate_obstacle_set(4), second);
  const Trajectory z = simulate(options, generate_obstacle_set(4), other);
  int same = 0;
  int differ = 0;
  for (int t = 0; t < std::min(x.size(), z.size()); ++t) {
    EXPECT_EQ(x.transitions[static_cast<std::size_t>(t)].heading,
              y.transitions[static_cast<std::size_t>(t)].heading);
    (x.transitions[static_cast<std::size_t>(t)].heading ==
             z.transitions[static_cast<std::size_t>(t)].heading
         ? same
         : differ)++;
  }
  EXPECT_GT(differ, same);  // at beta 50 a heading is spread over tens of degrees
}

}  // namespace
}  // namespace abcirl
