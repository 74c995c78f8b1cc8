#include <algorithm>
#include <cmath>
#include <limits>

#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/reference_check.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

constexpr int kBetaPoints = 11;          // trapezoid points along log beta,
constexpr double kBetaSpacing = 1.2;     // this many sds apart (+-6 sds)
constexpr double kNeglectedMass = 1e-4;  // of the Laplace posterior, in the bins not checked
constexpr int kMostBins = 200;           // bins checked at most (the heaviest)
constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

struct Moments {
  FieldParameters mean{0.0, 0.0};
  FieldParameters sd{0.0, 0.0};
};

Moments moments_of(const Eigen::MatrixXd& p, const std::vector<double>& sigmas,
                   const std::vector<double>& alphas) {
  Moments m;
  FieldParameters square{0.0, 0.0};
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      const double s = sigmas[static_cast<std::size_t>(i)];
      const double a = alphas[static_cast<std::size_t>(j)];
      m.mean.sigma += p(i, j) * s;
      m.mean.alpha += p(i, j) * a;
      square.sigma += p(i, j) * s * s;
      square.alpha += p(i, j) * a * a;
    }
  }
  m.sd.sigma = std::sqrt(std::max(0.0, square.sigma - m.mean.sigma * m.mean.sigma));
  m.sd.alpha = std::sqrt(std::max(0.0, square.alpha - m.mean.alpha * m.mean.alpha));
  return m;
}

// log of the integral over log beta of exp(-NLL(beta a)) along the ray a = (alpha, 1 - alpha):
// the mode by Newton steps in log beta from `start` (the Laplace mode, so a few steps), then the
// trapezoid rule on kBetaPoints points kBetaSpacing standard deviations apart.
double ray_log_integral(const LikelihoodData& data, double alpha, double start,
                        long long& evaluations) {
  const Eigen::Vector2d a(alpha, 1.0 - alpha);
  double log_beta = std::log(start);
  double curvature = 1.0;
  for (int k = 0; k < 30; ++k) {
    const double beta = std::exp(log_beta);
    const NllEvaluation at = data.evaluate(beta * a);
    ++evaluations;
    // d/dl NLL(e^l a) = beta a'g, d2/dl2 = beta a'g + beta^2 a'Ha.
    const double first = beta * a.dot(at.gradient);
    curvature = first + beta * beta * a.dot(at.hessian * a);
    if (!(curvature > 0.0)) curvature = std::abs(first) + 1.0;
    const double step = std::clamp(-first / curvature, -2.0, 2.0);
    log_beta += step;
    if (std::abs(step) < 1e-4) break;
  }
  const double spacing = kBetaSpacing / std::sqrt(curvature);
  Eigen::VectorXd terms(kBetaPoints);
  for (int b = 0; b < kBetaPoints; ++b) {
    const double l = log_beta + (b - kBetaPoints / 2) * spacing;
    const double end = (b == 0 || b == kBetaPoints - 1) ? std::log(0.5) : 0.0;
    terms(b) = end - data.nll(std::exp(l) * a) + std::log(spacing);
    ++evaluations;
  }
  return log_sum_exp(terms);
}

// The bins holding all but kNeglectedMass of `p`, largest first, at most kMostBins of them,
// and the largest bin of each row next to the best (the sigma rule reads them).
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> bins_to_check(const Eigen::MatrixXd& p) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(p.size()));
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<Eigen::Index>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index x, Eigen::Index y) { return p.data()[x] > p.data()[y]; });
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> chosen =
      Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(p.rows(), p.cols(), false);
  double total = 0.0;
  int count = 0;
  for (const Eigen::Index k : order) {
    if (total >= 1.0 - kNeglectedMass || !(p.data()[k] > 0.0) || ++count > kMostBins) break;
    chosen.data()[k] = true;
    total += p.data()[k];
  }
  Eigen::Index best = 0;
  p.rowwise().sum().maxCoeff(&best);
  for (Eigen::Index i = std::max<Eigen::Index>(0, best - 1);
       i <= std::min<Eigen::Index>(p.rows() - 1, best + 1); ++i) {
    Eigen::Index j = 0;
    p.row(i).maxCoeff(&j);
    chosen(i, j) = true;
  }
  return chosen;
}

