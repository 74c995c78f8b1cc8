#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/error.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace abcirl {
namespace {

template <typename Entries>
std::string known_names(const Entries& entries) {
  std::string names;
  for (const auto& [name, entry] : entries) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace

double log_sum_exp(const Eigen::VectorXd& values) {
  if (values.size() == 0) return -std::numeric_limits<double>::infinity();
  const double top = values.maxCoeff();
  if (!std::isfinite(top)) return top;
  return top + std::log((values.array() - top).exp().sum());
}

void normalise_log_weights(Eigen::VectorXd& log_weights) {
  if (log_weights.size() == 0) return;
  // Shift by the maximum first: when the weights are huge in magnitude (a Gaussian kernel with
  // a tiny s), subtracting log(n) from them directly would lose it to rounding.
  const double top = log_weights.maxCoeff();
  if (!std::isfinite(top)) return;
  log_weights.array() -= top;
  log_weights.array() -= std::log(log_weights.array().exp().sum());
}

KernelRegistry& KernelRegistry::instance() {
  static KernelRegistry registry;
  return registry;
}

void KernelRegistry::add(const std::string& name, const std::string& summary,
                         KernelFactory factory) {
  for (const auto& entry : entries_) {
    if (entry.first == name) throw std::logic_error("kernel '" + name + "' registered twice");
  }
  entries_.push_back({name, {summary, std::move(factory)}});
}

std::unique_ptr<Kernel> KernelRegistry::create(const std::string& text,
                                               const std::string& what) const {
  const Spec spec = Spec::parse(text, what);
  for (const auto& [name, entry] : entries_) {
    if (name == spec.name()) {
      std::unique_ptr<Kernel> kernel = entry.factory(spec);
      spec.finish();
      return kernel;
    }
  }
  throw InputError(describe_bad_value(what, "kernel", "'" + spec.name() + "'",
                                      "one of: " + known_names(entries_)));
}

std::vector<std::string> KernelRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& entry : entries_) names.push_back(entry.first);
  return names;
}

const std::string& KernelRegistry::summary(const std::string& name) const {
  for (const auto& entry : entries_) {
    if (entry.first == name) return entry.second.summary;
  }
  throw std::out_of_range("no kernel " + name);
}

SchemeRegistry& SchemeRegistry::instance() {
  static SchemeRegistry registry;
  return registry;
}

void SchemeRegistry::add(const std::string& name, const std::string& summary,
                         const std::string& default_spec, bool uses_kernel,
                         SchemeFactory factory) {
  if (contains(name)) throw std::logic_error("scheme '" + name + "' registered twice");
  entries_.push_back({name, {summary, default_spec, uses_kernel, std::move(factory)}});
}

bool SchemeRegistry::contains(const std::string& name) const {
  for (const auto& entry : entries_) {
    if (entry.first == name) return true;
  }
  return false;
}

std::unique_ptr<Scheme> SchemeRegistry::create(const std::string& method,
                                               const std::string& what) const {
  const std::size_t slash = method.find('/');
  const std::string scheme_text = method.substr(0, slash);
  const std::string kernel_text = slash == std::string::npos ? "" : method.substr(slash + 1);
  const Spec spec = Spec::parse(scheme_text, what);
  for (const auto& [name, entry] : entries_) {
    if (name != spec.name()) continue;
    if (entry.uses_kernel && kernel_text.empty()) {
      throw InputError(describe_bad_value(what, "method", "'" + method + "'",
                                          "'" + name + "/<kernel>', a kernel for scheme '" +
                                              name + "' (see `abcirl methods`)"));
    }
    if (!entry.uses_kernel && !kernel_text.empty()) {
      throw InputError(describe_bad_value(what, "method", "'" + method + "'",
                                          "'" + name + "' without a kernel"));
    }
    std::unique_ptr<Scheme> scheme = entry.factory(spec, kernel_text);
    spec.finish();
    return scheme;
  }
  throw InputError(describe_bad_value(what, "scheme", "'" + spec.name() + "'",
                                      "one of: " + known_names(entries_)));
}

std::vector<std::string> SchemeRegistry::default_methods() const {
  std::vector<std::string> methods;
  for (const auto& [name, entry] : entries_) {
    if (!entry.uses_kernel) {
      methods.push_back(entry.default_spec);
      continue;
    }
    for (const std::string& kernel : KernelRegistry::instance().names()) {
      methods.push_back(entry.default_spec + "/" + kernel);
    }
  }
  return methods;
}

std::vector<std::string> SchemeRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& entry : entries_) names.push_back(entry.first);
  return names;
}

const std::string& SchemeRegistry::summary(const std::string& name) const {
  for (const auto& entry : entries_) {
    if (entry.first == name) return entry.second.summary;
  }
  throw std::out_of_range("no scheme " + name);
}

}  // namespace abcirl
