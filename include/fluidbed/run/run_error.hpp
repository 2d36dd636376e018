#pragma once
// Errors of a run itself (not of its config), as the command line reports them (exit codes:
// docs/reliability.md).
#include <stdexcept>
#include <string>

namespace fluidbed {

// Did not settle, bad initial state, I/O.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run stopped because it blew up numerically; blowup.h5 in the run folder holds the state.
class BlowUpError : public RunError {
 public:
  using RunError::RunError;
};

// SIGINT/SIGTERM arrived before the time loop began (while settling): nothing to checkpoint.
class InterruptedError : public RunError {
 public:
  InterruptedError(const std::string& what, int signal) : RunError(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

inline constexpr const char* kBlowUpSnapshotName = "blowup.h5";

}  // namespace fluidbed
