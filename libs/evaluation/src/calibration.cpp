#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/LU>

#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/numerics/log_sum_exp.h>
#include <abcirl/numerics/statistics.h>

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

// The p-quantile of a binned marginal with its density uniform within each bin (the inverse of
// cdf_at).
double quantile_at(const Eigen::VectorXd& marginal, double low, double width, double p) {
  const double total = marginal.sum();
  double below = 0.0;
  for (Eigen::Index k = 0; k < marginal.size(); ++k) {
    const double mass = marginal(k) / total;
    if (below + mass >= p && mass > 0.0) {
      return low + width * (static_cast<double>(k) + (p - below) / mass);
    }
    below += mass;
  }
  return low + width * static_cast<double>(marginal.size());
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

double highest_posterior_level(const GridMass& mass, const FineGrid& fine,
                               const FieldParameters& truth) {
  const double at_truth = mass(fine.sigma_bin(truth.sigma), fine.alpha_bin(truth.alpha));
  if (!(at_truth > 0.0)) return 1.0;
  double above = 0.0;
  for (Eigen::Index k = 0; k < mass.size(); ++k) {
    if (mass.data()[k] > at_truth) above += mass.data()[k];
  }
  return std::min(above, 1.0);
}

double temperature(int index) { return std::ldexp(1.0, kFirstTemperatureExponent + index); }

double coverage_level(int index) { return (index + 1) / 20.0; }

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

std::pair<double, double> marginal_interval_widths(const GridMass& mass, const FineGrid& fine,
                                                   double level) {
  const Eigen::VectorXd sigma_marginal = mass.rowwise().sum();
  const Eigen::VectorXd alpha_marginal = mass.colwise().sum().transpose();
  const double low = 0.5 * (1.0 - level), high = 0.5 * (1.0 + level);
  return {quantile_at(sigma_marginal, fine.sigma_low, fine.sigma_width, high) -
              quantile_at(sigma_marginal, fine.sigma_low, fine.sigma_width, low),
          quantile_at(alpha_marginal, fine.alpha_low, fine.alpha_width, high) -
              quantile_at(alpha_marginal, fine.alpha_low, fine.alpha_width, low)};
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
        row.kl = row.truth_level = row.width90_sigma = row.width90_alpha =
            Measured::missing("posterior not finite");
    return row;
  }
  const auto [width_sigma, width_alpha] = marginal_interval_widths(mass, fine, 0.9);
  row.width90_sigma = Measured::of(width_sigma);
  row.width90_alpha = Measured::of(width_alpha);
  row.covered50 = Measured::of(highest_posterior_covers(mass, fine, truth, 0.5) ? 1.0 : 0.0);
  row.covered90 = Measured::of(highest_posterior_covers(mass, fine, truth, 0.9) ? 1.0 : 0.0);
  row.truth_level = Measured::of(highest_posterior_level(mass, fine, truth));
  const auto [rank_sigma, rank_alpha] = marginal_ranks(mass, fine, truth);
  row.rank_sigma = Measured::of(rank_sigma);
  row.rank_alpha = Measured::of(rank_alpha);
  if (reference) {
    const auto [w1_sigma, w1_alpha] = marginal_wasserstein(mass, *reference, fine);
    row.w1_sigma = Measured::of(w1_sigma);
    row.w1_alpha = Measured::of(w1_alpha);
    row.kl = Measured::of(kl_from_reference(*reference, mass));
    row.against = "reference";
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

namespace {

std::vector<std::string> calibration_header() {
  std::vector<std::string> names = {
      "experiment", "ai",         "set",           "method",         "posterior",
      "true_sigma", "true_alpha", "grid_distance", "estimate_sigma", "estimate_alpha",
      "covered50",  "covered90",  "rank_sigma",    "rank_alpha",     "w1_sigma",
      "w1_alpha",   "kl",         "truth_level",   "against"};
  for (int k = 0; k < kTemperatures; ++k) {
    names.push_back("tempered_level_2^" + std::to_string(kFirstTemperatureExponent + k));
  }
  for (const char* name : {"laplace_tv", "laplace_mean_sigma", "laplace_mean_alpha",
                           "laplace_sd_sigma", "laplace_sd_alpha"}) {
    names.push_back(name);
  }
  names.push_back("width90_sigma");
  names.push_back("width90_alpha");
  names.push_back("note");
  return names;
}

}  // namespace

void write_calibration_table(std::ostream& out, const RunLabel& label,
                             const std::vector<CalibrationRow>& rows, bool header) {
  if (header) {
    const std::vector<std::string> names = calibration_header();
    for (std::size_t k = 0; k < names.size(); ++k) out << (k > 0 ? "," : "") << names[k];
    out << '\n';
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
        << cell(row.kl) << ',' << cell(row.truth_level) << ',' << row.against;
    for (const Measured& level : row.tempered_level) out << ',' << cell(level);
    const LaplaceCheckCells& check = row.laplace;
    for (const Measured* value : {&check.total_variation, &check.mean_sigma, &check.mean_alpha,
                                  &check.sd_sigma, &check.sd_alpha}) {
      out << ',' << cell(*value);
    }
    out << ',' << cell(row.width90_sigma) << ',' << cell(row.width90_alpha) << ',' << note << '\n';
  }
}

std::vector<CalibrationRecord> read_calibration_table(const std::filesystem::path& path) {
  return read_calibration_table(CsvTable::read(path));
}

std::vector<CalibrationRecord> read_calibration_table(const CsvTable& table) {
  const std::vector<std::string> names = calibration_header();
  table.require_header(names);
  const std::size_t note = names.size() - 1;
  std::vector<CalibrationRecord> records;
  for (const CsvRow& row : table.rows()) {
    // An n/a cell reads back as missing with the row's note (or "n/a" when the note is about
    // another column and empty).
    const std::string why = row.text(note).empty() ? "n/a" : row.text(note);
    const auto measured = [&](std::size_t column) {
      return row.text(column) == "n/a" ? Measured::missing(why) : Measured::of(row.number(column));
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
    r.truth_level = measured(17);
    r.against = row.text(18);
    std::size_t column = 19;
    for (Measured& level : r.tempered_level) level = measured(column++);
    for (Measured* value : {&r.laplace.total_variation, &r.laplace.mean_sigma,
                            &r.laplace.mean_alpha, &r.laplace.sd_sigma, &r.laplace.sd_alpha}) {
      *value = measured(column++);
    }
    r.width90_sigma = measured(column++);
    r.width90_alpha = measured(column++);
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

// Coverage at every coverage_level from truth levels: the set of level l holds the truth
// when its truth level is below l.
std::array<Proportion, kCoverageLevels> coverage_curve(const std::vector<double>& levels) {
  std::array<Proportion, kCoverageLevels> curve{};
  for (int k = 0; k < kCoverageLevels; ++k) {
    int covered = 0;
    for (const double level : levels) covered += level < coverage_level(k) ? 1 : 0;
    curve[static_cast<std::size_t>(k)] = wilson_interval(covered, static_cast<int>(levels.size()));
  }
  return curve;
}

double gap_of(const std::array<Proportion, kCoverageLevels>& curve) {
  double gap = 0.0;
  for (int k = 0; k < kCoverageLevels; ++k) {
    gap += std::abs(curve[static_cast<std::size_t>(k)].share - coverage_level(k));
  }
  return gap / kCoverageLevels;
}

// The tempered levels at temperature index t of rows that have all of them.
std::vector<double> tempered_levels(const std::vector<CalibrationRow>& rows, int t) {
  std::vector<double> levels;
  for (const CalibrationRow& row : rows) {
    const bool complete = std::all_of(row.tempered_level.begin(), row.tempered_level.end(),
                                      [](const Measured& m) { return m.exists(); });
    if (complete) levels.push_back(row.tempered_level[static_cast<std::size_t>(t)].value);
  }
  return levels;
}

}  // namespace

double coverage_gap(const std::vector<double>& truth_levels) {
  if (truth_levels.empty()) return std::numeric_limits<double>::quiet_NaN();
  return gap_of(coverage_curve(truth_levels));
}

TemperatureFit fit_temperature(const std::vector<CalibrationRow>& training,
                               const std::vector<CalibrationRow>& test) {
  TemperatureFit fit;
  const int unit = -kFirstTemperatureExponent;  // the index of temperature 1
  fit.training = static_cast<int>(tempered_levels(training, unit).size());
  fit.test = static_cast<int>(tempered_levels(test, unit).size());
  if (fit.training == 0 || fit.test == 0) {
    fit.temperature = std::numeric_limits<double>::quiet_NaN();
    return fit;
  }
  int best = unit;
  fit.training_gap = coverage_gap(tempered_levels(training, unit));
  for (int t = 0; t < kTemperatures; ++t) {
    const double gap = coverage_gap(tempered_levels(training, t));
    if (gap < fit.training_gap) {  // ties keep the earlier (temperature 1 first)
      fit.training_gap = gap;
      best = t;
    }
  }
  fit.temperature = temperature(best);
  fit.before = coverage_curve(tempered_levels(test, unit));
  fit.after = coverage_curve(tempered_levels(test, best));
  fit.gap_before = gap_of(fit.before);
  fit.gap_after = gap_of(fit.after);
  return fit;
}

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
  summary.median_grid_distance = *median_or_none(distances);
  summary.rms_grid_distance = std::sqrt(squared_distance / summary.runs);
  std::vector<double> levels;
  for (const CalibrationRow& row : rows) {
    if (row.truth_level.exists()) levels.push_back(row.truth_level.value);
  }
  summary.coverage = coverage_curve(levels);
  summary.coverage50 = wilson_interval(covered50, total50);
  summary.coverage90 = wilson_interval(covered90, total90);
  summary.chi_square_sigma = chi_square(summary.ranks_sigma);
  summary.chi_square_alpha = chi_square(summary.ranks_alpha);
  summary.median_w1_sigma = median_or_none(w1_sigma);
  summary.median_w1_alpha = median_or_none(w1_alpha);
  summary.median_kl = median_or_none(kl);
  return summary;
}

bool is_training_run(const std::string& ai) {
  const std::size_t dash = ai.rfind('-');
  if (dash == std::string::npos || dash + 1 >= ai.size()) return false;
  return (ai.back() - '0') % 2 == 1;
}

CoverageVerdict verdict_of(const std::array<Proportion, kCoverageLevels>& curve) {
  CoverageVerdict verdict;
  verdict.runs = curve.front().total;
  if (verdict.runs == 0) return verdict;
  for (int k = 0; k < kCoverageLevels; ++k) {
    const Proportion& p = curve[static_cast<std::size_t>(k)];
    verdict.mean_signed_gap += (p.share - coverage_level(k)) / kCoverageLevels;
    if (coverage_level(k) >= p.low && coverage_level(k) <= p.high) ++verdict.levels_inside;
  }
  verdict.calibrated = verdict.levels_inside >= kCalibratedLevels;
  return verdict;
}

LaplaceCheckSummary summarize_laplace_checks(const std::vector<CalibrationRow>& rows) {
  LaplaceCheckSummary summary;
  std::vector<double> tv;
  for (const CalibrationRow& row : rows) {
    const LaplaceCheckCells& c = row.laplace;
    if (!c.total_variation.exists()) continue;
    tv.push_back(c.total_variation.value);
    summary.max_mean_sigma = std::max(summary.max_mean_sigma, std::abs(c.mean_sigma.value));
    summary.max_mean_alpha = std::max(summary.max_mean_alpha, std::abs(c.mean_alpha.value));
    summary.max_sd_sigma = std::max(summary.max_sd_sigma, std::abs(c.sd_sigma.value));
    summary.max_sd_alpha = std::max(summary.max_sd_alpha, std::abs(c.sd_alpha.value));
  }
  summary.runs = static_cast<int>(tv.size());
  if (!tv.empty()) {
    summary.median_tv = *median_or_none(tv);
    summary.max_tv = *std::max_element(tv.begin(), tv.end());
  }
  return summary;
}

}  // namespace abcirl
