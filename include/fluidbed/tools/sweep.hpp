#pragma once
// `fluidbed sweep SWEEP.json`: one base config run under a list of overrides, each in its own
// folder, as child processes (`fluidbed run`), then one combined analysis. A run whose folder
// holds final.h5 and the same config is finished and not redone, so an interrupted sweep resumes
// where it stopped. File format: docs/analysis.md.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed {

struct SweepRun {
  std::string name;   // folder name under the sweep's output dir
  std::string label;  // legend text (default: name)
  std::string case_name;  // runs of one case differ only in what the case allows, e.g. the bed seed (default: label)
  nlohmann::json override = nlohmann::json::object();
};

struct SweepSpec {
  std::filesystem::path file;
  nlohmann::json base;  // the base config, as loaded
  std::filesystem::path base_file;
  std::filesystem::path output_dir;
  std::optional<double> end_time_s;  // sets time.end of every run
  nlohmann::json common = nlohmann::json::object();  // merged into every run before its own override
  std::vector<SweepRun> runs;
  std::optional<double> analysis_from_s, analysis_to_s;
};

// Expands "a.b.c": v keys into nested objects (recursively), so overrides may use either form.
nlohmann::json expand_dotted_keys(const nlohmann::json& patch);

// Throws ConfigError naming the sweep file and key.
SweepSpec load_sweep(const std::filesystem::path& file);

// base <- common <- run override (RFC 7386 merge patch; null deletes a key), then time.end and
// output.dir set by the sweep.
nlohmann::json merged_run_config(const SweepSpec& spec, const SweepRun& run);
std::filesystem::path run_folder(const SweepSpec& spec, const SweepRun& run);

enum class SweepRunState { finished, not_started, unfinished, config_changed };
// finished: final.h5 exists and config.json equals `merged`.
SweepRunState sweep_run_state(const std::filesystem::path& folder, const nlohmann::json& merged);

struct SweepOptions {
  int jobs = 1;
  int threads = 0;  // all runs together; 0: the machine's cores
  std::optional<double> end_time_s;  // overrides the sweep file's end_time
  std::optional<double> from_s, to_s;  // analysis window (overrides the sweep file's)
  bool plots = true;
  bool analyze = true;
  std::ostream* log = nullptr;
};

// Returns the exit status: 0 when every run finished and the analysis was written, 1 when a run
// failed (the others still run and are analysed), 130 when interrupted.
int run_sweep(SweepSpec spec, const SweepOptions& options);

}  // namespace fluidbed
