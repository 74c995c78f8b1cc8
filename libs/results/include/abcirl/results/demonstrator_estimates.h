#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// The pooled-MLE rows (method `mle`, subset `all`) of a calibration folder's estimates.csv
/// whose `ai` names a draw of `demonstrator` (`lmdp-3` for the LMDP demonstrator's third
/// draw; docs/formats.md), read and checked against the folder's checksums. The record's `ai`
/// and `set` stay 0: a draw has neither. Empty when the folder has no estimates.csv.
std::vector<EstimateRecord> demonstrator_mle_fits(const std::filesystem::path& folder,
                                                  std::string_view demonstrator);

}  // namespace abcirl
