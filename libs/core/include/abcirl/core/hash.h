#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace abcirl {

/// 64-bit FNV-1a of `text`, as 16 hex digits: a cheap, stable fingerprint used to tell whether
/// a result was produced from the same configuration and code (not a cryptographic hash).
std::string fingerprint(std::string_view text);

/// Incremental form of fingerprint().
class Fingerprint {
 public:
  void add(std::string_view text);
  std::string hex() const;

 private:
  std::uint64_t state_ = 14695981039346656037ULL;
};

}  // namespace abcirl
