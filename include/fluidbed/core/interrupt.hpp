#pragma once
// SIGINT / SIGTERM as a request to stop cleanly: while an InterruptHandlers object lives, the
// signals only record themselves, and the time loop polls interrupt_signal() between outer steps
// (it then writes a checkpoint and exits). The handlers are one-shot: a second signal of the
// same kind has its default effect, so a stuck run can still be stopped at once.
#include <signal.h>

namespace fluidbed {

class InterruptHandlers {
 public:
  InterruptHandlers();   // installs the handlers and clears any earlier request
  ~InterruptHandlers();  // restores the previous handlers
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

// The signal number of a pending request (SIGINT or SIGTERM), 0 if none.
int interrupt_signal();
const char* signal_name(int signal);

}  // namespace fluidbed
