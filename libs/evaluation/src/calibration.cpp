#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/LU>

#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

constexpr double kKlFloorWeight = 1e-6;

int nearest(const std::vector<double>& axis, double value) {
  int best = 0;
  for (std::size_t k = 1; k < axis.size(); ++k) {
    if (std::abs(axis[k] - value) < std::abs(axis[static_cast<std::size_t>(best)] - value)) {
      best = static_cast<int>(k);
    }
  }
  return best;
}

int bin_of(double value, double low, double width, int bins) {
  return std::clamp(static_cast<int>(std::floor((value - low) / width)), 0, bins - 1);
}

// P(x < value) of a marginal given per-bin masses, density uniform within bins.
double cdf_at(const Eigen::VectorXd& marginal, double low, double width, double value) {
  const double position = (value - low) / width;
  if (position <= 0.0) return 0.0;
  if (position >= static_cast<double>(marginal.size())) return 1.0;
  const auto whole = static_cast<Eigen::Index>(std::floor(position));
  return marginal.head(whole).sum() + (position - static_cast<double>(whole)) * marginal(whole);
}

double marginal_w1(const Eigen::VectorXd& p, const Eigen::VectorXd& q, double width) {
  double distance = 0.0;
  double gap = 0.0;
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    gap += p(k) - q(k);
    distance += std::abs(gap) * width;
  }
  return distance;
}

}  // namespace

FineGrid FineGrid::over(const UniformPrior& box, double width) {
  FineGrid fine;
  const double sigma_range = box.sigma_high() - box.sigma_low();
  const double alpha_range = box.alpha_high() - box.alpha_low();
  fine.sigma_low = box.sigma_low();
  fine.sigma_bins = std::max(1, static_cast<int>(std::lround(sigma_range / width)));
  fine.sigma_width = sigma_range / fine.sigma_bins;
  fine.alpha_low = box.alpha_low();
  fine.alpha_bins = std::max(1, static_cast<int>(std::lround(alpha_range / width)));
  fine.alpha_width = alpha_range / fine.alpha_bins;
  return fine;
}

std::vector<double> FineGrid::sigma_centres() const {
  std::vector<double> centres;
  for (int i = 0; i < sigma_bins; ++i) centres.push_back(sigma_centre(i));
  return centres;
}

std::vector<double> FineGrid::alpha_centres() const {
  std::vector<double> centres;
  for (int j = 0; j < alpha_bins; ++j) centres.push_back(alpha_centre(j));
  return centres;
}

int FineGrid::sigma_bin(double sigma) const {
  return bin_of(sigma, sigma_low, sigma_width, sigma_bins);
}
int FineGrid::alpha_bin(double alpha) const {
  return bin_of(alpha, alpha_low, alpha_width, alpha_bins);
}

GridMass mass_of_cells(const GridPrior& grid, const Eigen::VectorXd& log_probability,
                       const FineGrid& fine) {
  std::vector<int> sigma_cell(static_cast<std::size_t>(fine.sigma_bins));
  std::vector<int> alpha_cell(static_cast<std::size_t>(fine.alpha_bins));
  std::vector<int> sigma_count(grid.sigmas().size(), 0);
  std::vector<int> alpha_count(grid.alphas().size(), 0);
  for (int i = 0; i < fine.sigma_bins; ++i) {
    sigma_cell[static_cast<std::size_t>(i)] = nearest(grid.sigmas(), fine.sigma_centre(i));
    ++sigma_count[static_cast<std::size_t>(sigma_cell[static_cast<std::size_t>(i)])];
  }
  for (int j = 0; j < fine.alpha_bins; ++j) {
    alpha_cell[static_cast<std::size_t>(j)] = nearest(grid.alphas(), fine.alpha_centre(j));
    ++alpha_count[static_cast<std::size_t>(alpha_cell[static_cast<std::size_t>(j)])];
  }
  const double top = log_probability.maxCoeff();
  GridMass mass(fine.sigma_bins, fine.alpha_bins);
  for (int i = 0; i < fine.sigma_bins; ++i) {
    const int s = sigma_cell[static_cast<std::size_t>(i)];
    for (int j = 0; j < fine.alpha_bins; ++j) {
      const int a = alpha_cell[static_cast<std::size_t>(j)];
      const int cell = grid.cell(s, a);
      mass(i, j) =
          std::exp(log_probability(cell) - top) /
          (sigma_count[static_cast<std::size_t>(s)] * alpha_count[static_cast<std::size_t>(a)]);
    }
  }
  mass /= mass.sum();
  return mass;
}

