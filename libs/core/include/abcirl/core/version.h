#pragma once

#include <string_view>

namespace abcirl {

/// "<project version>+src.<fingerprint>", recorded in every result file.
std::string_view version();

/// 16 hex digits hashing every source and config file that can change a result.
std::string_view source_fingerprint();

}  // namespace abcirl
