#pragma once

#include <string>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/results/records.h>

namespace abcirl::report {

// How the report names methods, experiments, parameters and paired differences.

/// "+0.012 [-0.003, 0.020]": a median difference with its 95% interval.
std::string format_difference(const PairedDifference& difference, int decimals);

/// A short alias of a method label for wide tables ("G-E10" for grid/exponential:gamma=10,
/// "W5-GV" for windowed:w=5/gaussian-variance, "SMC-E10" for an smc scheme with that kernel,
/// "LIK", "FE" for fitted-exponential, "MLE", "U",
/// "T"); method_legend() lists them.
std::string method_alias(const std::string& method);

/// "`G-E10` = `grid/exponential:gamma=10`, ...": the legend of the aliases of `methods`.
std::string method_legend(const std::vector<std::string>& methods);

/// Experiment-wide name as the report prints it: the folder's name, plus "(no secondary)" or
/// "(secondary alpha = a)".
std::string experiment_title(const ExperimentResults& experiment);

/// Fixed-precision text of a parameter such as alpha = 0.01 or 0.98, without trailing zeros.
std::string format_parameter(double value);

}  // namespace abcirl::report
