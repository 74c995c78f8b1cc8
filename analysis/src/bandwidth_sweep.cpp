#include <algorithm>

#include <abcirl/analysis/bandwidth_sweep.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {

std::optional<std::pair<std::string, double>> relative_bandwidth(const MethodDescription& method) {
  // Each kernel's width parameter and its default, as the method's description records them:
  // the exponential kernel's width is 1 / gamma, so relative to the default gamma it is
  // default / gamma; a Gaussian kernel's is its multiple c of the step's scale.
  if (method.kernel == "exponential") {
    if (const MethodParameter* gamma = method.kernel_parameter("gamma")) {
      return std::make_pair(method.kernel, gamma->default_value / gamma->value);
    }
  }
  if (method.kernel == "gaussian" || method.kernel == "gaussian-variance") {
    if (const MethodParameter* bandwidth = method.kernel_parameter("bandwidth")) {
      return std::make_pair(method.kernel, bandwidth->value / bandwidth->default_value);
    }
  }
  return std::nullopt;
}

std::map<std::string, std::vector<std::pair<double, std::string>>> sweep_methods(
    const ExperimentResults& sweep) {
  std::map<std::string, std::vector<std::pair<double, std::string>>> families;
  for (const std::string& method : posterior_methods(sweep)) {
    const MethodDescription* description = sweep.describe(method);
    if (!description || description->scheme != "grid") continue;
    if (const auto bandwidth = relative_bandwidth(*description)) {
      families[bandwidth->first].emplace_back(bandwidth->second, method);
    }
  }
  for (auto& [family, list] : families) std::sort(list.begin(), list.end());
  return families;
}

}  // namespace abcirl
