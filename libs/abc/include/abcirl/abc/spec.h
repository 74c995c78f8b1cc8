#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace abcirl {

/// One parameter of a spec as a factory read it: its value and its default, both as canonical
/// text (format_double, or the integer's digits).
struct SpecParameter {
  std::string key;
  std::string value;
  std::string default_value;
};

/// A parsed method specification "name:key=value:key=value" (for example
/// "exponential:gamma=10" or "windowed:w=5"). Factories read their parameters through it, and
/// finish() rejects any key nobody read, so a typo is an error, not a silent default.
class Spec {
 public:
  /// Parses `text`; `what` names the flag or config key it came from, for messages. Throws
  /// InputError for an empty name or a parameter without '='.
  static Spec parse(std::string_view text, std::string what);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  /// Where the spec came from (a flag or config key), for error messages.
  const std::string& what() const { return what_; }

  /// Parameter `key` as a finite number (default when absent); InputError unless
  /// `low <= value <= high` (strictly above `low` when `open_low`).
  double number(const std::string& key, double fallback, double low, double high,
                bool open_low = false) const;
  /// As number(), but a parameter that is absent or set to its default stays out of
  /// canonical(): for a parameter added to a method later, so that the labels of the method
  /// without it do not change (the Gaussian kernels' bandwidth keeps "gaussian" the study's
  /// label, and "gaussian:bandwidth=1" is the same method). finish() still names it.
  double optional_number(const std::string& key, double fallback, double low, double high,
                         bool open_low = false) const;
  /// Parameter `key` as an integer in [low, high] (default when absent).
  int integer(const std::string& key, int fallback, int low, int high) const;
  /// Throws InputError naming any parameter that no accessor asked for.
  void finish() const;

  /// The canonical text: name then every parameter as read, in key order, so that
  /// "exponential" and "exponential:gamma=10" label the same method identically. Complete
  /// once a factory has read every parameter (KernelRegistry::parse, SchemeRegistry::parse).
  std::string canonical() const;
  /// Every parameter a factory read, in key order, with its value and its default (those left
  /// out of canonical() included): the typed form of the spec, for the results' sidecars.
  std::vector<SpecParameter> parameters() const;

 private:
  std::string what_;
  std::string text_;
  std::string name_;
  std::map<std::string, std::string> parameters_;
  mutable std::map<std::string, std::string> used_;
  mutable std::set<std::string> known_;                ///< asked for by optional_number
  mutable std::map<std::string, SpecParameter> read_;  ///< every parameter read, by key
};

}  // namespace abcirl
