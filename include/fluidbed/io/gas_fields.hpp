#pragma once
// Snapshot output of the gas fields into an HDF5 group (the snapshot writer decides the file and
// group). Arrays are row-major with z slowest, so dims read [nz, ny, nx] (+1 on the staggered
// direction); dataset names and units are listed in docs/gas_solver.md ("Output").
#include <hdf5.h>

#include "fluidbed/cfd/gas_solver.hpp"

namespace fluidbed {

void write_gas_fields(hid_t group, const GasSolver& gas);

}  // namespace fluidbed
