#include <abcirl/analysis/method_comparison.h>
#include <abcirl/core/format.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {

namespace {

// The scheme and kernel parts of a method label, for the short aliases of wide tables only
// (analysis reads the methods' typed descriptions, never their labels).
std::string kernel_part(const std::string& method) {
  const std::size_t slash = method.find('/');
  return slash == std::string::npos ? std::string() : method.substr(slash + 1);
}

std::string scheme_part(const std::string& method) { return method.substr(0, method.find('/')); }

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

std::string method_alias(const std::string& method) {
  if (method == kUniformBaseline) return "U";
  if (method == kPriorPredictiveBaseline) return "PP";
  if (method == kOracleBaseline) return "OR";
  if (method == kTrueControllerBaseline) return "TC";
  if (method == "mle") return "MLE";
  if (method == "likelihood") return "LIK";
  if (method.rfind("fitted-exponential", 0) == 0) return "FE";
  std::string scheme = scheme_part(method);
  std::string alias;
  if (scheme == "grid") {
    alias = "G";
  } else if (scheme.rfind("smc", 0) == 0) {
    alias = "SMC";
  } else if (scheme.rfind("windowed:w=", 0) == 0) {
    alias = scheme.substr(11);
    alias.insert(alias.begin(), 'W');  // not "W" + ...: GCC 12 -Wrestrict false positive
  } else {
    return method;
  }
  std::string kernel = kernel_part(method);
  if (kernel.empty()) return alias;
  std::string parameter;
  const std::size_t colon = kernel.find(':');
  if (colon != std::string::npos) {
    parameter = kernel.substr(kernel.find('=', colon) + 1);
    kernel = kernel.substr(0, colon);
  }
  if (kernel == "exponential") return alias + "-E" + (parameter.empty() ? "10" : parameter);
  if (kernel == "gaussian") return alias + "-G" + (parameter.empty() ? "" : "x" + parameter);
  if (kernel == "gaussian-variance") {
    return alias + "-GV" + (parameter.empty() ? "" : "x" + parameter);
  }
  return method;
}

std::string method_legend(const std::vector<std::string>& methods) {
  std::vector<std::string> parts;
  for (const std::string& method : methods) {
    const std::string alias = method_alias(method);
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
