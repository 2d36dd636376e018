#pragma once
// The one time loop, for settling a bed and for the run proper: advance the state a step, check
// its numerical health, hand it to the observer (which records, or decides that the loop is
// done), honour SIGINT/SIGTERM, report progress. The observer supplies:
//   bool after_step(std::int64_t step, double time_s)   false: stop here
//   [[noreturn]] void blow_up(std::int64_t step, const std::string& problem)
//   std::string progress_text()
#include <cstdint>
#include <optional>
#include <string>

#include "fluidbed/core/interrupt.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/run/coupled_step.hpp"
#include "fluidbed/run/health.hpp"
#include "fluidbed/run/run_state.hpp"

namespace fluidbed {

struct LoopPlan {
  std::int64_t first_step = 0;  // the loop takes steps first_step + 1 .. last_step
  std::int64_t last_step = 0;
  // The particle check is a pass over the particles: every CFD step (before the coupling reads
  // the positions), less often where steps are cheap.
  std::int64_t particle_check_every = 1;
};

enum class LoopEnd { Finished, Stopped, Interrupted };
struct LoopResult {
  LoopEnd end = LoopEnd::Finished;
  std::int64_t step = 0;  // the last step taken
  int signal = 0;         // for Interrupted
};

// Numerical health after a step: nullopt, or what went wrong (health.hpp).
inline std::optional<std::string> check_health(const RunState& s, const Config& config, const LoopPlan& plan,
                                               std::int64_t step, double time_s) {
  if (s.gas) {
    if (auto problem = check_gas(*s.gas, s.last_gas_step, config, time_s)) return problem;
  }
  if (s.has_particles() && (step % plan.particle_check_every == 0 || step == plan.last_step)) {
    return check_particles(s.particles, s.dem.contact_stats(), config, time_s);
  }
  return std::nullopt;
}

template <class Observer>
LoopResult time_loop(RunState& state, const Config& config, const StepSettings& settings, const LoopPlan& plan,
                     Observer& observer, ProgressReporter* progress) {
  for (std::int64_t step = plan.first_step + 1; step <= plan.last_step; ++step) {
    const double t = static_cast<double>(step) * settings.dt_s;
    try {
      advance(state, settings, step);
    } catch (const GasSolverError& e) {
      observer.blow_up(step, explain_gas_failure(*state.gas, e.what(), config, t));
    }
    if (const auto problem = check_health(state, config, plan, step, t)) observer.blow_up(step, *problem);
    if (!observer.after_step(step, t)) return {LoopEnd::Stopped, step, 0};
    if (const int signal = interrupt_signal()) return {LoopEnd::Interrupted, step, signal};
    if (progress && progress->due(t, step)) progress->show(t, step, observer.progress_text());
  }
  return {LoopEnd::Finished, plan.last_step, 0};
}

}  // namespace fluidbed
