#pragma once

namespace abcirl {

/// Registers every built-in kernel and scheme (libs/abc and libs/likelihood). Commands call this
/// once before reading a config or a --method flag. Idempotent.
void register_all_methods();

}  // namespace abcirl
