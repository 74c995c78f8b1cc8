#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <abcirl/abc/forecast.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/lattice_likelihood.h>
#include <abcirl/abc/particles.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// Settings of SmcScheme; each is a key of the method label ("smc:particles=400:...").
struct SmcOptions {
  int particles = 400;        ///< N, the population size
  double spacing = 1.0;       ///< sigma lattice spacing at most this multiple of the population's
                              ///< standard deviation of log sigma
  double ess_fraction = 0.5;  ///< resample and move when the ESS falls below this share of N
  int moves = 4;              ///< Metropolis-Hastings sweeps after each resampling
  int shown = 8;              ///< particles drawn from the population for the per-step output
  std::uint64_t seed = 1;     ///< of the scheme's own std::mt19937_64, reset every run
};

/// Largest population the "smc" label accepts: its moves cost N x (steps so far) lookups, so
/// 20,000 particles take about a minute on a 2000-step run (docs/performance.md).
inline constexpr int kMaxSmcParticles = 20000;

/// ABC by sequential Monte Carlo over continuous theta = (sigma, alpha), with every step of the
/// run as data (docs/model.md 4). Its target after the run's T steps is
///
///   pi(theta) prop. to prior(theta) * prod_{t < T} K(d_t(theta)),
///
/// d_t(theta) the distance between theta's RL prediction and the observed next position at
/// step t and K the kernel: for the exponential kernel exp(-gamma sum_t d_t), the continuous
/// counterpart of the grid schemes' product pooling. Alpha is read exactly and sigma on the
/// nested lattices of LatticeLikelihood, at the coarsest level whose spacing in log sigma is at
/// most `spacing` times the population's (weighted) standard deviation of log sigma, and at
/// most the finest level's (0.08%): each particle's sigma is read within half a spacing, so
/// within spacing / 2 posterior standard deviations (a quarter at the default). The level
/// only ever rises: when the posterior narrows, every particle is reweighted by the ratio of
/// its likelihoods at the finer and the coarser point, the change of target of an SMC sampler,
/// so the population targets the finer lattice from then on. A scale kernel's s is the spread
/// of the step's 140 grid distances together with d_t(theta).
///
/// Data tempering, the iterated batch importance sampling of Chopin (2002): the steps are
/// added in order as they arrive; each step multiplies every particle's weight by its kernel
/// weight, and when the effective sample size falls below ess_fraction * N the population is
/// resampled (systematic) and moved by `moves` random-walk Metropolis-Hastings sweeps
/// targeting the posterior of the steps so far, proposal covariance (2.38^2 / 2) times the
/// population's. Each step's output is the posterior of the steps up to and including it:
/// `shown` particles drawn systematically from the population (duplicates merged, weights
/// the multiplicities), at their lattice sigma with their RL headings at that step, so the
/// one-step-ahead predictor is out of sample. After the last step the population, with its
/// importance weights, is the run posterior (run_posterior()).
///
/// Its forecast of step t (docs/model.md 5) is the shown particles through the kernel read as a
/// distribution over the boundary states (a Gaussian kernel at the spread of the grid cells'
/// distances of step t - 1; flat at the first step). Like the per-step posteriors it is not
/// out of sample: the population has seen the whole run.
///
/// Its forecast of step t (docs/model.md 5) is the shown particles after step t - 1 (before the
/// first step, the whole prior population, equally weighted) through the kernel read as a
/// distribution over the boundary states, at the kernel's scale on step t - 1 (a Gaussian
/// kernel is flat at the first step). The population has then seen only the steps before t, so
/// the forecast is out of sample.
///
/// Single-threaded and seeded: the same run gives the same bytes whatever else runs in
/// parallel. The interrupt flag is polled at every step and inside field evaluation.
class SmcScheme : public Scheme {
 public:
  SmcScheme(std::unique_ptr<Kernel> kernel, SmcOptions options);
  /// Throws std::invalid_argument when the continuous prior is not a UniformPrior, or, without
  /// one, the prior is not a GridPrior (whose hull is then used).
  void begin_run(const RunContext& context) override;
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;
  /// resample-move events, final ESS, mean acceptance rate, field columns and lattice points.
  std::vector<std::pair<std::string, std::string>> run_facts() const override;
  /// The population after the steps seen so far, with its importance weights.
  std::optional<RunPosterior> run_posterior() const override;

  int resamplings() const { return resamplings_; }
  int lattice_level() const { return level_; }
  long long field_columns() const { return lattice_ ? lattice_->field_columns() : 0; }
  long long lattice_pieces() const { return lattice_ ? lattice_->pieces() : 0; }
  double acceptance_rate() const {
    return proposals_ == 0 ? 0.0 : static_cast<double>(accepted_) / static_cast<double>(proposals_);
  }

 private:
  /// Raises the lattice level when the population has narrowed, reweighting it.
  void refine(int steps);
  /// Resamples the population and moves it against the first `steps` steps.
  void resample_move(int steps);
  void move(int steps);
  void draw_shown(int step);

  std::unique_ptr<Kernel> kernel_;
  SmcOptions options_;
  std::mt19937_64 generator_;
  std::optional<UniformPrior> box_;
  std::optional<LatticeLikelihood> lattice_;
  std::vector<FieldParameters> thetas_;
  std::vector<int> points_;         ///< lattice point of each particle's sigma
  Eigen::VectorXd log_likelihood_;  ///< of the steps so far
  Eigen::VectorXd log_weights_;     ///< normalised
  int steps_seen_ = 0;
  int level_ = 0;  ///< lattice level the population reads sigma at
  std::vector<FieldParameters> shown_;
  Eigen::VectorXd shown_log_probability_;
  std::vector<int> shown_headings_;
  int resamplings_ = 0;
  long long proposals_ = 0;
  long long accepted_ = 0;
  long long screened_ = 0;         ///< proposals that passed the delayed-acceptance screen
  KernelForecastState forecasts_;  ///< the shown particles after the last step, for forecast()
};

}  // namespace abcirl
