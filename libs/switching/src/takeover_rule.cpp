#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <nlopt.h>

#include <abcirl/core/error.h>
#include <abcirl/switching/takeover_rule.h>

namespace abcirl {
namespace {

double sigmoid(double x) {
  return x >= 0.0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x));
}

// The weighted log-likelihood of the hazard and, when asked, its gradient and (negated)
// Hessian in (intercept, slope). One exp and one log1p a weighted step.
double hazard_objective(const Eigen::VectorXd& distance, const Eigen::VectorXd& free,
                        const Eigen::VectorXd& onset, const LogisticHazard& h,
                        Eigen::Vector2d* gradient, Eigen::Matrix2d* information) {
  double value = 0.0;
  double g0 = 0.0, g1 = 0.0, i00 = 0.0, i01 = 0.0, i11 = 0.0;
  for (Eigen::Index t = 0; t < distance.size(); ++t) {
    const double w = free(t);
    if (!(w > 0.0)) continue;
    const double y = std::clamp(onset(t), 0.0, w);
    const double x = h.intercept + h.slope * distance(t);
    // log sigmoid(x) = min(x, 0) - log1p(exp(-|x|)), log sigmoid(-x) = log sigmoid(x) - x.
    const double e = std::exp(-std::abs(x));
    const double log_p = std::min(x, 0.0) - std::log1p(e);
    value += y * log_p + (w - y) * (log_p - x);
    if (gradient == nullptr) continue;
    const double p = x >= 0.0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
    const double residual = y - w * p;
    const double d = distance(t);
    g0 += residual;
    g1 += residual * d;
    const double curvature = w * p * (1.0 - p);
    i00 += curvature;
    i01 += curvature * d;
    i11 += curvature * d * d;
  }
  if (gradient != nullptr) {
    *gradient << g0, g1;
    *information << i00, i01, i01, i11;
  }
  return value;
}

// log P(d = k) and log P(d >= k), k = 1 .. cap (index k - 1), of 1 + X, X ~ NB(r, p),
// truncated at the cap (the truncation's constant is left out: the hazards do not need it).
void negative_binomial_logs(const NegativeBinomial& nb, int cap, std::vector<double>& log_pmf,
                            std::vector<double>& log_survival) {
  const auto n = static_cast<std::size_t>(cap);
  log_pmf.resize(n);
  log_survival.resize(n);
  const double log_p = std::log(nb.probability);
  const double log_q = std::log1p(-nb.probability);
  log_pmf[0] = nb.size * log_p;
  for (std::size_t x = 1; x < n; ++x) {
    const double xd = static_cast<double>(x);
    log_pmf[x] = log_pmf[x - 1] + std::log((xd - 1.0 + nb.size) / xd) + log_q;
  }
  double running = -std::numeric_limits<double>::infinity();
  for (std::size_t k = n; k-- > 0;) {
    const double a = std::max(running, log_pmf[k]);
    running = a + std::log(std::exp(running - a) + std::exp(log_pmf[k] - a));
    log_survival[k] = running;
  }
}

struct DwellCounts {
  const Eigen::VectorXd* ended;
  const Eigen::VectorXd* continued;
  std::vector<double> log_pmf, log_survival;
};

// The M-step objective of the negative binomial dwell, negated, at x = (log r, logit p).
double negative_binomial_nll(unsigned, const double* x, double*, void* data) {
  auto* counts = static_cast<DwellCounts*>(data);
  const NegativeBinomial nb{std::exp(x[0]), 1.0 / (1.0 + std::exp(-x[1]))};
  const auto cap = static_cast<int>(counts->ended->size());
  negative_binomial_logs(nb, cap, counts->log_pmf, counts->log_survival);
  double value = 0.0;
  for (int k = 0; k + 1 < cap; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double log_end = counts->log_pmf[i] - counts->log_survival[i];
    const double log_go_on = counts->log_survival[i + 1] - counts->log_survival[i];
    value += (*counts->ended)(k)*log_end + (*counts->continued)(k)*log_go_on;
  }
  return -value;
}

}  // namespace

double LogisticHazard::probability(double distance) const {
  return sigmoid(intercept + slope * distance);
}

