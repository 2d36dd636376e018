// Must not compile: the coupling is below io (files are written above the solvers).
#include "fluidbed/coupling/fluid_particle_coupling.hpp"
#include "fluidbed/io/snapshot.hpp"
