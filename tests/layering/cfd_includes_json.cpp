// Must not compile: the gas solver takes its settings struct and never sees JSON.
#include <nlohmann/json.hpp>

#include "fluidbed/cfd/gas_solver.hpp"
