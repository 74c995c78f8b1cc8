#include "kernel_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include <abcirl/abc/exponential.h>
#include <abcirl/world/geometry.h>

namespace abcirl::switching_detail {

// The exponential kernel as an emission: p(b_h | theta) = exp(-gamma d_h) / Z(gamma), d_h the
// distance between the boundary state of the observed heading and that of the RL heading of
// theta; Z(gamma) is the same for every cell and step (log_exponential_normaliser,
// abc/exponential.h).

KernelStage::KernelStage(const SwitchingEvidence& evidence, const SwitchingFitOptions& options)
    : distances_(evidence.distances()), options_(options) {
  for (const double gamma : options.kernel_gammas) {
    log_normaliser_.push_back(log_exponential_normaliser(gamma));
  }
  const std::vector<FieldParameters>& support = evidence.support();
  for (const FieldParameters& cell : support) {
    const auto found = std::find(sigmas_.begin(), sigmas_.end(), cell.sigma);
    cell_sigma_.push_back(static_cast<int>(found - sigmas_.begin()));
    if (found == sigmas_.end()) sigmas_.push_back(cell.sigma);
  }
  std::vector<double> sorted_sigmas, sorted_alphas;
  for (const FieldParameters& cell : support) {
    sorted_sigmas.push_back(cell.sigma);
    sorted_alphas.push_back(cell.alpha);
  }
  for (std::vector<double>* values : {&sorted_sigmas, &sorted_alphas}) {
    std::sort(values->begin(), values->end());
    values->erase(std::unique(values->begin(), values->end()), values->end());
  }
  const auto rank = [](const std::vector<double>& values, double value) {
    return static_cast<int>(std::lower_bound(values.begin(), values.end(), value) - values.begin());
  };
  for (const FieldParameters& cell : support) {
    sigma_rank_.push_back(rank(sorted_sigmas, cell.sigma));
    alpha_rank_.push_back(rank(sorted_alphas, cell.alpha));
  }
}

// Best (cell, gamma) of one controller for each cell, given its step weights: the value
// max_gamma sum_t w_t (-gamma d_ti - log Z(gamma)) and the gamma attaining it.
void KernelStage::cell_values(const Eigen::VectorXd& weights, Eigen::VectorXd& value,
                              std::vector<int>& gamma) const {
  const Eigen::VectorXd sums = distances_.transpose() * weights;
  const double total = weights.sum();
  value.resize(sums.size());
  gamma.assign(static_cast<std::size_t>(sums.size()), 0);
  for (Eigen::Index i = 0; i < sums.size(); ++i) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < log_normaliser_.size(); ++g) {
      const double v =
          exponential_log_likelihood(options_.kernel_gammas[g], sums(i), total, log_normaliser_[g]);
      if (v > best) {
        best = v;
        gamma[static_cast<std::size_t>(i)] = static_cast<int>(g);
      }
    }
    value(i) = best;
  }
}

KernelChoice KernelStage::single(const Eigen::VectorXd& weights) const {
  Eigen::VectorXd value;
  std::vector<int> gamma;
  cell_values(weights, value, gamma);
  KernelChoice choice;
  value.maxCoeff(&choice.cell);
  choice.gamma = gamma[static_cast<std::size_t>(choice.cell)];
  return choice;
}

// M-step for both controllers: with tie_sigma the two cells share their sigma, with
// tie_temperature their gamma. For each gamma the objective separates into the two
// controllers' column sums, so the search is a loop over gammas and sigmas.
std::pair<KernelChoice, KernelChoice> KernelStage::pair(const Eigen::VectorXd& secondary) const {
  const Eigen::VectorXd primary = Eigen::VectorXd::Ones(secondary.size()) - secondary;
  if (!options_.tie_temperature && !options_.tie_sigma) {
    return {single(primary), single(secondary)};
  }
  const Eigen::VectorXd sums_primary = distances_.transpose() * primary;
  const Eigen::VectorXd sums_secondary = distances_.transpose() * secondary;
  const double total_primary = primary.sum();
  const double total_secondary = secondary.sum();
  const std::size_t gammas = log_normaliser_.size();
  const Eigen::Index cells = sums_primary.size();
  // value(c, i, g) = -gamma_g S_c(i) - N_c log Z(gamma_g).
  const auto value = [&](int c, Eigen::Index i, std::size_t g) {
    const double gamma = options_.kernel_gammas[g];
    return c == 0 ? exponential_log_likelihood(gamma, sums_primary(i), total_primary,
                                               log_normaliser_[g])
                  : exponential_log_likelihood(gamma, sums_secondary(i), total_secondary,
                                               log_normaliser_[g]);
  };
  const double none = -std::numeric_limits<double>::infinity();
  double best = none;
  std::pair<KernelChoice, KernelChoice> chosen;
  const std::size_t sigma_groups = options_.tie_sigma ? sigmas_.size() : 1;
  // Untied gamma with tied sigma: each controller's best gamma per cell, then per sigma.
  const std::size_t gamma_loops = options_.tie_temperature ? gammas : 1;
  for (std::size_t shared_gamma = 0; shared_gamma < gamma_loops; ++shared_gamma) {
    for (std::size_t s = 0; s < sigma_groups; ++s) {
      KernelChoice pick[2];
      double pick_value[2] = {none, none};
      for (Eigen::Index i = 0; i < cells; ++i) {
        if (options_.tie_sigma &&
            static_cast<std::size_t>(cell_sigma_[static_cast<std::size_t>(i)]) != s) {
          continue;
        }
        for (int c = 0; c < 2; ++c) {
          for (std::size_t g = 0; g < gammas; ++g) {
            if (options_.tie_temperature && g != shared_gamma) continue;
            const double v = value(c, i, g);
            if (v > pick_value[c]) {
              pick_value[c] = v;
              pick[c] = {static_cast<int>(i), static_cast<int>(g)};
            }
          }
        }
      }
      if (pick_value[0] + pick_value[1] > best) {
        best = pick_value[0] + pick_value[1];
        chosen = {pick[0], pick[1]};
      }
    }
  }
  return chosen;
}

