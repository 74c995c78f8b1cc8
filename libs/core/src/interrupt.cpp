#include <atomic>
#include <csignal>

#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {
namespace {

std::atomic<bool> interrupt_flag{false};

extern "C" void on_interrupt(int /*signal*/) { interrupt_flag.store(true); }

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupt_requested() { return interrupt_flag.load(); }

void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace abcirl