GridMass mass_of_particles(const RunPosterior& posterior, const FineGrid& fine) {
  // Weighted mean and covariance, for the bandwidth.
  const Eigen::VectorXd w = posterior.log_weights.array().exp();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < posterior.particles.size(); ++k) {
    mean += w(static_cast<Eigen::Index>(k)) *
            Eigen::Vector2d(posterior.particles[k].sigma, posterior.particles[k].alpha);
  }
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < posterior.particles.size(); ++k) {
    const Eigen::Vector2d gap =
        Eigen::Vector2d(posterior.particles[k].sigma, posterior.particles[k].alpha) - mean;
    covariance += w(static_cast<Eigen::Index>(k)) * gap * gap.transpose();
  }
  // Scott's rule in two dimensions, n_eff^(-1/6) on the scale, and a floor of a quarter bin so
  // that a population collapsed onto one point still has a density.
  const double n_eff = std::max(1.0, 1.0 / w.squaredNorm());
  Eigen::Matrix2d bandwidth = covariance * std::pow(n_eff, -1.0 / 3.0);
  bandwidth(0, 0) += std::pow(0.25 * fine.sigma_width, 2);
  bandwidth(1, 1) += std::pow(0.25 * fine.alpha_width, 2);
  const Eigen::Matrix2d precision = bandwidth.inverse();
  Eigen::MatrixXd log_mass(fine.sigma_bins, fine.alpha_bins);
  Eigen::VectorXd terms(static_cast<Eigen::Index>(posterior.particles.size()));
  for (int i = 0; i < fine.sigma_bins; ++i) {
    for (int j = 0; j < fine.alpha_bins; ++j) {
      for (std::size_t k = 0; k < posterior.particles.size(); ++k) {
        const Eigen::Vector2d gap(fine.sigma_centre(i) - posterior.particles[k].sigma,
                                  fine.alpha_centre(j) - posterior.particles[k].alpha);
        terms(static_cast<Eigen::Index>(k)) =
            posterior.log_weights(static_cast<Eigen::Index>(k)) - 0.5 * gap.dot(precision * gap);
      }
      log_mass(i, j) = log_sum_exp(terms);
    }
  }
  GridMass mass = (log_mass.array() - log_mass.maxCoeff()).exp();
  mass /= mass.sum();
  return mass;
}

GridMass mass_of_normal(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                        const FineGrid& fine) {
  const Eigen::Matrix2d precision = covariance.inverse();
  Eigen::MatrixXd log_density(fine.sigma_bins, fine.alpha_bins);
  for (int i = 0; i < fine.sigma_bins; ++i) {
    for (int j = 0; j < fine.alpha_bins; ++j) {
      const Eigen::Vector2d gap(fine.sigma_centre(i) - mean(0), fine.alpha_centre(j) - mean(1));
      log_density(i, j) = -0.5 * gap.dot(precision * gap);
    }
  }
  GridMass mass = (log_density.array() - log_density.maxCoeff()).exp();
  mass /= mass.sum();
  return mass;
}

bool highest_posterior_covers(const GridMass& mass, const FineGrid& fine,
                              const FieldParameters& truth, double level) {
  std::vector<double> values(mass.data(), mass.data() + mass.size());
  std::sort(values.begin(), values.end(), std::greater<>());
  double total = 0.0;
  double threshold = values.back();
  for (const double value : values) {
    total += value;
    threshold = value;
    if (total >= level) break;
  }
  const double at_truth = mass(fine.sigma_bin(truth.sigma), fine.alpha_bin(truth.alpha));
  return at_truth > 0.0 && at_truth >= threshold;
}

std::pair<double, double> marginal_ranks(const GridMass& mass, const FineGrid& fine,
                                         const FieldParameters& truth) {
  const Eigen::VectorXd sigma_marginal = mass.rowwise().sum();
  const Eigen::VectorXd alpha_marginal = mass.colwise().sum().transpose();
  return {cdf_at(sigma_marginal, fine.sigma_low, fine.sigma_width, truth.sigma),
          cdf_at(alpha_marginal, fine.alpha_low, fine.alpha_width, truth.alpha)};
}

