#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/evaluation/tables.h>

namespace abcirl {

/// The common fine grid on which every method's run-level posterior is compared with the
/// truth and with the reference posterior: equal bins over a box of (sigma, alpha), bin (i, j)
/// centred on (sigma_centre(i), alpha_centre(j)).
struct FineGrid {
  double sigma_low = 0.0;
  double sigma_width = 0.0;
  int sigma_bins = 0;
  double alpha_low = 0.0;
  double alpha_width = 0.0;
  int alpha_bins = 0;

  /// Bins of about `width` (the box's sides divided into whole numbers of bins) over `box`.
  static FineGrid over(const UniformPrior& box, double width);
  double sigma_centre(int i) const { return sigma_low + (i + 0.5) * sigma_width; }
  double alpha_centre(int j) const { return alpha_low + (j + 0.5) * alpha_width; }
  std::vector<double> sigma_centres() const;
  std::vector<double> alpha_centres() const;
  /// Bin of a value, clamped to the grid (a value on the upper edge is in the last bin).
  int sigma_bin(double sigma) const;
  int alpha_bin(double alpha) const;
};

/// Probabilities on a FineGrid, sigma_bins x alpha_bins, summing to one.
using GridMass = Eigen::MatrixXd;

/// A posterior over the cells of `grid` (normalised log probabilities, cell order) on the fine
/// grid: each fine bin belongs to the cell nearest its centre on each axis, and a cell's mass is
/// shared equally by its bins (a cell without bins inside the box loses its mass; the rest is
/// renormalised). So the density is uniform within each cell, as a grid posterior implies.
GridMass mass_of_cells(const GridPrior& grid, const Eigen::VectorXd& log_probability,
                       const FineGrid& fine);
/// Weighted particles as a Gaussian kernel density estimate at the bin centres, normalised:
/// bandwidth the weighted covariance times n_eff^(-1/3) (Scott's rule in two dimensions, n_eff
/// the effective sample size) plus a quarter bin on each axis. A plain histogram of a few
/// hundred particles on thousands of bins would leave most bins of the posterior's bulk empty,
/// and with them the truth's: its credible sets would under-cover by construction.
GridMass mass_of_particles(const RunPosterior& posterior, const FineGrid& fine);
/// A bivariate normal's density at the bin centres, normalised over the grid (the Wald
/// approximation of a maximum-likelihood fit, truncated to the box).
GridMass mass_of_normal(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                        const FineGrid& fine);

/// True when the bin holding `truth` is in the highest-posterior set of level `level`: the bins
/// taken in decreasing mass until their total reaches `level`, and every bin tied with the last
/// one (so a grid posterior's set is whole cells).
bool highest_posterior_covers(const GridMass& mass, const FineGrid& fine,
                              const FieldParameters& truth, double level);

/// Marginal posterior CDFs at the truth, P(sigma < sigma*) and P(alpha < alpha*), with the
/// density uniform within each bin: the normalised rank statistics of simulation-based
/// calibration (Talts et al. 2018) in the limit of many posterior draws. Uniform on [0, 1]
/// over truths drawn from the prior when the posteriors are calibrated.
std::pair<double, double> marginal_ranks(const GridMass& mass, const FineGrid& fine,
                                         const FieldParameters& truth);
/// The same from weighted particles directly (no binning).
std::pair<double, double> marginal_ranks(const RunPosterior& posterior,
                                         const FieldParameters& truth);

/// Wasserstein-1 distances of the sigma and of the alpha marginals, integral |F - G|, in
/// parameter units (the CDFs at the bin edges, times the bin width).
std::pair<double, double> marginal_wasserstein(const GridMass& p, const GridMass& q,
                                               const FineGrid& fine);

/// KL(reference || q) in nats over the fine grid, q mixed with the uniform distribution at
/// weight 1e-6 so that it is finite (at most log(bins) + 13.8).
double kl_from_reference(const GridMass& reference, const GridMass& q);

/// Euclidean distance in (sigma, alpha) from `theta` to the nearest cell of `grid`.
double distance_to_grid(const GridPrior& grid, const FieldParameters& theta);

/// Posterior mean of a grid mass (bin centres).
FieldParameters mean_of(const GridMass& mass, const FineGrid& fine);

/// True when `truth` is inside the Wald ellipse of level `level`,
/// (theta - mean)' covariance^-1 (theta - mean) <= chi^2_2(level) = -2 log(1 - level).
bool wald_covers(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                 const FieldParameters& truth, double level);

/// An estimates.csv row for a scheme's own run posterior: the weighted particle mean, the
/// weighted standard deviations as se_sigma and se_alpha, status "posterior-mean".
EstimateRow estimate_of(const std::string& method, const RunPosterior& posterior, int n_steps);

/// One method's calibration on one run (docs/formats.md, calibration.csv).
struct CalibrationRow {
  std::string method;
  std::string posterior;  ///< which run-level posterior: product, particles, wald, exact
  FieldParameters truth{};
  double grid_distance = 0.0;       ///< from the truth to the nearest grid cell
  FieldParameters estimate{};       ///< the method's point estimate (estimates.csv)
  Measured covered50, covered90;    ///< 1 or 0: the truth in the 50% / 90% credible set
  Measured rank_sigma, rank_alpha;  ///< marginal_ranks
  Measured w1_sigma, w1_alpha, kl;  ///< against the reference posterior
};

/// The coverage, ranks and distances of one run-level posterior given as a grid mass (the
/// reference's distances are n/a when `reference` is null).
CalibrationRow calibration_of(const std::string& method, const std::string& posterior,
                              const GridMass& mass, const FineGrid& fine,
                              const FieldParameters& truth, const FieldParameters& estimate,
                              const GridMass* reference);

void write_calibration_table(std::ostream& out, const RunLabel& label,
                             const std::vector<CalibrationRow>& rows, bool header);

/// The rows of a calibration.csv (experiment-level or per run), each with its run's `ai` label
/// ("apf-17"); throws InputError naming file, line and column for a bad cell.
struct CalibrationRecord {
  std::string ai;
  std::string set;
  CalibrationRow row;
};
std::vector<CalibrationRecord> read_calibration_table(const std::filesystem::path& path);

/// Number of bins of the rank histograms.
inline constexpr int kRankBins = 10;

/// A proportion with its Wilson 95% interval.
struct Proportion {
  int count = 0;
  int total = 0;
  double share = 0.0;
  double low = 0.0;
  double high = 0.0;
};
Proportion wilson_interval(int count, int total);

/// One method's calibration over many runs (truths drawn from the prior).
struct CalibrationSummary {
  int runs = 0;
  /// Runs with a sigma (alpha) estimate: a sigma the likelihood does not identify is n/a.
  int sigma_estimates = 0, alpha_estimates = 0;
  double bias_sigma = 0.0, bias_alpha = 0.0;  ///< mean of estimate - truth over those runs
  double rmse_sigma = 0.0, rmse_alpha = 0.0;
  double median_grid_distance = 0.0;
  double rms_grid_distance = 0.0;     ///< root mean square distance of the truths to the grid
  Proportion coverage50, coverage90;  ///< over the runs where the set exists
  std::array<int, kRankBins> ranks_sigma{}, ranks_alpha{};  ///< rank histograms
  /// Pearson's chi-square of each rank histogram against the uniform one (kRankBins - 1
  /// degrees of freedom; 16.9 is its 95% point).
  double chi_square_sigma = 0.0, chi_square_alpha = 0.0;
  std::optional<double> median_w1_sigma, median_w1_alpha, median_kl;
};

/// Summary of `rows` (one method's); n/a values are left out of the quantity they belong to.
CalibrationSummary summarize_calibration(const std::vector<CalibrationRow>& rows);

}  // namespace abcirl
