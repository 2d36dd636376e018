#pragma once
// Wall time a solver spends inside its steps: the stage breakdown of a run (summary.json) and of
// `fluidbed bench` comes from these, so the time loop itself carries no timing code.
#include <chrono>

namespace fluidbed {

class BusyTime {
 public:
  class Scope {
   public:
    explicit Scope(BusyTime& owner) : owner_(owner), start_(std::chrono::steady_clock::now()) {}
    ~Scope() { owner_.seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    BusyTime& owner_;
    std::chrono::steady_clock::time_point start_;
  };

  Scope measure() { return Scope(*this); }
  double seconds() const { return seconds_; }

 private:
  double seconds_ = 0.0;
};

}  // namespace fluidbed
