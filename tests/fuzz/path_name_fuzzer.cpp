// libFuzzer target for the one check of every name that becomes a path (core/path_name.h): a
// config's name, `infer --name`, a trajectory's name. The contract: an accepted name is one
// plain path component that cannot leave its folder, hide, look like a flag or a temporary, or
// break a CSV row; require_path_name() agrees with path_name_problem() and refuses with
// InputError only.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <abcirl/core/error.h>
#include <abcirl/core/path_name.h>

namespace {

[[noreturn]] void bug(const std::string& name, const char* what) {
  std::fprintf(stderr, "path name check: %s (%zu bytes)\n", what, name.size());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string name(reinterpret_cast<const char*>(data), size);
  const bool accepted = !abcirl::path_name_problem(name).has_value();
  bool refused = false;
  try {
    abcirl::require_path_name(name, "fuzz", "name");
  } catch (const abcirl::InputError&) {
    refused = true;
  }
  if (accepted == refused) bug(name, "require_path_name disagrees with path_name_problem");
  if (!accepted) return 0;
  if (name.empty() || name.size() > abcirl::kMaxPathNameBytes) bug(name, "accepted a length");
  if (name == "." || name == ".." || name.front() == '.' || name.front() == '-') {
    bug(name, "accepted a name that leaves, hides or looks like a flag");
  }
  if (name.find_first_of("/\\,\n\r\"\0 ", 0, 8) != std::string::npos) {
    bug(name, "accepted a separator, a comma, a quote, a space or a control byte");
  }
  if (name.find(".partial-") != std::string::npos) bug(name, "accepted a temporary's name");
  for (const char c : name) {
    if (static_cast<unsigned char>(c) >= 0x80 || static_cast<unsigned char>(c) < 0x20) {
      bug(name, "accepted a non-ASCII or control byte");
    }
  }
  return 0;
}
