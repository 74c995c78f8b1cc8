#pragma once

#include <string>

namespace abcirl {

/// Method labels are "<scheme>/<kernel>" (or a bare scheme, "likelihood"); the kernel part, or
/// "" when there is none.
std::string kernel_of(const std::string& method);

/// The scheme part of a method label ("grid", "windowed:w=5", "likelihood").
std::string scheme_of(const std::string& method);

}  // namespace abcirl
