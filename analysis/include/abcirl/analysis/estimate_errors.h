#pragma once

#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// The pooled estimates of a group of estimates.csv rows against their truths (report
/// section 6). Rows without both estimates, and fits whose sigma the data do not identify, are
/// left out: they are no recovery result, good or bad.
struct EstimateErrors {
  std::vector<double> sigma, alpha;  ///< the estimates kept, in row order
  /// |estimate - truth| of the rows kept that have both truths.
  std::vector<double> sigma_error, alpha_error;
  int within_cell = 0;  ///< of those, within one grid step (0.1) of the truth in both
};
EstimateErrors estimate_errors(const std::vector<const EstimateRecord*>& rows);

}  // namespace abcirl
