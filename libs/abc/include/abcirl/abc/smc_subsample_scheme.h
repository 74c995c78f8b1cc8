#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <abcirl/abc/forecast.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/particles.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// Settings of SmcSubsampleScheme; each is a key of the method label
/// ("smc-subsample:particles=128:...").
struct SmcSubsampleOptions {
  int particles = 160;        ///< N, the population size
  int data_steps = 48;        ///< D, steps of the run used as data, evenly spaced
  double ess_fraction = 0.5;  ///< each tempering stage lowers the ESS to this share of N
  int moves = 2;              ///< Metropolis-Hastings sweeps after each resampling
  int shown = 8;              ///< particles drawn from the population for the per-step output
  std::uint64_t seed = 1;     ///< of the scheme's own std::mt19937_64, reset every run
};

/// Tempering stages at most; the last one jumps to lambda = 1 whatever its ESS (its
/// effective sample size is then reported as it is).
inline constexpr int kMaxSmcSubsampleStages = 60;

/// Largest population the "smc-subsample" label accepts: it simulates N x D x (1 + stages x
/// moves) particles, so 20,000 particles take tens of seconds (docs/performance.md).
inline constexpr int kMaxSmcSubsampleParticles = 20000;

/// ABC by sequential Monte Carlo over continuous theta = (sigma, alpha) on a subsample of the
/// run (label "smc-subsample"; the default "smc" uses every step, smc_scheme.h): a tempered SMC
/// sampler
/// with adaptive tolerances in the manner of Del Moral, Doucet & Jasra (2012), the kernel
/// playing the part of the tolerance. The whole run of T steps is the data, its sum of kernel
/// log weights estimated from D steps t_k, evenly spaced, and the ABC target is
///
///   pi_lambda(theta) prop. to prior(theta) * exp(lambda * (T / D) * sum_k log K(d_k(theta))),
///
/// d_k(theta) the distance between theta's RL prediction and the observed next position at
/// t_k (docs/model.md 4) and log K the kernel's log weight. At lambda = 1 this is the continuous
/// counterpart of the grid schemes' product pooling prod_t p_t (for the exponential kernel the
/// same function of theta, up to the subsampling of the sum). A Gaussian kernel's scale s is the
/// spread of the 140 grid cells' distances at t_k together with d_k(theta), so the target is a
/// fixed function of theta whatever the population. lambda rises from 0 (the prior) to 1 in
/// stages chosen by bisection so that each stage's importance weights keep an effective sample
/// size of ess_fraction * N; after every stage but the last the population is resampled
/// (systematic) and moved by `moves` random-walk Metropolis-Hastings sweeps whose proposal
/// covariance is (2.38^2 / 2) times the population's. The final population keeps the last
/// stage's importance weights and their ESS (run_posterior()).
///
/// Particles are simulated through StepSimulator::simulate (BoundaryFieldEvaluator, one call
/// for the whole population at a data step). Each step's output is `shown` particles drawn
/// systematically from the final population (duplicates merged, weights the multiplicities),
/// simulated through StepEvidence::simulate. The per-step posteriors see the whole run (the
/// population is fitted in begin_run), so the one-step-ahead predictor is not out of sample
/// for this scheme, and the per-step entropy is that of the shown particles (at most
/// log2(shown) bits), not comparable with a grid posterior's.
///
/// Its forecast of step t (docs/model.md 5) is the shown particles through the kernel read as a
/// distribution over the boundary states (a Gaussian kernel at the spread of the grid cells'
/// distances of step t - 1; flat at the first step). Like the per-step posteriors it is not
/// out of sample: the population has seen the whole run.
///
/// Its target is not the product over every step: the subsample's sum, scaled by T / D, is a
/// different function of theta from the whole run's (docs/model.md 4).
///
/// Single-threaded and seeded: the same run gives the same bytes whatever else runs in
/// parallel. Polls the interrupt flag at every data step of every population evaluation.
class SmcSubsampleScheme : public Scheme {
 public:
  SmcSubsampleScheme(std::unique_ptr<Kernel> kernel, SmcSubsampleOptions options);
  /// Throws std::invalid_argument when neither a continuous prior nor a grid prior is given.
  void begin_run(const RunContext& context) override;
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;
  /// stages, final ESS, mean acceptance rate of the moves, particle simulations.
  std::vector<std::pair<std::string, std::string>> run_facts() const override;
  std::optional<RunPosterior> run_posterior() const override { return population_; }

  int stages() const { return stages_; }
  long long simulations() const { return simulations_; }
  double acceptance_rate() const {
    return proposals_ == 0 ? 0.0 : static_cast<double>(accepted_) / static_cast<double>(proposals_);
  }

 private:
  /// sum_k log K(d_k(theta)) of each of `thetas`.
  Eigen::VectorXd log_likelihoods(const std::vector<FieldParameters>& thetas);
  void move(std::vector<FieldParameters>& thetas, Eigen::VectorXd& log_likelihood, double lambda,
            const Prior& prior);
  /// The D data steps and the grid cells' distances at each (data_steps_, reference_distances_).
  void choose_data_steps(const RunContext& context);
  /// Tempers N draws of `prior` from the prior to the subsampled posterior (population_).
  void temper(const Prior& prior);
  /// `shown` systematic draws of the population, equal particles merged (shown_).
  void pick_shown();

  std::unique_ptr<Kernel> kernel_;
  SmcSubsampleOptions options_;
  std::mt19937_64 generator_;
  const Trajectory* trajectory_ = nullptr;
  const StepSimulator* simulator_ = nullptr;
  std::vector<int> data_steps_;
  std::vector<Eigen::VectorXd> reference_distances_;  ///< grid cells' d at each data step
  double data_scale_ = 1.0;                           ///< T / D
  RunPosterior population_;
  std::vector<FieldParameters> shown_;
  Eigen::VectorXd shown_log_probability_;
  int stages_ = 0;
  long long simulations_ = 0;
  long long proposals_ = 0;
  long long accepted_ = 0;
  KernelForecastState forecasts_;
  mutable int headings_step_ = -1;           ///< step whose shown headings headings_ holds
  mutable std::vector<int> shown_headings_;  ///< RL headings of shown_ at that step
};

}  // namespace abcirl
