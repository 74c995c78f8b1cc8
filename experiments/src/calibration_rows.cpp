#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include <abcirl/core/format.h>
#include <abcirl/experiments/calibration_rows.h>
#include <abcirl/likelihood/apf_reference_posterior.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/reference_check.h>
#include <abcirl/likelihood/reference_posterior.h>
#include <abcirl/likelihood/run_fits.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {
namespace {

constexpr double kNotIdentified = std::numeric_limits<double>::quiet_NaN();
// The standard normal's 95% quantile: a central 90% interval is mean +- this many sd.
constexpr double kNormal95 = 1.6448536269514722;

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The exact LMDP posterior on the fine grid, with the Laplace check on `reference_row` when
// asked.
GridMass lmdp_reference(const Trajectory& trajectory, const FineGrid& fine,
                        const CalibrationOptions& options, LaplaceCheckCells& check,
                        std::vector<TimingRow>& timings) {
  auto start = std::chrono::steady_clock::now();
  const std::vector<int> steps = all_steps(trajectory);
  ReferenceOptions reference;
  reference.field_evaluation = options.field_evaluation;
  reference.beta_min = options.beta_min;
  reference.beta_max = options.beta_max;
  const std::vector<double> sigmas = fine.sigma_centres();
  const std::vector<double> alphas = fine.alpha_centres();
  const ReferencePosterior posterior =
      reference_posterior(trajectory, steps, sigmas, alphas, reference);
  timings.push_back({"reference", "posterior", seconds_since(start), posterior.evaluations});
  if (options.laplace_check) {
    start = std::chrono::steady_clock::now();
    const ReferenceCheck result =
        check_reference_posterior(trajectory, steps, sigmas, alphas, posterior, reference);
    timings.push_back({"reference", "laplace-check", seconds_since(start), result.evaluations});
    check.total_variation = Measured::of(result.total_variation);
    check.mean_sigma = Measured::of(result.mean_difference.sigma);
    check.mean_alpha = Measured::of(result.mean_difference.alpha);
    check.sd_sigma = Measured::of(result.sd_difference.sigma);
    check.sd_alpha = Measured::of(result.sd_difference.alpha);
  }
  return posterior.probability;
}

// The uniform posterior on the APF consistent set, on the fine grid: kApfStripsPerBin sigmas a
// sigma bin, each spreading its alpha interval over the alpha bins it overlaps. Empty (all
// zero) when no sigma examined has a consistent alpha.
GridMass apf_exact(const Trajectory& trajectory, const FineGrid& fine,
                   std::vector<TimingRow>& timings) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> sigmas;
  for (int i = 0; i < fine.sigma_bins; ++i) {
    for (int k = 0; k < kApfStripsPerBin; ++k) {
      sigmas.push_back(fine.sigma_low + (i + (k + 0.5) / kApfStripsPerBin) * fine.sigma_width);
    }
  }
  const double alpha_high = fine.alpha_low + fine.alpha_bins * fine.alpha_width;
  const ApfConsistentSet set =
      apf_consistent_set(trajectory, all_steps(trajectory), sigmas, fine.alpha_low, alpha_high);
  timings.push_back({"apf-exact", "posterior", seconds_since(start), set.gradient_evaluations});
  GridMass mass = GridMass::Zero(fine.sigma_bins, fine.alpha_bins);
  for (std::size_t s = 0; s < sigmas.size(); ++s) {
    if (!set.consistent(s)) continue;
    const auto i = static_cast<Eigen::Index>(s) / kApfStripsPerBin;
    for (int j = 0; j < fine.alpha_bins; ++j) {
      const double low = std::max(set.alpha_low[s], fine.alpha_low + j * fine.alpha_width);
      const double high = std::min(set.alpha_high[s], fine.alpha_low + (j + 1) * fine.alpha_width);
      // A set narrower than rounding still counts: it is a point of the consistent set.
      if (high >= low) mass(i, j) += std::max(high - low, 1e-12);
    }
  }
  const double total = mass.sum();
  if (total > 0.0) mass /= total;
  return mass;
}

