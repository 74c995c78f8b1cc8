#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/spec.h>

namespace abcirl {

/// The parameter that sets a forecast's sharpness (docs/model.md 5): a kernel's gamma or scale
/// s, a policy's beta. An empty name: none (a flat forecast).
struct ForecastTemperature {
  std::string_view name;
  double value = 0.0;
  bool known() const { return !name.empty(); }
};

/// An ABC similarity kernel (docs/model.md 4): turns one step's distances d_i between simulated and
/// observed next positions into unnormalised log weights. Schemes normalise with log-sum-exp.
/// A kernel has no label of its own: its label is the canonical text of the Spec it was built
/// from (Spec::canonical, e.g. "exponential:gamma=10"), so it cannot disagree with its parameters.
class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Writes log w_i for every distance (`log_weights` is resized).
  virtual void log_weights(const Eigen::VectorXd& distances,
                           Eigen::VectorXd& log_weights) const = 0;
  /// The scale a kernel takes from its own step's distances (the Gaussian kernels' s, the
  /// population standard deviation); 0 for a kernel without one (the default).
  virtual double step_scale(const Eigen::VectorXd& distances) const {
    (void)distances;
    return 0.0;
  }
  /// log w of `distances` at a scale given from outside: a forecast reads the kernel as a
  /// distribution before its step's distances exist, at the previous step's scale
  /// (docs/model.md 5). log_weights(d) is log_weights_at_scale(d, step_scale(d)). The default,
  /// for a kernel without a scale, is log_weights().
  virtual void log_weights_at_scale(const Eigen::VectorXd& distances, double scale,
                                    Eigen::VectorXd& log_weights) const {
    (void)scale;
    this->log_weights(distances, log_weights);
  }
  /// The kernel's temperature at `scale`, reported beside its scores (the exponential kernel's
  /// gamma, a Gaussian kernel's s); none by default.
  virtual ForecastTemperature temperature(double scale) const {
    (void)scale;
    return {};
  }
};

/// Builds a kernel from its parsed spec; reads its parameters with Spec accessors.
using KernelFactory = std::function<std::unique_ptr<Kernel>(const Spec& spec)>;

/// Kernels by name: the part of a method label after the scheme's `/` (`--method
/// grid/exponential:gamma=10`). Registration: docs/extending.md.
class KernelRegistry {
 public:
  /// The process-wide registry; register_builtin_methods() (scheme.h) fills in the built-ins.
  static KernelRegistry& instance();

  /// Registers `name`; `summary` is shown by `abcirl methods`. Throws on a duplicate name.
  void add(const std::string& name, const std::string& summary, KernelFactory factory);
  /// Parses `text` and validates it by building the kernel once; the returned Spec's
  /// canonical() is the kernel's label. InputError for an unknown name or a bad parameter.
  Spec parse(const std::string& text, const std::string& what) const;
  /// Builds from a spec that parse() returned.
  std::unique_ptr<Kernel> create(const Spec& spec) const;
  /// parse() then create(): what a scheme factory calls with its kernel's canonical text.
  std::unique_ptr<Kernel> create(const std::string& text, const std::string& what) const;
  std::vector<std::string> names() const;
  const std::string& summary(const std::string& name) const;

 private:
  struct Entry {
    std::string summary;
    KernelFactory factory;
  };
  using Entries = std::vector<std::pair<std::string, Entry>>;
  Entries entries_;  // registration order
};

}  // namespace abcirl
