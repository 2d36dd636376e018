#pragma once
// Figures are drawn by Python scripts (scripts/plot_*.py, matplotlib) that read the CSVs written
// by the C++ analysis. Plotting is optional: when no interpreter with matplotlib is found the CSVs
// are still there and the caller gets a warning saying why.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed {

// The first of $FLUIDBED_PYTHON, /usr/bin/python3 (Debian's, which has python3-matplotlib) and
// python3 on PATH that imports matplotlib and numpy; nullopt with *why set when none does.
std::optional<std::string> find_plot_python(std::string* why);

// The folder holding the plot scripts: $FLUIDBED_SCRIPTS_DIR, the source tree's scripts/ (built
// in), or scripts/ beside or above the executable.
std::optional<std::filesystem::path> find_script(const std::string& name, std::string* why);

// Runs scripts/<script> with args. Returns an empty string on success, else a warning.
std::string run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace fluidbed
