#pragma once

#include <string_view>

namespace abcirl {

/// "<project version>+src.<fingerprint>", recorded in every result file.
std::string_view version();

/// 16 hex digits hashing every source and config file that can change a result.
std::string_view source_fingerprint();

/// The build configuration results depend on to the last bit (docs/performance.md): compiler and
/// version, build type and flags, the ISA level of ABCIRL_VECTOR_ARCH (or "portable"), e.g.
/// "GNU 12.2.0, Release (-O3 -DNDEBUG), ISA -march=x86-64-v3 -ffp-contract=off". Recorded in
/// result sidecars and part of their batch fingerprint.
std::string_view build_configuration();

}  // namespace abcirl