bool KernelStage::separated(int a, int b) const {
  const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
  const int apart = options_.learned_separation;
  return std::abs(alpha_rank_[i] - alpha_rank_[j]) >= apart ||
         std::abs(sigma_rank_[i] - sigma_rank_[j]) >= apart;
}

std::pair<KernelChoice, KernelChoice> KernelStage::separated_pair(
    const Eigen::VectorXd& secondary) const {
  const Eigen::VectorXd primary = Eigen::VectorXd::Ones(secondary.size()) - secondary;
  const Eigen::VectorXd sums[2] = {distances_.transpose() * primary,
                                   distances_.transpose() * secondary};
  const double totals[2] = {primary.sum(), secondary.sum()};
  const Eigen::Index cells = sums[0].size();
  const std::size_t gammas = log_normaliser_.size();
  // value[c](i) at gamma g: -gamma_g S_c(i) - N_c log Z(gamma_g); untied temperatures take
  // each cell's best gamma.
  const auto values = [&](int c, std::size_t g, Eigen::VectorXd& value, std::vector<int>& gamma) {
    value.resize(cells);
    gamma.assign(static_cast<std::size_t>(cells), 0);
    for (Eigen::Index i = 0; i < cells; ++i) {
      value(i) = -std::numeric_limits<double>::infinity();
      for (std::size_t h = 0; h < gammas; ++h) {
        if (options_.tie_temperature && h != g) continue;
        const double v = exponential_log_likelihood(options_.kernel_gammas[h], sums[c](i),
                                                    totals[c], log_normaliser_[h]);
        if (v > value(i)) {
          value(i) = v;
          gamma[static_cast<std::size_t>(i)] = static_cast<int>(h);
        }
      }
    }
  };
  double best = -std::numeric_limits<double>::infinity();
  std::pair<KernelChoice, KernelChoice> chosen;
  Eigen::VectorXd value[2];
  std::vector<int> gamma[2];
  for (std::size_t g = 0; g < (options_.tie_temperature ? gammas : 1); ++g) {
    values(0, g, value[0], gamma[0]);
    values(1, g, value[1], gamma[1]);
    for (int i = 0; i < static_cast<int>(cells); ++i) {
      for (int j = 0; j < static_cast<int>(cells); ++j) {
        const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
        if ((options_.tie_sigma && cell_sigma_[a] != cell_sigma_[b]) || !separated(i, j)) continue;
        if (value[0](i) + value[1](j) > best) {
          best = value[0](i) + value[1](j);
          chosen = {{i, gamma[0][a]}, {j, gamma[1][b]}};
        }
      }
    }
  }
  return best > -std::numeric_limits<double>::infinity() ? chosen : pair(secondary);
}

void KernelStage::emissions(const KernelChoice& choice, Eigen::Ref<Eigen::VectorXd> out) const {
  const auto g = static_cast<std::size_t>(choice.gamma);
  const double gamma = options_.kernel_gammas[g];
  const auto distances = distances_.col(choice.cell);
  for (Eigen::Index t = 0; t < distances.size(); ++t) {
    out(t) = exponential_log_likelihood(gamma, distances(t), 1.0, log_normaliser_[g]);
  }
}

double KernelStage::gamma(const KernelChoice& choice) const {
  return options_.kernel_gammas[static_cast<std::size_t>(choice.gamma)];
}

// The share `share` of steps with the lowest emission under the single fit, smoothed over a
// takeover's length: those most likely made by another controller.
Eigen::VectorXd seed_secondary(const Eigen::VectorXd& single_emission, double share, int dwell) {
  const Eigen::Index steps = single_emission.size();
  Eigen::VectorXd smoothed(steps);
  const int half = std::max(0, dwell / 2);
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Eigen::Index from = std::max<Eigen::Index>(0, t - half);
    const Eigen::Index to = std::min<Eigen::Index>(steps - 1, t + half);
    smoothed(t) = single_emission.segment(from, to - from + 1).mean();
  }
  std::vector<double> sorted(smoothed.data(), smoothed.data() + steps);
  const auto rank = static_cast<std::size_t>(std::clamp<double>(
      std::floor(share * static_cast<double>(steps)), 0.0, static_cast<double>(steps - 1)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank),
                   sorted.end());
  const double threshold = sorted[rank];
  Eigen::VectorXd seed(steps);
  for (Eigen::Index t = 0; t < steps; ++t) seed(t) = smoothed(t) <= threshold ? 1.0 : 0.0;
  return seed;
}

}  // namespace abcirl::switching_detail
