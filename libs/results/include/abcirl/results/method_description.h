#pragma once

#include <string>
#include <vector>

namespace abcirl {

/// One parameter of a method's scheme or kernel: its value and its default.
struct MethodParameter {
  std::string key;
  double value = 0.0;
  double default_value = 0.0;

  bool is_default() const { return value == default_value; }
};

/// A method as its results describe it (key "method_descriptions" of run.json and
/// experiment.json, docs/formats.md): parsed once, by the method registry when the run was
/// configured, so that a reader never parses the label text of the tables' `method` column.
struct MethodDescription {
  std::string label;   ///< the tables' `method` column, e.g. "windowed:w=5/gaussian"
  std::string scheme;  ///< the registered scheme's name: "grid", "windowed", "likelihood", "mle"
  std::vector<MethodParameter> scheme_parameters;  ///< in key order
  std::string kernel;  ///< the registered kernel's name, e.g. "exponential"; "" without one
  std::vector<MethodParameter> kernel_parameters;  ///< in key order
  /// The scheme's and the kernel's canonical texts ("windowed:w=5", "exponential:gamma=10"),
  /// for display only.
  std::string scheme_label;
  std::string kernel_label;

  /// The parameter `key` of the kernel (or scheme); nullptr when it has none of that name.
  const MethodParameter* kernel_parameter(const std::string& key) const;
  const MethodParameter* scheme_parameter(const std::string& key) const;
  /// The same scheme with the same parameter values (the kernels may differ).
  bool same_scheme(const MethodDescription& other) const;
  /// The kernel at the defaults of every parameter: the kernel as docs/model.md 4 defines it.
  bool kernel_at_defaults() const;
};

/// The JSON text of `descriptions`: an array of objects {"label", "scheme": {"name",
/// "label", "parameters": {key: {"value", "default"}}}, "kernel": {...} or null}.
std::string method_descriptions_json(const std::vector<MethodDescription>& descriptions);

/// Reads what method_descriptions_json() wrote; InputError naming `where` and the bad value.
std::vector<MethodDescription> read_method_descriptions(const std::string& json_text,
                                                        const std::string& where);

/// The description of `label` in `descriptions`; nullptr when none has that label.
const MethodDescription* find_method(const std::vector<MethodDescription>& descriptions,
                                     const std::string& label);

}  // namespace abcirl
