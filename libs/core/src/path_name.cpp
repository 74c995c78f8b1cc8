#include <abcirl/core/error.h>
#include <abcirl/core/path_name.h>

namespace abcirl {
namespace {

bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

// The bad value as the message shows it: control characters (a newline) escaped, long names
// cut.
std::string shown(std::string_view name) {
  constexpr std::size_t kShown = 60;
  std::string text = "'";
  for (const char c : name.substr(0, kShown)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      static const char* const kHex = "0123456789abcdef";
      text += "\\x";
      text += kHex[byte >> 4];
      text += kHex[byte & 15];
    } else {
      text += c;
    }
  }
  if (name.size() > kShown) text += "... (" + std::to_string(name.size()) + " bytes)";
  return text + "'";
}

}  // namespace

std::optional<std::string> path_name_problem(std::string_view name) {
  const std::string rule =
      "a name of 1 to " + std::to_string(kMaxPathNameBytes) +
      " ASCII letters, digits, '_', '-' and '.', starting with a letter, a digit or '_'";
  if (name.empty()) return "an empty name: expected " + rule;
  if (name.size() > kMaxPathNameBytes) {
    return std::to_string(name.size()) + " bytes: expected " + rule;
  }
  for (const char c : name) {
    if (!is_name_character(c)) {
      const auto byte = static_cast<unsigned char>(c);
      std::string what =
          byte < 0x20 || byte >= 0x7f ? "a control or non-ASCII byte" : std::string("'") + c + "'";
      return "holds " + what + ": expected " + rule;
    }
  }
  if (name.front() == '.' || name.front() == '-') {
    return std::string("starts with '") + name.front() + "': expected " + rule;
  }
  if (name.find(".partial-") != std::string_view::npos) {
    return "holds '.partial-', the mark of a temporary: expected " + rule;
  }
  return std::nullopt;
}

void require_path_name(std::string_view name, const std::string& where, const std::string& key) {
  if (const std::optional<std::string> problem = path_name_problem(name)) {
    throw InputError((where.empty() ? std::string() : where + ": ") + "'" + key +
                     "' = " + shown(name) + ": " + *problem);
  }
}

}  // namespace abcirl
