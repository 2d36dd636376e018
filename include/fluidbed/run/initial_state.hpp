#pragma once
// The particles at t = 0: inserted at random and settled under gravity (through the same time
// loop as a run, as DEM steps), or read from a snapshot or CSV and checked (shape, containment,
// overlaps).
#include <cstdint>
#include <iosfwd>

#include "fluidbed/dem/particle_state.hpp"
#include "fluidbed/run/config.hpp"

namespace fluidbed {

struct SettleReport {
  bool performed = false;
  double time_s = 0.0;  // simulated settling time
  std::int64_t steps = 0;
  double wall_time_s = 0.0;
};

// Throws RunError (bad file, did not settle), BlowUpError or InterruptedError (while settling).
ParticleState prepare_initial_state(const Config& config, SettleReport& report, std::ostream* log, bool terminal);

}  // namespace fluidbed
