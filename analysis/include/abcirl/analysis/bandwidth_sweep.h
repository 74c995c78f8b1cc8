#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

// The kernel-bandwidth study (configs sweep1-3.json): which kernel family and relative width
// each method of a sweep has.

/// The bandwidth of a method's kernel relative to the kernel at its defaults, the study's
/// (exponential: default gamma / gamma; the Gaussian kernels: the multiple c), and its family
/// ("exponential", "gaussian", "gaussian-variance"), from the method's typed description;
/// std::nullopt for other methods.
std::optional<std::pair<std::string, double>> relative_bandwidth(const MethodDescription& method);

/// The grid-scheme methods of a sweep with a relative bandwidth, by family, each family's
/// (bandwidth, method) pairs in increasing bandwidth.
std::map<std::string, std::vector<std::pair<double, std::string>>> sweep_methods(
    const ExperimentResults& sweep);

}  // namespace abcirl
