#pragma once
// Which config changes a resumed run accepts.
#include <nlohmann/json.hpp>

#include <string>

namespace fluidbed {

// A resumed run must use the checkpoint's config; only time.end and the output settings may
// differ. Throws ConfigError naming the first key that differs otherwise.
void check_resume_config(const nlohmann::json& config, const std::string& checkpoint_config_json,
                         const std::string& checkpoint_file);

}  // namespace fluidbed
