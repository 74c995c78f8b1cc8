#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <abcirl/results/method_description.h>

namespace abcirl::testing {

// Method descriptions as the runner writes them into experiment.json (the registry's names,
// each parameter with its value and default), written out for the tests' labels.

inline MethodDescription grid_exponential(double gamma = 10.0) {
  MethodDescription method;
  method.scheme = method.scheme_label = "grid";
  method.kernel = "exponential";
  method.kernel_parameters = {{"gamma", gamma, 10.0}};
  char text[32];
  std::snprintf(text, sizeof text, "%g", gamma);
  method.kernel_label = "exponential:gamma=" + std::string(text);
  method.label = "grid/" + method.kernel_label;
  return method;
}

// A Gaussian kernel ("gaussian" or "gaussian-variance") at bandwidth multiple c; its label
// names c only when it is not the default 1.
inline MethodDescription gaussian_method(const std::string& kernel, double bandwidth = 1.0,
                                         int window = 0) {
  MethodDescription method;
  method.scheme = window > 0 ? "windowed" : "grid";
  if (window > 0) method.scheme_parameters = {{"w", static_cast<double>(window), 5.0}};
  method.scheme_label = window > 0 ? "windowed:w=" + std::to_string(window) : "grid";
  method.kernel = kernel;
  method.kernel_parameters = {{"bandwidth", bandwidth, 1.0}};
  char text[32];
  std::snprintf(text, sizeof text, "%g", bandwidth);
  method.kernel_label = bandwidth == 1.0 ? kernel : kernel + ":bandwidth=" + text;
  method.label = method.scheme_label + "/" + method.kernel_label;
  return method;
}

inline MethodDescription windowed_exponential(int window = 5) {
  MethodDescription method = grid_exponential();
  method.scheme = "windowed";
  method.scheme_parameters = {{"w", static_cast<double>(window), 5.0}};
  method.scheme_label = "windowed:w=" + std::to_string(window);
  method.label = method.scheme_label + "/" + method.kernel_label;
  return method;
}

inline MethodDescription bare_method(const std::string& scheme) {
  MethodDescription method;
  method.label = method.scheme = method.scheme_label = scheme;
  return method;
}

}  // namespace abcirl::testing
