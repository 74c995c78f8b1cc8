#include <algorithm>

#include <abcirl/analysis/bandwidth_sweep.h>
#include <abcirl/analysis/method_labels.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {

std::optional<std::pair<std::string, double>> relative_bandwidth(const std::string& method) {
  const std::string kernel = kernel_of(method);
  const std::size_t colon = kernel.find(':');
  const std::string name = kernel.substr(0, colon);
  const std::string parameters = colon == std::string::npos ? "" : kernel.substr(colon + 1);
  const auto value_of = [&](const std::string& key) -> std::optional<double> {
    const std::size_t at = parameters.find(key + "=");
    if (at == std::string::npos) return std::nullopt;
    return std::stod(parameters.substr(at + key.size() + 1));
  };
  if (name == "exponential") {
    const double gamma = value_of("gamma").value_or(10.0);
    return std::make_pair(name, 10.0 / gamma);  // log w = -gamma d: width 1 / gamma
  }
  if (name == "gaussian" || name == "gaussian-variance") {
    return std::make_pair(name, value_of("bandwidth").value_or(1.0));
  }
  return std::nullopt;
}

std::map<std::string, std::vector<std::pair<double, std::string>>> sweep_methods(
    const ExperimentResults& sweep) {
  std::map<std::string, std::vector<std::pair<double, std::string>>> families;
  for (const std::string& method : posterior_methods(sweep)) {
    if (scheme_of(method) != "grid") continue;
    if (const auto bandwidth = relative_bandwidth(method)) {
      families[bandwidth->first].emplace_back(bandwidth->second, method);
    }
  }
  for (auto& [family, list] : families) std::sort(list.begin(), list.end());
  return families;
}

}  // namespace abcirl
