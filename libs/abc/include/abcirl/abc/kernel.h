#pragma once

#include <abcirl/abc/spec.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace abcirl {

/// An ABC similarity kernel (SPEC.md 4): turns one step's distances d_i between simulated and
/// observed next positions into unnormalised log weights. Schemes normalise with log-sum-exp.
class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Canonical spec, for example "exponential:gamma=10"; labels result rows.
  virtual std::string spec() const = 0;
  /// Writes log w_i for every distance (`log_weights` is resized).
  virtual void log_weights(const Eigen::VectorXd& distances,
                           Eigen::VectorXd& log_weights) const = 0;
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
  /// Parses and builds; InputError for an unknown name or bad parameter.
  std::unique_ptr<Kernel> create(const std::string& text, const std::string& what) const;
  std::vector<std::string> names() const;
  const std::string& summary(const std::string& name) const;

 private:
  struct Entry {
    std::string summary;
    KernelFactory factory;
  };
  std::vector<std::pair<std::string, Entry>> entries_;  // registration order
};

/// log-sum-exp of a vector; -infinity for an empty one.
double log_sum_exp(const Eigen::VectorXd& values);

/// Normalises log weights in place so that exp() sums to one.
void normalise_log_weights(Eigen::VectorXd& log_weights);

}  // namespace abcirl
