#include <charconv>
#include <cmath>
#include <set>
#include <type_traits>

#include <abcirl/abc/spec.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>

namespace abcirl {
namespace {

// What number() and integer() share: parameter `key` parsed as a T by std::from_chars (the
// whole text, and a finite value), or `fallback` when the spec does not set it. InputError
// naming `where` (the source and "name:key"), the text and `expected` otherwise.
template <typename T>
T read_parameter(const std::map<std::string, std::string>& parameters, const std::string& key,
                 T fallback, const std::string& what, const std::string& where,
                 const char* expected) {
  const auto found = parameters.find(key);
  if (found == parameters.end()) return fallback;
  const std::string& text = found->second;
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  bool finite = true;
  if constexpr (std::is_floating_point_v<T>) finite = std::isfinite(value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !finite) {
    throw InputError(describe_bad_value(what, where, "'" + text + "'", expected));
  }
  return value;
}

}  // namespace

Spec Spec::parse(std::string_view text, std::string what) {
  Spec spec;
  spec.what_ = std::move(what);
  spec.text_ = std::string(text);
  std::size_t start = 0;
  bool first = true;
  while (start <= text.size()) {
    std::size_t end = text.find(':', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string part(text.substr(start, end - start));
    if (first) {
      if (part.empty()) {
        throw InputError(describe_bad_value(spec.what_, "method", "'" + spec.text_ + "'",
                                            "name[:key=value]..."));
      }
      spec.name_ = part;
      first = false;
    } else {
      const std::size_t equals = part.find('=');
      if (equals == std::string::npos || equals == 0) {
        throw InputError(describe_bad_value(spec.what_, spec.name_ + " parameter", "'" + part + "'",
                                            "key=value"));
      }
      // A key given twice would silently keep one of its values.
      if (!spec.parameters_.emplace(part.substr(0, equals), part.substr(equals + 1)).second) {
        throw InputError(describe_bad_value(spec.what_, spec.name_ + " parameter", "'" + part + "'",
                                            "each key once (in '" + spec.text_ + "')"));
      }
    }
    start = end + 1;
  }
  return spec;
}

double Spec::number(const std::string& key, double fallback, double low, double high,
                    bool open_low) const {
  const double value =
      read_parameter(parameters_, key, fallback, what_, name_ + ":" + key, "a finite number");
  const bool below = open_low ? !(value > low) : !(value >= low);
  if (below || !(value <= high)) {
    throw InputError(describe_bad_value(what_, name_ + ":" + key, format_double(value),
                                        std::string(open_low ? "> " : ">= ") + format_double(low) +
                                            " and <= " + format_double(high)));
  }
  used_[key] = format_double(value);
  read_[key] = {key, format_double(value), format_double(fallback)};
  return value;
}

double Spec::optional_number(const std::string& key, double fallback, double low, double high,
                             bool open_low) const {
  known_.insert(key);
  if (!parameters_.count(key)) {
    read_[key] = {key, format_double(fallback), format_double(fallback)};
    return fallback;
  }
  const double value = number(key, fallback, low, high, open_low);
  // The default given explicitly is the same method, so it gets the same label:
  // "gaussian:bandwidth=1" is "gaussian" (a method listed twice is refused by label).
  if (value == fallback) used_.erase(key);
  return value;
}

int Spec::integer(const std::string& key, int fallback, int low, int high) const {
  const int value =
      read_parameter(parameters_, key, fallback, what_, name_ + ":" + key, "an integer");
  if (value < low || value > high) {
    throw InputError(
        describe_bad_value(what_, name_ + ":" + key, std::to_string(value),
                           "an integer in " + std::to_string(low) + ".." + std::to_string(high)));
  }
  used_[key] = std::to_string(value);
  read_[key] = {key, std::to_string(value), std::to_string(fallback)};
  return value;
}

void Spec::finish() const {
  for (const auto& [key, value] : parameters_) {
    if (!used_.count(key) && !known_.count(key)) {
      std::set<std::string> keys = known_;
      for (const auto& [used_key, unused] : used_) keys.insert(used_key);
      std::string known;
      for (const std::string& known_key : keys) known += (known.empty() ? "" : ", ") + known_key;
      throw InputError(describe_bad_value(
          what_, name_ + ":" + key, "'" + value + "'",
          known.empty() ? "no parameters for '" + name_ + "'" : "one of: " + known));
    }
  }
}

std::vector<SpecParameter> Spec::parameters() const {
  std::vector<SpecParameter> parameters;
  for (const auto& [key, parameter] : read_) parameters.push_back(parameter);
  return parameters;
}

std::string Spec::canonical() const {
  std::string text = name_;
  for (const auto& [key, value] : used_) text += ":" + key + "=" + value;
  return text;
}

}  // namespace abcirl