std::pair<double, double> marginal_ranks(const RunPosterior& posterior,
                                         const FieldParameters& truth) {
  double below_sigma = 0.0;
  double below_alpha = 0.0;
  for (std::size_t k = 0; k < posterior.particles.size(); ++k) {
    const double w = std::exp(posterior.log_weights(static_cast<Eigen::Index>(k)));
    if (posterior.particles[k].sigma < truth.sigma) below_sigma += w;
    if (posterior.particles[k].alpha < truth.alpha) below_alpha += w;
  }
  return {below_sigma, below_alpha};
}

std::pair<double, double> marginal_wasserstein(const GridMass& p, const GridMass& q,
                                               const FineGrid& fine) {
  return {
      marginal_w1(p.rowwise().sum(), q.rowwise().sum(), fine.sigma_width),
      marginal_w1(p.colwise().sum().transpose(), q.colwise().sum().transpose(), fine.alpha_width)};
}

double kl_from_reference(const GridMass& reference, const GridMass& q) {
  const double uniform = 1.0 / static_cast<double>(q.size());
  double kl = 0.0;
  for (Eigen::Index k = 0; k < reference.size(); ++k) {
    const double p = reference.data()[k];
    if (p <= 0.0) continue;
    const double floored = (1.0 - kKlFloorWeight) * q.data()[k] + kKlFloorWeight * uniform;
    kl += p * std::log(p / floored);
  }
  return kl;
}

double distance_to_grid(const GridPrior& grid, const FieldParameters& theta) {
  double best = std::numeric_limits<double>::infinity();
  for (const FieldParameters& cell : grid.support()) {
    best = std::min(best, std::hypot(cell.sigma - theta.sigma, cell.alpha - theta.alpha));
  }
  return best;
}

FieldParameters mean_of(const GridMass& mass, const FineGrid& fine) {
  FieldParameters mean{0.0, 0.0};
  for (int i = 0; i < fine.sigma_bins; ++i) {
    for (int j = 0; j < fine.alpha_bins; ++j) {
      mean.sigma += mass(i, j) * fine.sigma_centre(i);
      mean.alpha += mass(i, j) * fine.alpha_centre(j);
    }
  }
  return mean;
}

EstimateRow estimate_of(const std::string& method, const RunPosterior& posterior, int n_steps) {
  FieldParameters mean{0.0, 0.0};
  FieldParameters square{0.0, 0.0};
  for (std::size_t k = 0; k < posterior.particles.size(); ++k) {
    const double w = std::exp(posterior.log_weights(static_cast<Eigen::Index>(k)));
    mean.sigma += w * posterior.particles[k].sigma;
    mean.alpha += w * posterior.particles[k].alpha;
    square.sigma += w * posterior.particles[k].sigma * posterior.particles[k].sigma;
    square.alpha += w * posterior.particles[k].alpha * posterior.particles[k].alpha;
  }
  EstimateRow row;
  row.method = method;
  row.subset = Subset::kAll;
  row.n_steps = n_steps;
  row.sigma = Measured::of(mean.sigma);
  row.alpha = Measured::of(mean.alpha);
  const std::string why = "a run posterior of (sigma, alpha) only";
  row.beta = row.se_log_beta = row.nll = row.profile_gap = Measured::missing(why);
  row.robust_se_sigma = row.robust_se_alpha = row.robust_se_log_beta =
      Measured::missing("no sandwich for a sampler");
  row.se_sigma = Measured::of(std::sqrt(std::max(0.0, square.sigma - mean.sigma * mean.sigma)));
  row.se_alpha = Measured::of(std::sqrt(std::max(0.0, square.alpha - mean.alpha * mean.alpha)));
  row.status = "posterior-mean";
  row.note = "se = posterior sd; ESS " + format_significant(posterior.effective_sample_size, 4) +
             " of " + std::to_string(posterior.particles.size()) + " particles";
  return row;
}

bool wald_covers(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                 const FieldParameters& truth, double level) {
  const Eigen::Vector2d gap(truth.sigma - mean(0), truth.alpha - mean(1));
  return gap.dot(covariance.inverse() * gap) <= -2.0 * std::log(1.0 - level);
}