// The highest-posterior level of the truth under the product posterior tempered at each
// temperature(k).
std::array<Measured, kTemperatures> tempered_levels(const GridPrior& grid,
                                                    const Eigen::VectorXd& pooled,
                                                    const FineGrid& fine,
                                                    const FieldParameters& truth) {
  std::array<Measured, kTemperatures> levels;
  for (int k = 0; k < kTemperatures; ++k) {
    Eigen::VectorXd tempered = temperature(k) * pooled;
    tempered.array() -= tempered.maxCoeff();
    tempered.array() -= std::log(tempered.array().exp().sum());
    const GridMass mass = mass_of_cells(grid, tempered, fine);
    levels[static_cast<std::size_t>(k)] = Measured::of(highest_posterior_level(mass, fine, truth));
  }
  return levels;
}

// The pooled fit's two Wald normals: observed information ("mle") and sandwich
// ("mle-robust"), with the covariance of (sigma, alpha) when the likelihood scheme's fit is at
// hand, else the standard errors without their correlation.
void add_wald_rows(const std::vector<EstimateRow>& mle, const RunFits* fits, const FineGrid& fine,
                   const FieldParameters& theta, const GridMass* against,
                   std::vector<CalibrationRow>& rows) {
  for (const EstimateRow& fit : mle) {
    if (fit.subset != Subset::kAll || !fit.sigma.exists() || !fit.alpha.exists()) continue;
    // A sigma the profile does not identify (docs/model.md 6) is no estimate: it is left out of
    // the sigma errors, and its Wald set is not scored.
    const bool identified = fit.sigma_identified != "no";
    const FieldParameters estimate{identified ? fit.sigma.value : kNotIdentified, fit.alpha.value};
    for (const bool robust : {false, true}) {
      const Measured& se_sigma = robust ? fit.robust_se_sigma : fit.se_sigma;
      const Measured& se_alpha = robust ? fit.robust_se_alpha : fit.se_alpha;
      Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
      if (fits) {
        covariance =
            (robust ? fits->all.robust_covariance : fits->all.covariance).topLeftCorner<2, 2>();
      } else if (se_sigma.exists() && se_alpha.exists()) {
        covariance.diagonal() << se_sigma.value * se_sigma.value, se_alpha.value * se_alpha.value;
      }
      const std::string label = robust ? "mle-robust" : "mle";
      CalibrationRow row;
      if (identified && covariance.allFinite() && covariance(0, 0) > 0.0 &&
          covariance(1, 1) > 0.0 && covariance.determinant() > 0.0) {
        const Eigen::Vector2d mean(estimate.sigma, estimate.alpha);
        const GridMass mass = mass_of_normal(mean, covariance, fine);
        row = calibration_of(label, "wald", mass, fine, theta, estimate, against);
        row.covered50 = Measured::of(wald_covers(mean, covariance, theta, 0.5) ? 1.0 : 0.0);
        row.covered90 = Measured::of(wald_covers(mean, covariance, theta, 0.9) ? 1.0 : 0.0);
        const Eigen::Vector2d gap(theta.sigma - mean(0), theta.alpha - mean(1));
        row.truth_level = Measured::of(1.0 - std::exp(-0.5 * gap.dot(covariance.inverse() * gap)));
        row.rank_sigma =
            Measured::of(normal_cdf((theta.sigma - mean(0)) / std::sqrt(covariance(0, 0))));
        row.rank_alpha =
            Measured::of(normal_cdf((theta.alpha - mean(1)) / std::sqrt(covariance(1, 1))));
        // The normal's own central 90% intervals: narrower than a fine bin at N = 2000.
        row.width90_sigma = Measured::of(2.0 * kNormal95 * std::sqrt(covariance(0, 0)));
        row.width90_alpha = Measured::of(2.0 * kNormal95 * std::sqrt(covariance(1, 1)));
      } else {
        row.method = label;
        row.posterior = "wald";
        row.truth = theta;
        row.estimate = estimate;
        const std::string why = !identified         ? "sigma not identified"
                                : se_sigma.exists() ? "no covariance"
                                                    : se_sigma.note;
        row.covered50 = row.covered90 = row.rank_sigma = row.rank_alpha = row.truth_level =
            Measured::missing(why);
        row.w1_sigma = row.w1_alpha = row.kl = Measured::missing(why);
        row.width90_sigma = row.width90_alpha = Measured::missing(why);
      }
      rows.push_back(row);
    }
  }
}

}  // namespace

