// Must compile: a layer sees its own headers and those of the layers below it (the control that
// shows the failing probes fail for the include alone).
#include "fluidbed/core/vec.hpp"
#include "fluidbed/dem/dem_solver.hpp"

fluidbed::Vec3 layering_probe_origin() { return fluidbed::Vec3::Zero(); }