// The bin distribution of integrals (logs, -infinity where not integrated) under
// reference_posterior's rule over sigma: each row's alpha masses in their proportions, the
// rows' masses by sigma_row_masses.
Eigen::MatrixXd bin_distribution(const Eigen::MatrixXd& log_mass,
                                 const std::vector<double>& sigmas) {
  Eigen::VectorXd log_row(log_mass.rows());
  Eigen::MatrixXd conditional = Eigen::MatrixXd::Zero(log_mass.rows(), log_mass.cols());
  for (Eigen::Index i = 0; i < log_mass.rows(); ++i) {
    const double top = log_mass.row(i).maxCoeff();
    if (!std::isfinite(top)) {
      log_row(i) = kMinusInfinity;
      continue;
    }
    conditional.row(i) = (log_mass.row(i).array() - top).exp();
    const double total = conditional.row(i).sum();
    conditional.row(i) /= total;
    log_row(i) = top + std::log(total);
  }
  const Eigen::MatrixXd p = sigma_row_masses(log_row, sigmas).asDiagonal() * conditional;
  return p / p.sum();
}

}  // namespace

ReferenceCheck check_reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                         const std::vector<double>& sigmas,
                                         const std::vector<double>& alphas,
                                         const ReferencePosterior& laplace,
                                         const ReferenceOptions& options) {
  ReferenceCheck check;
  const Eigen::MatrixXd& p = laplace.probability;
  const auto chosen = bins_to_check(p);
  LikelihoodData data(trajectory, steps, options.field_evaluation);
  WeightBounds bounds;
  bounds.beta_min = options.beta_min;
  bounds.beta_max = options.beta_max;
  // Laplace's and the brute-force integral along the same ray, the bin's centre, so that only
  // the integral over beta differs.
  Eigen::MatrixXd log_laplace = Eigen::MatrixXd::Constant(p.rows(), p.cols(), kMinusInfinity);
  Eigen::MatrixXd log_brute = log_laplace;
  LmdpWeights start = lmdp_weights(0.5, 1000.0);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (!chosen.row(i).any()) continue;
    throw_if_interrupted();
    data.set_sigma(sigmas[static_cast<std::size_t>(i)]);
    const WeightFit fit = fit_weights(data, bounds, start);
    start = fit.weights;
    const NllEvaluation at = data.evaluate(fit.weights);
    check.evaluations += fit.evaluations + 1;
    Eigen::Matrix2d hessian = at.hessian;  // the reference's ridge
    hessian.diagonal().array() += 1e-12 * (1.0 + hessian.diagonal().array().abs());
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      if (!chosen(i, j)) continue;
      const double alpha = alphas[static_cast<std::size_t>(j)];
      log_laplace(i, j) =
          laplace_ray_log_integral(hessian, fit.weights, fit.nll, alpha, options.beta_min);
      const Eigen::Vector2d a(alpha, 1.0 - alpha);
      const double mode = std::max(
          a.dot(hessian * fit.weights) / std::max(a.dot(hessian * a), 1e-300), options.beta_min);
      log_brute(i, j) = ray_log_integral(data, alpha, mode, check.evaluations);
      ++check.bins;
    }
  }
  const Eigen::MatrixXd q = bin_distribution(log_laplace, sigmas);
  const Eigen::MatrixXd brute = bin_distribution(log_brute, sigmas);
  check.total_variation = 0.5 * (q - brute).cwiseAbs().sum();
  check.brute_force = brute;
  const Moments a = moments_of(q, sigmas, alphas);
  const Moments b = moments_of(brute, sigmas, alphas);
  check.mean_difference = {a.mean.sigma - b.mean.sigma, a.mean.alpha - b.mean.alpha};
  check.sd_difference = {a.sd.sigma - b.sd.sigma, a.sd.alpha - b.sd.alpha};
  return check;
}

}  // namespace abcirl
