#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include <abcirl/experiments/calibration_rows.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/reference_posterior.h>
#include <abcirl/likelihood/run_fits.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {
namespace {

constexpr double kNotIdentified = std::numeric_limits<double>::quiet_NaN();
// The standard normal's 95% quantile: a central 90% interval is mean +- this many sd.
constexpr double kNormal95 = 1.6448536269514722;

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

std::vector<CalibrationRow> calibration_rows(
    const Trajectory& trajectory, const std::optional<RunTruth>& truth, const GridPrior& grid,
    const UniformPrior& box, const std::vector<MethodResults>& results,
    const std::vector<std::unique_ptr<Scheme>>& schemes, const std::vector<EstimateRow>& mle,
    bool reference, FieldEvaluation evaluation, std::vector<TimingRow>& timings) {
  std::vector<CalibrationRow> rows;
  if (!truth || truth->secondary || trajectory.size() == 0) return rows;
  const FieldParameters theta = truth->primary;
  const FineGrid fine = FineGrid::over(box, kFineGridWidth);
  const double grid_distance = distance_to_grid(grid, theta);

  std::optional<GridMass> exact;
  if (reference) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<int> steps = all_steps(trajectory);
    ReferenceOptions options;
    options.field_evaluation = evaluation;
    const ReferencePosterior posterior =
        reference_posterior(trajectory, steps, fine.sigma_centres(), fine.alpha_centres(), options);
    timings.push_back(
        {"reference", "posterior",
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
         posterior.evaluations});
    exact = posterior.probability;
  }
  const GridMass* against = exact ? &*exact : nullptr;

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
    } else {
      continue;
    }
    row.grid_distance = grid_distance;
    rows.push_back(row);
  }

  // The pooled fit's two Wald normals: observed information ("mle") and sandwich
  // ("mle-robust"), with the covariance of (sigma, alpha) when the likelihood scheme's fit is at
  // hand, else the standard errors without their correlation.
  const RunFits* fits = nullptr;
  for (const auto& scheme : schemes) {
    if (const auto* likelihood = dynamic_cast<const LikelihoodScheme*>(scheme.get())) {
      fits = &likelihood->fits();
    }
  }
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
        row.covered50 = row.covered90 = row.rank_sigma = row.rank_alpha = Measured::missing(why);
        row.w1_sigma = row.w1_alpha = row.kl = Measured::missing(why);
        row.width90_sigma = row.width90_alpha = Measured::missing(why);
      }
      row.grid_distance = grid_distance;
      rows.push_back(row);
    }
  }

  if (exact) {
    CalibrationRow row =
        calibration_of("reference", "exact", *exact, fine, theta, mean_of(*exact, fine), nullptr);
    row.w1_sigma = row.w1_alpha = row.kl = Measured::missing("the reference itself");
    row.grid_distance = grid_distance;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace abcirl
