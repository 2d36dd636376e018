#include "fluidbed/core/interrupt.hpp"

#include <csignal>

namespace fluidbed {

namespace {

// The one piece of global mutable state: a signal handler can do nothing else portably.
volatile std::sig_atomic_t g_interrupt_signal = 0;

void record_interrupt(int signal) { g_interrupt_signal = signal; }

}  // namespace

InterruptHandlers::InterruptHandlers() {
  g_interrupt_signal = 0;
  struct sigaction action {};
  action.sa_handler = record_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

InterruptHandlers::~InterruptHandlers() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

int interrupt_signal() { return static_cast<int>(g_interrupt_signal); }

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace fluidbed
