#pragma once
// Child processes without a shell (arguments are passed as they are, so no quoting problems):
// the sweep's runs and the plotting scripts; and the sweep's array tasks, which become their run.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed {

// Starts argv[0] (searched on PATH when it has no '/'). stdout and stderr go to log_file
// (created/truncated) when given, else to /dev/null when quiet, else they are inherited.
// Throws std::runtime_error when the program cannot be started.
pid_t spawn_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log_file,
                    bool quiet = false);

// Replaces this process by argv[0] (searched on PATH when it has no '/'), its stdout and stderr
// going to log_file (created/truncated): what a batch system's task does, so that the signals the
// scheduler sends reach the program itself. Returns only by throwing std::runtime_error, with this
// process's own stdout and stderr back in place.
[[noreturn]] void exec_process(const std::vector<std::string>& argv, const std::filesystem::path& log_file);

// Waits for the child; its exit status, or 128 + the signal that ended it.
int wait_process(pid_t pid);

int run_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log_file = std::nullopt,
                bool quiet = false);

// This program's own executable (/proc/self/exe), for starting more of itself.
std::filesystem::path current_executable();

}  // namespace fluidbed
