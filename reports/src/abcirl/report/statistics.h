#pragma once

// The statistics of the report are computed in analysis/ (abcirl/analysis/statistics.h); the
// report's code names them in its own namespace.
#include <abcirl/analysis/statistics.h>

namespace abcirl::report {

using abcirl::count_above;
using abcirl::mean;
using abcirl::median;
using abcirl::pearson_correlation;
using abcirl::quantile;
using abcirl::summarize;
using abcirl::Summary;

}  // namespace abcirl::report
