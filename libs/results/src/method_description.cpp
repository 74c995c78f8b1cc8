#include <nlohmann/json.hpp>

#include <abcirl/core/error.h>
#include <abcirl/results/method_description.h>

namespace abcirl {
namespace {

using Json = nlohmann::json;

const MethodParameter* find_parameter(const std::vector<MethodParameter>& parameters,
                                      const std::string& key) {
  for (const MethodParameter& parameter : parameters) {
    if (parameter.key == key) return &parameter;
  }
  return nullptr;
}

bool same_values(const std::vector<MethodParameter>& a, const std::vector<MethodParameter>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].key != b[k].key || a[k].value != b[k].value) return false;
  }
  return true;
}

Json part_json(const std::string& name, const std::string& label,
               const std::vector<MethodParameter>& parameters) {
  Json values = Json::object();
  for (const MethodParameter& parameter : parameters) {
    values[parameter.key] = {{"value", parameter.value}, {"default", parameter.default_value}};
  }
  return {{"name", name}, {"label", label}, {"parameters", values}};
}

// One part ("scheme" or "kernel") of a description; InputError naming `where` otherwise.
void read_part(const Json& part, const std::string& where, std::string& name, std::string& label,
               std::vector<MethodParameter>& parameters) {
  const auto bad = [&](const std::string& what, const Json& value, const std::string& expected) {
    throw InputError(describe_bad_value(where, what, value.dump(), expected));
  };
  if (!part.is_object() || !part.contains("name") || !part["name"].is_string() ||
      !part.contains("label") || !part["label"].is_string() || !part.contains("parameters") ||
      !part["parameters"].is_object()) {
    bad("method_descriptions", part, "{\"name\", \"label\", \"parameters\"}");
  }
  name = part["name"].get<std::string>();
  label = part["label"].get<std::string>();
  for (const auto& [key, value] : part["parameters"].items()) {
    if (!value.is_object() || !value.contains("value") || !value["value"].is_number() ||
        !value.contains("default") || !value["default"].is_number()) {
      bad(name + ":" + key, value, "{\"value\": number, \"default\": number}");
    }
    parameters.push_back({key, value["value"].get<double>(), value["default"].get<double>()});
  }
}

}  // namespace

const MethodParameter* MethodDescription::kernel_parameter(const std::string& key) const {
  return find_parameter(kernel_parameters, key);
}

const MethodParameter* MethodDescription::scheme_parameter(const std::string& key) const {
  return find_parameter(scheme_parameters, key);
}

bool MethodDescription::same_scheme(const MethodDescription& other) const {
  return scheme == other.scheme && same_values(scheme_parameters, other.scheme_parameters);
}

bool MethodDescription::kernel_at_defaults() const {
  for (const MethodParameter& parameter : kernel_parameters) {
    if (!parameter.is_default()) return false;
  }
  return true;
}

std::string method_descriptions_json(const std::vector<MethodDescription>& descriptions) {
  Json list = Json::array();
  for (const MethodDescription& method : descriptions) {
    list.push_back(
        {{"label", method.label},
         {"scheme", part_json(method.scheme, method.scheme_label, method.scheme_parameters)},
         {"kernel", method.kernel.empty() ? Json(nullptr)
                                          : part_json(method.kernel, method.kernel_label,
                                                      method.kernel_parameters)}});
  }
  return list.dump();
}

std::vector<MethodDescription> read_method_descriptions(const std::string& json_text,
                                                        const std::string& where) {
  const Json list = Json::parse(json_text);
  if (!list.is_array()) {
    throw InputError(describe_bad_value(where, "method_descriptions", list.dump(), "an array"));
  }
  std::vector<MethodDescription> descriptions;
  for (const Json& item : list) {
    if (!item.is_object() || !item.contains("label") || !item["label"].is_string() ||
        !item.contains("scheme") || !item.contains("kernel")) {
      throw InputError(describe_bad_value(where, "method_descriptions", item.dump(),
                                          "{\"label\", \"scheme\", \"kernel\"}"));
    }
    MethodDescription method;
    method.label = item["label"].get<std::string>();
    read_part(item["scheme"], where, method.scheme, method.scheme_label, method.scheme_parameters);
    if (!item["kernel"].is_null()) {
      read_part(item["kernel"], where, method.kernel, method.kernel_label,
                method.kernel_parameters);
    }
    descriptions.push_back(std::move(method));
  }
  return descriptions;
}

const MethodDescription* find_method(const std::vector<MethodDescription>& descriptions,
                                     const std::string& label) {
  for (const MethodDescription& method : descriptions) {
    if (method.label == label) return &method;
  }
  return nullptr;
}

}  // namespace abcirl
