#include <cmath>

#include <abcirl/analysis/estimate_errors.h>

namespace abcirl {

EstimateErrors estimate_errors(const std::vector<const EstimateRecord*>& rows) {
  EstimateErrors errors;
  for (const EstimateRecord* row : rows) {
    if (!row->sigma || !row->alpha) continue;
    if (!row->sigma_identified) continue;
    errors.sigma.push_back(*row->sigma);
    errors.alpha.push_back(*row->alpha);
    if (row->true_sigma && row->true_alpha) {
      const double ds = std::abs(*row->sigma - *row->true_sigma);
      const double da = std::abs(*row->alpha - *row->true_alpha);
      errors.sigma_error.push_back(ds);
      errors.alpha_error.push_back(da);
      if (ds <= 0.1 + 1e-9 && da <= 0.1 + 1e-9) ++errors.within_cell;
    }
  }
  return errors;
}

}  // namespace abcirl