LogisticHazard fit_logistic_hazard(const Eigen::VectorXd& distance, const Eigen::VectorXd& free,
                                   const Eigen::VectorXd& onset, LogisticHazard start,
                                   double max_slope) {
  if (!(free.sum() > 0.0)) return start;
  start.slope = std::clamp(start.slope, -max_slope, max_slope);
  LogisticHazard h = start;
  Eigen::Vector2d gradient;
  Eigen::Matrix2d information;
  double value = hazard_objective(distance, free, onset, h, &gradient, &information);
  for (int iteration = 0; iteration < 50; ++iteration) {
    // A small ridge keeps the Newton system solvable when the curvature vanishes (a hazard
    // near 0 or 1 at every weighted step).
    information.diagonal().array() += 1e-9 * (1.0 + information.diagonal().array());
    const Eigen::Vector2d step = information.ldlt().solve(gradient);
    // Converged when the Newton decrement promises less than 1e-9 nats.
    if (!(gradient.dot(step) > 2e-9)) break;
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 30 && !improved; ++halving, scale *= 0.5) {
      LogisticHazard trial{h.intercept + scale * step(0),
                           std::clamp(h.slope + scale * step(1), -max_slope, max_slope)};
      Eigen::Vector2d trial_gradient;
      Eigen::Matrix2d trial_information;
      const double trial_value =
          hazard_objective(distance, free, onset, trial, &trial_gradient, &trial_information);
      if (trial_value >= value) {
        improved = true;
        h = trial;
        value = trial_value;
        gradient = trial_gradient;
        information = trial_information;
      }
    }
    if (!improved) break;
  }
  return h;
}

DwellFamily parse_dwell_family(std::string_view name) {
  if (name == "negative-binomial") return DwellFamily::kNegativeBinomial;
  if (name == "nonparametric") return DwellFamily::kNonparametric;
  throw InputError(describe_bad_value("switching", "dwell family", "'" + std::string(name) + "'",
                                      "negative-binomial or nonparametric"));
}

std::string_view to_string(DwellFamily family) {
  return family == DwellFamily::kNegativeBinomial ? "negative-binomial" : "nonparametric";
}

Eigen::VectorXd negative_binomial_dwell(const NegativeBinomial& parameters, int cap) {
  std::vector<double> log_pmf, log_survival;
  negative_binomial_logs(parameters, cap, log_pmf, log_survival);
  Eigen::VectorXd dwell(cap);
  for (int k = 0; k < cap; ++k) {
    dwell(k) = std::exp(log_pmf[static_cast<std::size_t>(k)] - log_survival[0]);
  }
  return dwell / dwell.sum();
}

Eigen::VectorXd fit_nonparametric_dwell(const Eigen::VectorXd& ended,
                                        const Eigen::VectorXd& continued,
                                        const Eigen::VectorXd& previous) {
  const Eigen::Index cap = ended.size();
  Eigen::VectorXd dwell(cap);
  // Previous hazards where no takeover reached length k.
  double remaining = 1.0;
  double previous_remaining = 1.0;
  for (Eigen::Index k = 0; k < cap; ++k) {
    const double reached = ended(k) + continued(k);
    double hazard = 1.0;
    if (k + 1 < cap) {
      hazard = reached > 0.0 ? ended(k) / reached
                             : (previous_remaining > 0.0 ? previous(k) / previous_remaining : 1.0);
    }
    dwell(k) = remaining * std::clamp(hazard, 0.0, 1.0);
    remaining -= dwell(k);
    previous_remaining -= previous(k);
  }
  return dwell / dwell.sum();
}

NegativeBinomial fit_negative_binomial_dwell(const Eigen::VectorXd& ended,
                                             const Eigen::VectorXd& continued,
                                             const NegativeBinomial& start) {
  DwellCounts counts{&ended, &continued, {}, {}};
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 2);
  const double lower[2] = {std::log(0.05), -9.21};  // p in [1e-4, 1 - 1e-4]
  const double upper[2] = {std::log(1000.0), 9.21};
  nlopt_set_lower_bounds(opt, lower);
  nlopt_set_upper_bounds(opt, upper);
  nlopt_set_min_objective(opt, negative_binomial_nll, &counts);
  nlopt_set_xtol_abs1(opt, 1e-6);
  nlopt_set_maxeval(opt, 400);
  double x[2] = {
      std::clamp(std::log(start.size), lower[0], upper[0]),
      std::clamp(std::log(start.probability / (1.0 - start.probability)), lower[1], upper[1])};
  double value = 0.0;
  const nlopt_result status = nlopt_optimize(opt, x, &value);
  nlopt_destroy(opt);
  if (status < 0) return start;
  return {std::exp(x[0]), 1.0 / (1.0 + std::exp(-x[1]))};
}

DwellSummary summarize_dwell(const Eigen::VectorXd& dwell) {
  DwellSummary summary;
  double second = 0.0, cumulative = 0.0;
  for (Eigen::Index k = 0; k < dwell.size(); ++k) {
    const double d = static_cast<double>(k + 1);
    summary.mean += d * dwell(k);
    second += d * d * dwell(k);
    cumulative += dwell(k);
    if (summary.q10 == 0 && cumulative >= 0.1) summary.q10 = static_cast<int>(k + 1);
    if (summary.q90 == 0 && cumulative >= 0.9 - 1e-12) summary.q90 = static_cast<int>(k + 1);
  }
  summary.sd = std::sqrt(std::max(0.0, second - summary.mean * summary.mean));
  if (summary.q10 == 0) summary.q10 = static_cast<int>(dwell.size());
  if (summary.q90 == 0) summary.q90 = static_cast<int>(dwell.size());
  return summary;
}

}  // namespace abcirl