std::vector<CalibrationRow> calibration_rows(
    const Trajectory& trajectory, const std::optional<RunTruth>& truth, const GridPrior& grid,
    const UniformPrior& box, const std::vector<MethodResults>& results,
    const std::vector<std::unique_ptr<Scheme>>& schemes, const std::vector<EstimateRow>& mle,
    const CalibrationOptions& options, std::vector<TimingRow>& timings) {
  std::vector<CalibrationRow> rows;
  if (!truth || truth->secondary || trajectory.size() == 0) return rows;
  const FieldParameters theta = truth->primary;
  const FineGrid fine = FineGrid::over(box, kFineGridWidth);

  LaplaceCheckCells check;
  std::optional<GridMass> exact;
  if (options.reference) exact = lmdp_reference(trajectory, fine, options, check, timings);
  std::optional<GridMass> apf;
  if (options.apf_exact) apf = apf_exact(trajectory, fine, timings);
  const bool apf_found = apf && apf->sum() > 0.0;
  // Distances from the APF data's own exact posterior when it exists, else from the LMDP one.
  const GridMass* against = apf_found ? &*apf : exact ? &*exact : nullptr;
  const std::string against_name = apf_found ? "apf-exact" : exact ? "reference" : "";

  for (std::size_t m = 0; m < results.size(); ++m) {
    const MethodResults& method = results[m];
    const SubsetMetrics& all = method.subsets[static_cast<std::size_t>(Subset::kAll)];
    CalibrationRow row;
    if (const std::optional<RunPosterior> own = schemes[m]->run_posterior()) {
      const GridMass mass = mass_of_particles(*own, fine);
      FieldParameters mean{0.0, 0.0};
      for (std::size_t k = 0; k < own->particles.size(); ++k) {
        const double w = std::exp(own->log_weights(static_cast<Eigen::Index>(k)));
        mean.sigma += w * own->particles[k].sigma;
        mean.alpha += w * own->particles[k].alpha;
      }
      row = calibration_of(method.method, "particles", mass, fine, theta, mean, against);
      const auto [rank_sigma, rank_alpha] = marginal_ranks(*own, theta);
      row.rank_sigma = Measured::of(rank_sigma);
      row.rank_alpha = Measured::of(rank_alpha);
    } else if (all.pooled && all.pooled_log_posterior.size() > 0) {
      const GridMass mass = mass_of_cells(grid, all.pooled_log_posterior, fine);
      row = calibration_of(method.method, "product", mass, fine, theta, all.pooled->theta, against);
      row.tempered_level = tempered_levels(grid, all.pooled_log_posterior, fine, theta);
    } else {
      continue;
    }
    rows.push_back(row);
  }

  add_wald_rows(mle, likelihood_run_fits(schemes), fine, theta, against, rows);

  if (exact) {
    const bool itself = against == &*exact;
    CalibrationRow row = calibration_of("reference", "exact", *exact, fine, theta,
                                        mean_of(*exact, fine), itself ? nullptr : against);
    if (itself) row.w1_sigma = row.w1_alpha = row.kl = Measured::missing("the reference itself");
    row.against = itself ? "" : against_name;
    row.laplace = check;
    rows.push_back(row);
  }
  if (apf) {
    CalibrationRow row;
    if (apf_found) {
      row =
          calibration_of("apf-exact", "exact-apf", *apf, fine, theta, mean_of(*apf, fine), nullptr);
      row.w1_sigma = row.w1_alpha = row.kl = Measured::missing("the reference itself");
    } else {
      row.method = "apf-exact";
      row.posterior = "exact-apf";
      row.truth = theta;
      row.estimate = {kNotIdentified, kNotIdentified};
      const std::string why = "empty consistent set at sigma step " +
                              format_double(fine.sigma_width / kApfStripsPerBin);
      row.covered50 = row.covered90 = row.rank_sigma = row.rank_alpha = row.truth_level =
          row.w1_sigma = row.w1_alpha = row.kl = Measured::missing(why);
    }
    rows.push_back(row);
  }
  for (CalibrationRow& row : rows) {
    row.grid_distance = distance_to_grid(grid, theta);
    if (row.against == "reference") row.against = against_name;  // calibration_of's default
  }
  return rows;
}

}  // namespace abcirl
