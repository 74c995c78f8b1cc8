#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <abcirl/analysis/identifiability.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

CellExtent extent_of(const std::vector<const ProfileRecord*>& cells) {
  CellExtent extent;
  extent.cells = static_cast<int>(cells.size());
  if (cells.empty()) return extent;
  extent.sigma_low = extent.sigma_high = cells.front()->sigma;
  extent.alpha_low = extent.alpha_high = cells.front()->alpha;
  for (const ProfileRecord* cell : cells) {
    extent.sigma_low = std::min(extent.sigma_low, cell->sigma);
    extent.sigma_high = std::max(extent.sigma_high, cell->sigma);
    extent.alpha_low = std::min(extent.alpha_low, cell->alpha);
    extent.alpha_high = std::max(extent.alpha_high, cell->alpha);
  }
  return extent;
}

PosteriorShape shape_of(const std::string& method,
                        const std::vector<const RunPosteriorRecord*>& cells) {
  PosteriorShape shape;
  shape.method = method;
  double total = 0.0, sigma = 0.0, alpha = 0.0;
  for (const RunPosteriorRecord* cell : cells) {
    const double p = std::exp(cell->log_posterior);
    total += p;
    sigma += p * cell->sigma;
    alpha += p * cell->alpha;
    if (p > shape.mode_mass) {
      shape.mode_mass = p;
      shape.mode_sigma = cell->sigma;
      shape.mode_alpha = cell->alpha;
    }
  }
  if (!(total > 0.0)) return shape;
  shape.mode_mass /= total;
  sigma /= total;
  alpha /= total;
  double ss = 0.0, aa = 0.0, sa = 0.0;
  for (const RunPosteriorRecord* cell : cells) {
    const double p = std::exp(cell->log_posterior) / total;
    ss += p * (cell->sigma - sigma) * (cell->sigma - sigma);
    aa += p * (cell->alpha - alpha) * (cell->alpha - alpha);
    sa += p * (cell->sigma - sigma) * (cell->alpha - alpha);
  }
  if (shape.mode_mass < 1.0 - 1e-6 && ss > 0.0 && aa > 0.0)
    shape.correlation = sa / std::sqrt(ss * aa);
  return shape;
}

}  // namespace

std::vector<Identifiability> identifiability_of(const ExperimentResults& experiment) {
  std::vector<Identifiability> findings;
  for (const int ai : experiment.ais) {
    std::vector<const ProfileRecord*> cells;
    for (const ProfileRecord& record : experiment.profiles) {
      if (record.ai == ai) cells.push_back(&record);
    }
    if (cells.empty()) continue;
    Identifiability finding;
    finding.ai = ai;
    finding.set = cells.front()->set;
    for (const RunRecord& run : experiment.runs) {
      if (run.ai == ai && run.set == finding.set) {
        finding.true_sigma = run.sigma;
        finding.true_alpha = run.alpha;
        finding.n_steps = run.steps;
      }
    }
    const ProfileRecord* best = *std::min_element(
        cells.begin(), cells.end(),
        [](const ProfileRecord* a, const ProfileRecord* b) { return a->nll < b->nll; });
    finding.best_sigma = best->sigma;
    finding.best_alpha = best->alpha;
    const ProfileRecord* nearest = *std::min_element(
        cells.begin(), cells.end(), [&](const ProfileRecord* a, const ProfileRecord* b) {
          return std::hypot(a->sigma - finding.true_sigma, a->alpha - finding.true_alpha) <
                 std::hypot(b->sigma - finding.true_sigma, b->alpha - finding.true_alpha);
        });
    finding.truth_cell_gap = nearest->nll - best->nll;
    finding.ridge_nats = std::max(1.0, static_cast<double>(finding.n_steps));
    std::vector<const ProfileRecord*> region, ridge;
    std::map<double, const ProfileRecord*> best_alpha_of_sigma;
    for (const ProfileRecord* cell : cells) {
      const double gap = cell->nll - best->nll;
      if (gap <= kJointRegionNats) region.push_back(cell);
      if (gap <= finding.ridge_nats) ridge.push_back(cell);
      auto& slot = best_alpha_of_sigma[cell->sigma];
      if (!slot || cell->nll < slot->nll) slot = cell;
    }
    finding.region = extent_of(region);
    finding.ridge = extent_of(ridge);
    std::vector<double> ridge_sigmas, ridge_alphas;
    for (const auto& [sigma, cell] : best_alpha_of_sigma) {
      if (cell->nll - best->nll > finding.ridge_nats) continue;
      ridge_sigmas.push_back(sigma);
      ridge_alphas.push_back(cell->alpha);
    }
    finding.ridge_alpha_at_low_sigma = ridge_alphas.front();
    finding.ridge_alpha_at_high_sigma = ridge_alphas.back();
    finding.ridge_correlation = pearson_correlation(ridge_sigmas, ridge_alphas);
    for (const EstimateRecord& estimate : experiment.estimates) {
      if (estimate.ai == ai && estimate.set == finding.set && estimate.method == "mle" &&
          estimate.subset == "all") {
        finding.wald_correlation = estimate.corr_sigma_alpha;
      }
    }
    std::vector<std::string> methods;
    std::map<std::string, std::vector<const RunPosteriorRecord*>> by_method;
    for (const RunPosteriorRecord& record : experiment.run_posteriors) {
      if (record.ai != ai) continue;
      if (!by_method.count(record.method)) methods.push_back(record.method);
      by_method[record.method].push_back(&record);
    }
    for (const std::string& method : methods) {
      finding.posteriors.push_back(shape_of(method, by_method.at(method)));
    }
    findings.push_back(std::move(finding));
  }
  return findings;
}

}  // namespace abcirl