CalibrationRow calibration_of(const std::string& method, const std::string& posterior,
                              const GridMass& mass, const FineGrid& fine,
                              const FieldParameters& truth, const FieldParameters& estimate,
                              const GridMass* reference) {
  CalibrationRow row;
  row.method = method;
  row.posterior = posterior;
  row.truth = truth;
  row.estimate = estimate;
  if (!mass.allFinite() || !(mass.sum() > 0.0)) {
    row.covered50 = row.covered90 = row.rank_sigma = row.rank_alpha = row.w1_sigma = row.w1_alpha =
        row.kl = Measured::missing("posterior not finite");
    return row;
  }
  row.covered50 = Measured::of(highest_posterior_covers(mass, fine, truth, 0.5) ? 1.0 : 0.0);
  row.covered90 = Measured::of(highest_posterior_covers(mass, fine, truth, 0.9) ? 1.0 : 0.0);
  const auto [rank_sigma, rank_alpha] = marginal_ranks(mass, fine, truth);
  row.rank_sigma = Measured::of(rank_sigma);
  row.rank_alpha = Measured::of(rank_alpha);
  if (reference) {
    const auto [w1_sigma, w1_alpha] = marginal_wasserstein(mass, *reference, fine);
    row.w1_sigma = Measured::of(w1_sigma);
    row.w1_alpha = Measured::of(w1_alpha);
    row.kl = Measured::of(kl_from_reference(*reference, mass));
  } else {
    row.w1_sigma = row.w1_alpha = row.kl = Measured::missing("no reference posterior");
  }
  return row;
}

namespace {

// An estimate, "n/a" where there is none (a sigma the likelihood does not identify).
std::string estimate_cell(double value) {
  return std::isfinite(value) ? format_double(value) : "n/a";
}

}  // namespace

void write_calibration_table(std::ostream& out, const RunLabel& label,
                             const std::vector<CalibrationRow>& rows, bool header) {
  if (header) {
    out << "experiment,ai,set,method,posterior,true_sigma,true_alpha,grid_distance,"
           "estimate_sigma,estimate_alpha,covered50,covered90,rank_sigma,rank_alpha,w1_sigma,"
           "w1_alpha,kl,note\n";
  }
  for (const CalibrationRow& row : rows) {
    std::string note;
    for (const Measured* value : {&row.covered50, &row.rank_sigma, &row.w1_sigma}) {
      if (!value->exists() && note.empty()) note = value->note;
    }
    out << label.experiment << ',' << label.ai << ',' << label.set << ',' << row.method << ','
        << row.posterior << ',' << format_double(row.truth.sigma) << ','
        << format_double(row.truth.alpha) << ',' << format_double(row.grid_distance) << ','
        << estimate_cell(row.estimate.sigma) << ',' << estimate_cell(row.estimate.alpha) << ','
        << cell(row.covered50) << ',' << cell(row.covered90) << ',' << cell(row.rank_sigma) << ','
        << cell(row.rank_alpha) << ',' << cell(row.w1_sigma) << ',' << cell(row.w1_alpha) << ','
        << cell(row.kl) << ',' << note << '\n';
  }
}

std::vector<CalibrationRecord> read_calibration_table(const std::filesystem::path& path) {
  const CsvTable table = CsvTable::read(path);
  table.require_header({"experiment", "ai", "set", "method", "posterior", "true_sigma",
                        "true_alpha", "grid_distance", "estimate_sigma", "estimate_alpha",
                        "covered50", "covered90", "rank_sigma", "rank_alpha", "w1_sigma",
                        "w1_alpha", "kl", "note"});
  std::vector<CalibrationRecord> records;
  for (const CsvRow& row : table.rows()) {
    const auto measured = [&](std::size_t column) {
      return row.text(column) == "n/a" ? Measured::missing(row.text(17))
                                       : Measured::of(row.number(column));
    };
    CalibrationRecord record;
    record.ai = row.text(1);
    record.set = row.text(2);
    CalibrationRow& r = record.row;
    r.method = row.text(3);
    r.posterior = row.text(4);
    r.truth = {row.number(5), row.number(6)};
    r.grid_distance = row.number(7);
    const auto estimate = [&](std::size_t column) {
      return row.text(column) == "n/a" ? std::numeric_limits<double>::quiet_NaN()
                                       : row.number(column);
    };
    r.estimate = {estimate(8), estimate(9)};
    r.covered50 = measured(10);
    r.covered90 = measured(11);
    r.rank_sigma = measured(12);
    r.rank_alpha = measured(13);
    r.w1_sigma = measured(14);
    r.w1_alpha = measured(15);
    r.kl = measured(16);
    records.push_back(std::move(record));
  }
  return records;
}

