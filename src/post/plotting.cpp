#include "fluidbed/post/plotting.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include "fluidbed/io/subprocess.hpp"

#ifndef FLUIDBED_SCRIPTS_DIR
#define FLUIDBED_SCRIPTS_DIR ""
#endif

namespace fluidbed {

namespace fs = std::filesystem;

std::optional<std::string> find_plot_python(std::string* why) {
  static std::once_flag once;
  static std::optional<std::string> found;
  static std::string reason;
  std::call_once(once, [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("FLUIDBED_PYTHON"); env && *env) candidates.emplace_back(env);
    candidates.emplace_back("/usr/bin/python3");
    candidates.emplace_back("python3");
    for (const auto& c : candidates) {
      if (c.find('/') != std::string::npos && !fs::exists(c)) continue;
      int rc = 127;
      try {
        rc = run_process({c, "-c", "import matplotlib, numpy"}, std::nullopt, true);
      } catch (const std::exception&) {
        continue;
      }
      if (rc == 0) {
        found = c;
        return;
      }
    }
    reason = "no Python with matplotlib and numpy (tried $FLUIDBED_PYTHON, /usr/bin/python3, python3 on PATH; "
             "on Debian: apt-get install python3-matplotlib)";
  });
  if (!found && why) *why = reason;
  return found;
}

std::optional<fs::path> find_script(const std::string& name, std::string* why) {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("FLUIDBED_SCRIPTS_DIR"); env && *env) dirs.emplace_back(env);
  if (*FLUIDBED_SCRIPTS_DIR) dirs.emplace_back(FLUIDBED_SCRIPTS_DIR);
  try {
    const fs::path exe_dir = current_executable().parent_path();
    dirs.push_back(exe_dir / "scripts");
    dirs.push_back(exe_dir.parent_path() / "scripts");
  } catch (const std::exception&) {
  }
  for (const auto& d : dirs) {
    if (fs::exists(d / name)) return d / name;
  }
  if (why) *why = "plot script " + name + " not found (set FLUIDBED_SCRIPTS_DIR to fluidbed's scripts/ folder)";
  return std::nullopt;
}

std::string run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  std::string why;
  const auto python = find_plot_python(&why);
  if (!python) return "figures not drawn: " + why;
  const auto path = find_script(script, &why);
  if (!path) return "figures not drawn: " + why;
  std::vector<std::string> argv{*python, path->string()};
  argv.insert(argv.end(), args.begin(), args.end());
  // The script's output goes to a log: a Python traceback (or matplotlib's chatter) on fluidbed's
  // stderr would break its one-line errors; the last line of a traceback names the cause.
  static std::atomic<int> calls{0};
  const fs::path log = fs::temp_directory_path() / ("fluidbed_plot_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(calls++) + ".log");
  struct RemoveLog {
    fs::path file;
    ~RemoveLog() {
      std::error_code ignored;
      fs::remove(file, ignored);
    }
  } remove_log{log};
  int rc = 127;
  try {
    rc = run_process(argv, log);
  } catch (const std::exception& e) {
    return std::string("figures not drawn: ") + e.what();
  }
  if (rc == 0) return {};
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return "figures not drawn: " + path->string() + " exited with status " + std::to_string(rc) +
         (last.empty() ? std::string() : " (" + last + ")");
}

}  // namespace fluidbed
