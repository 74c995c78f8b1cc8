#pragma once

namespace abcirl {

/// Installs SIGINT and SIGTERM handlers that only set a flag; long loops poll it between
/// units of work, so an interrupted command stops cleanly with every finished file intact.
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM has arrived.
bool interrupt_requested();

/// Throws abcirl::Interrupted when interrupt_requested().
void throw_if_interrupted();

}  // namespace abcirl