Proportion wilson_interval(int count, int total) {
  Proportion p;
  p.count = count;
  p.total = total;
  if (total == 0) return p;
  constexpr double z = 1.959963984540054;
  const double n = total;
  p.share = count / n;
  const double centre = (p.share + z * z / (2 * n)) / (1 + z * z / n);
  const double half =
      z / (1 + z * z / n) * std::sqrt(p.share * (1 - p.share) / n + z * z / (4 * n * n));
  p.low = std::max(0.0, centre - half);
  p.high = std::min(1.0, centre + half);
  return p;
}

namespace {

std::optional<double> median_of(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double chi_square(const std::array<int, kRankBins>& counts) {
  int total = 0;
  for (const int c : counts) total += c;
  if (total == 0) return 0.0;
  const double expected = static_cast<double>(total) / kRankBins;
  double statistic = 0.0;
  for (const int c : counts) statistic += (c - expected) * (c - expected) / expected;
  return statistic;
}

int rank_bin(double rank) {
  return std::clamp(static_cast<int>(std::floor(rank * kRankBins)), 0, kRankBins - 1);
}

}  // namespace

CalibrationSummary summarize_calibration(const std::vector<CalibrationRow>& rows) {
  CalibrationSummary summary;
  summary.runs = static_cast<int>(rows.size());
  if (rows.empty()) return summary;
  std::vector<double> distances, w1_sigma, w1_alpha, kl;
  double squared_distance = 0.0;
  int covered50 = 0, total50 = 0, covered90 = 0, total90 = 0;
  for (const CalibrationRow& row : rows) {
    // An estimate that does not exist (n/a) is left out of its errors.
    if (std::isfinite(row.estimate.sigma)) {
      const double es = row.estimate.sigma - row.truth.sigma;
      ++summary.sigma_estimates;
      summary.bias_sigma += es;
      summary.rmse_sigma += es * es;
    }
    if (std::isfinite(row.estimate.alpha)) {
      const double ea = row.estimate.alpha - row.truth.alpha;
      ++summary.alpha_estimates;
      summary.bias_alpha += ea;
      summary.rmse_alpha += ea * ea;
    }
    distances.push_back(row.grid_distance);
    squared_distance += row.grid_distance * row.grid_distance;
    if (row.covered50.exists()) {
      ++total50;
      covered50 += row.covered50.value > 0.5 ? 1 : 0;
    }
    if (row.covered90.exists()) {
      ++total90;
      covered90 += row.covered90.value > 0.5 ? 1 : 0;
    }
    if (row.rank_sigma.exists())
      ++summary.ranks_sigma[static_cast<std::size_t>(rank_bin(row.rank_sigma.value))];
    if (row.rank_alpha.exists())
      ++summary.ranks_alpha[static_cast<std::size_t>(rank_bin(row.rank_alpha.value))];
    if (row.w1_sigma.exists()) w1_sigma.push_back(row.w1_sigma.value);
    if (row.w1_alpha.exists()) w1_alpha.push_back(row.w1_alpha.value);
    if (row.kl.exists()) kl.push_back(row.kl.value);
  }
  const auto mean = [](double sum, int count) {
    return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
  };
  summary.bias_sigma = mean(summary.bias_sigma, summary.sigma_estimates);
  summary.bias_alpha = mean(summary.bias_alpha, summary.alpha_estimates);
  summary.rmse_sigma = std::sqrt(mean(summary.rmse_sigma, summary.sigma_estimates));
  summary.rmse_alpha = std::sqrt(mean(summary.rmse_alpha, summary.alpha_estimates));
  summary.median_grid_distance = *median_of(distances);
  summary.rms_grid_distance = std::sqrt(squared_distance / summary.runs);
  summary.coverage50 = wilson_interval(covered50, total50);
  summary.coverage90 = wilson_interval(covered90, total90);
  summary.chi_square_sigma = chi_square(summary.ranks_sigma);
  summary.chi_square_alpha = chi_square(summary.ranks_alpha);
  summary.median_w1_sigma = median_of(w1_sigma);
  summary.median_w1_alpha = median_of(w1_alpha);
  summary.median_kl = median_of(kl);
  return summary;
}

}  // namespace abcirl
