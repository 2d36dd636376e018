#include "fluidbed/io/subprocess.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace fluidbed {

pid_t spawn_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log_file,
                    bool quiet) {
  if (argv.empty()) throw std::invalid_argument("spawn_process: empty command");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string target = log_file ? log_file->string() : std::string("/dev/null");
  if (log_file || quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, target.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = 0;
  const int rc = argv[0].find('/') == std::string::npos
                     ? posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ)
                     : posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

void exec_process(const std::vector<std::string>& argv, const std::filesystem::path& log_file) {
  if (argv.empty()) throw std::invalid_argument("exec_process: empty command");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw std::runtime_error("cannot write " + log_file.string() + ": " + std::strerror(errno));
  std::fflush(nullptr);
  // Kept (closed by a successful exec) so that a failed exec can report on the real stderr.
  const int saved_out = ::fcntl(1, F_DUPFD_CLOEXEC, 3), saved_err = ::fcntl(2, F_DUPFD_CLOEXEC, 3);
  ::dup2(log, 1);
  ::dup2(log, 2);
  ::close(log);
  if (argv[0].find('/') == std::string::npos) ::execvp(args[0], args.data());
  else ::execv(args[0], args.data());
  const int error = errno;
  ::dup2(saved_out, 1);
  ::dup2(saved_err, 2);
  ::close(saved_out);
  ::close(saved_err);
  throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
}

int wait_process(pid_t pid) {
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, 0) >= 0) break;
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

int run_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log_file, bool quiet) {
  return wait_process(spawn_process(argv, log_file, quiet));
}

std::filesystem::path current_executable() {
  std::error_code error;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this program's executable (/proc/self/exe): " + error.message());
  return p;
}

}  // namespace fluidbed
