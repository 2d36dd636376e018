#pragma once
// Settings of the fluid-particle coupling (the "coupling" object of a config; docs/config.md).
#include "fluidbed/closures/particle_fluid_force.hpp"

namespace fluidbed {

struct CouplingConfig {
  int satellite_points = 32;
  closures::ForceModel force_model;
  bool pressure_gradient_force = true;
  // dt_CFD / dt_DEM: derived from gas.dt and dem.dt, which must divide into a whole number.
  int dem_steps_per_cfd_step = 10;
};


}  // namespace fluidbed
