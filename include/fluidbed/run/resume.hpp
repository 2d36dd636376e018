#pragma once
// Resuming a run from its checkpoint: which config changes a resumed run accepts.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/run/config.hpp"

namespace fluidbed {

// A resumed run must use the checkpoint's config; only time.end and the output settings may
// differ. Throws ConfigError naming the first key that differs otherwise.
void check_resume_config(const nlohmann::json& config, const std::string& checkpoint_config_json,
                         const std::string& checkpoint_file);

// The checkpoint to resume from: readable, of this config, and not past its end (last_step).
// Throws RunError or ConfigError naming the file and the problem.
Checkpoint open_checkpoint(const Config& config, const std::filesystem::path& file, std::int64_t last_step,
                           std::ostream* log);

}  // namespace fluidbed
