#pragma once
// Settings of the gas phase (the "gas" object of a config).
#include "fluidbed/config_reader.hpp"

namespace fluidbed {

struct GasConfig {
  bool enabled = false;
};

GasConfig parse_gas_config(const ConfigReader& gas);

}  // namespace fluidbed
