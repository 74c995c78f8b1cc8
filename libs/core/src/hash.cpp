#include <array>
#include <cstdio>

#include <abcirl/core/hash.h>

namespace abcirl {

void Fingerprint::add(std::string_view text) {
  for (const char c : text) {
    state_ ^= static_cast<unsigned char>(c);
    state_ *= 1099511628211ULL;
  }
}

std::string Fingerprint::hex() const {
  std::array<char, 17> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%016llx", static_cast<unsigned long long>(state_));
  return std::string(buffer.data(), 16);
}

std::string fingerprint(std::string_view text) {
  Fingerprint hash;
  hash.add(text);
  return hash.hex();
}

}  // namespace abcirl
