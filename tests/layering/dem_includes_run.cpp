// Must not compile: the DEM is below the run layer and cannot see the run config.
#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/run/config.hpp"
