#pragma once
// The fluidbed binary run as a script runs it: an argument vector passed as is (no shell, so any
// byte string is one argument), a working folder, stdout and stderr captured separately, a time
// limit; and the checks every invocation must pass whatever its arguments.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fluidbed::testing {

struct CliOutcome {
  int exit_code = -1;  // 128 + signal for a child killed by a signal
  bool timed_out = false;
  std::string out, err;
  double seconds = 0.0;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `env` entries ("NAME=value") are added to (or replace those of) this process's environment.
inline CliOutcome run_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                          double timeout_s = 120.0, const std::vector<std::string>& env = {},
                          const std::vector<std::string>& prefix = {}) {
  const std::filesystem::path out = cwd / ".cli_stdout", err = cwd / ".cli_stderr";
  std::vector<std::string> argv_text = prefix;
  argv_text.emplace_back(FLUIDBED_BINARY);
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& mine : env) replaced = replaced || entry.substr(0, entry.find('=') + 1) == mine.substr(0, mine.find('=') + 1);
    if (!replaced) env_text.push_back(entry);
  }
  env_text.insert(env_text.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  CliOutcome r;
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    r.err = "spawn failed";
    return r;
  }
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      ::kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// What every invocation must satisfy (docs/reliability.md): no signal, no time-out, an exit code
// of the table (0 success, 1 other error, 2 usage or config error, 3 blow-up); on failure exactly
// one error line on stderr, the last one, any line before it a warning; on success warnings
// only; and no number printed with dozens of digits (the limits of double in CLI11's messages).
// A long number that is one of the arguments, echoed, is fine. Returns "" when all hold, else
// what did not.
inline std::string invocation_problem(const CliOutcome& r, const std::vector<std::string>& args = {}) {
  if (r.timed_out) return "timed out";
  if (r.exit_code >= 128) return "killed by signal " + std::to_string(r.exit_code - 128);
  if (r.exit_code < 0 || r.exit_code > 3) return "exit code " + std::to_string(r.exit_code) + " is not in the table";
  const auto lines = lines_of(r.err);
  std::size_t errors = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const bool error = l.rfind("fluidbed: error: ", 0) == 0;
    const bool warning = l.rfind("fluidbed: warning: ", 0) == 0;
    if (!error && !warning) return "stderr line " + std::to_string(i + 1) + " is neither an error nor a warning";
    if (error && i + 1 != lines.size()) return "an error line is not the last line of stderr";
    errors += error;
    for (std::size_t k = 0; k < l.size();) {
      std::size_t end = k;
      while (end < l.size() && l[end] >= '0' && l[end] <= '9') ++end;
      if (end - k > 40) {
        const std::string number = l.substr(k, end - k);
        bool echoed = false;
        for (const auto& a : args) echoed = echoed || a.find(number) != std::string::npos;
        if (!echoed) return "stderr prints a number of more than 40 digits";
      }
      k = end == k ? k + 1 : end;
    }
  }
  if (r.exit_code == 0 && errors != 0) return "an error line with exit code 0";
  if (r.exit_code != 0 && errors != 1) return "exit code " + std::to_string(r.exit_code) + " without exactly one error line";
  return {};
}

}  // namespace fluidbed::testing
