#include <optional>

#include <abcirl/analysis/method_comparison.h>
#include <abcirl/core/format.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {

namespace {

// An integer parameter as its label writes it (Spec::integer): "5", never "5.0" or "1e+05".
std::string integer_text(double value) { return std::to_string(static_cast<long long>(value)); }

// The scheme's part of an alias: "G" for grid, "W<w>" for windowed, "SMC" for either sampler;
// empty for a scheme without a short form.
std::string scheme_alias(const MethodDescription& method) {
  if (method.scheme == "grid") return "G";
  if (method.scheme == "smc" || method.scheme == "smc-subsample") return "SMC";
  if (method.scheme == "windowed") {
    const MethodParameter* window = method.scheme_parameter("w");
    if (!window) return "";
    std::string alias = integer_text(window->value);
    alias.insert(alias.begin(), 'W');  // not "W" + ...: GCC 12 -Wrestrict false positive
    return alias;
  }
  return "";
}

// The kernel's part: "-E<gamma>", "-G" or "-GV" with "x<c>" at a bandwidth c other than the
// kernel's own (docs/model.md 4); nullopt for a kernel without a short form.
std::optional<std::string> kernel_alias(const MethodDescription& method) {
  std::string alias = "-";
  if (method.kernel == "exponential") {
    const MethodParameter* gamma = method.kernel_parameter("gamma");
    if (!gamma) return std::nullopt;
    alias += "E";
    alias += format_double(gamma->value);
    return alias;
  }
  if (method.kernel != "gaussian" && method.kernel != "gaussian-variance") return std::nullopt;
  alias += method.kernel == "gaussian" ? "G" : "GV";
  const MethodParameter* bandwidth = method.kernel_parameter("bandwidth");
  if (bandwidth && !bandwidth->is_default()) {
    alias += "x";
    alias += format_double(bandwidth->value);
  }
  return alias;
}

}  // namespace

std::string format_difference(const PairedDifference& difference, int decimals) {
  const auto signed_text = [&](double value) {
    std::string text = format_fixed(value, decimals);
    if (text[0] != '-') text.insert(text.begin(), '+');
    return text;
  };
  return signed_text(difference.median_difference) + " [" + signed_text(difference.low) + ", " +
         signed_text(difference.high) + "]";
}

std::string method_alias(const MethodDescription& method) {
  if (method.scheme == "mle") return "MLE";
  if (method.scheme == "likelihood") return "LIK";
  if (method.scheme == "fitted-exponential") return "FE";
  const std::string scheme = scheme_alias(method);
  if (scheme.empty()) return method.label;
  if (method.kernel.empty()) return scheme;
  const std::optional<std::string> kernel = kernel_alias(method);
  return kernel ? scheme + *kernel : method.label;
}

std::string method_alias(const std::vector<MethodDescription>& descriptions,
                         const std::string& method) {
  // The baselines are fixed forecasts, not configured methods: they have no description.
  if (method == kUniformBaseline) return "U";
  if (method == kPriorPredictiveBaseline) return "PP";
  if (method == kOracleBaseline) return "OR";
  if (method == kTrueControllerBaseline) return "TC";
  const MethodDescription* description = find_method(descriptions, method);
  return description ? method_alias(*description) : method;
}

std::string method_alias(const ResultSet& results, const std::string& method) {
  return method_alias(results.method_descriptions, method);
}

std::string method_legend(const ResultSet& results, const std::vector<std::string>& methods) {
  std::vector<std::string> parts;
  for (const std::string& method : methods) {
    const std::string alias = method_alias(results, method);
    std::string meaning = code_span(method);
    if (method == kUniformBaseline) meaning += " (baseline: 1/360 for every heading)";
    if (method == kPriorPredictiveBaseline) {
      meaning += " (baseline: the uniform grid prior through the exponential kernel, gamma 10)";
    }
    if (method == kOracleBaseline) {
      meaning += " (baseline: the LMDP policy at the true theta, beta fitted on earlier steps)";
    }
    if (method == kTrueControllerBaseline) {
      meaning +=
          " (upper reference: the APF controller that made the data, exponential noise fitted)";
    }
    if (method == "mle") meaning += " (pooled likelihood fit)";
    parts.push_back(alias == method ? meaning : code_span(alias) + " = " + meaning);
  }
  return join(parts);
}

std::string format_parameter(double value) { return format_significant(value, 6); }

std::string experiment_title(const ExperimentResults& experiment) {
  if (!experiment.secondary_alpha) return experiment.name + " (no secondary)";
  return experiment.name + " (secondary alpha = " + format_parameter(*experiment.secondary_alpha) +
         ")";
}

}  // namespace abcirl::report
