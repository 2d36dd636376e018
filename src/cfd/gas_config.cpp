#include "fluidbed/cfd/gas_config.hpp"

namespace fluidbed {

GasConfig parse_gas_config(const ConfigReader& gas) {
  GasConfig config;
  config.enabled = gas.boolean("enabled", false);
  if (config.enabled) gas.fail("enabled", "the gas solver is not available in this build yet");
  gas.reject_unknown_keys();
  return config;
}

}  // namespace fluidbed
