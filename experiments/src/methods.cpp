#include <string>

#include <abcirl/experiments/methods.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {

// One line per library that registers methods (docs/extending.md).
void register_all_methods() { register_likelihood_methods(); }

std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(
    const std::vector<std::string>& labels) {
  for (std::size_t k = 1; k < labels.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (labels[j] == labels[k]) return std::pair{j, k};
    }
  }
  return std::nullopt;
}

namespace {

std::vector<MethodParameter> parameters_of(const Spec& spec) {
  std::vector<MethodParameter> parameters;
  for (const SpecParameter& parameter : spec.parameters()) {
    // The registry writes each value with format_double or as an integer's digits, both of
    // which read back exactly.
    parameters.push_back(
        {parameter.key, std::stod(parameter.value), std::stod(parameter.default_value)});
  }
  return parameters;
}

}  // namespace

std::vector<MethodDescription> describe_methods(const std::vector<MethodSpec>& methods,
                                                bool pooled_mle) {
  std::vector<MethodDescription> descriptions;
  for (const MethodSpec& method : methods) {
    MethodDescription description;
    description.label = method.label();
    description.scheme = method.scheme().name();
    description.scheme_label = method.scheme().canonical();
    description.scheme_parameters = parameters_of(method.scheme());
    if (const Spec* kernel = method.kernel_spec()) {
      description.kernel = kernel->name();
      description.kernel_label = kernel->canonical();
      description.kernel_parameters = parameters_of(*kernel);
    }
    descriptions.push_back(std::move(description));
  }
  if (pooled_mle) {
    MethodDescription mle;
    mle.label = mle.scheme = mle.scheme_label = "mle";
    descriptions.push_back(std::move(mle));
  }
  return descriptions;
}

}  // namespace abcirl
