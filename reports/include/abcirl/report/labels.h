#pragma once

#include <string>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/results/records.h>

namespace abcirl::report {

// How the report names methods, experiments, parameters and paired differences.

/// "+0.012 [-0.003, 0.020]": a median difference with its 95% interval.
std::string format_difference(const PairedDifference& difference, int decimals);

/// A short alias of a described method for wide tables, from its scheme, kernel and their
/// parameter values: "G-E10" (grid, exponential kernel at gamma 10), "W5-GV" (windowed, w = 5,
/// gaussian-variance), "G-Gx2" (gaussian at bandwidth 2), "SMC-E10" (a sampler with that
/// kernel), "FE" (fitted-exponential), "LIK", "MLE"; the label itself for a scheme or kernel
/// without a short form.
std::string method_alias(const MethodDescription& method);

/// The alias of the method labelled `method`: "U", "PP", "OR" and "TC" for the baselines,
/// method_alias() of its typed description in `descriptions` otherwise, the label itself when
/// none describes it.
std::string method_alias(const std::vector<MethodDescription>& descriptions,
                         const std::string& method);
/// The same with the descriptions of every experiment of `results`.
std::string method_alias(const ResultSet& results, const std::string& method);

/// "`G-E10` = `grid/exponential:gamma=10`, ...": the legend of the aliases of `methods`.
std::string method_legend(const ResultSet& results, const std::vector<std::string>& methods);

/// Experiment-wide name as the report prints it: the folder's name, plus "(no secondary)" or
/// "(secondary alpha = a)".
std::string experiment_title(const ExperimentResults& experiment);

/// Fixed-precision text of a parameter such as alpha = 0.01 or 0.98, without trailing zeros.
std::string format_parameter(double value);

}  // namespace abcirl::report
