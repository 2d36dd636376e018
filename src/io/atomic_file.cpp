#include "fluidbed/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

namespace fluidbed {

AtomicFile::AtomicFile(std::filesystem::path destination) : destination_(std::move(destination)) {
  // The process id keeps two writers of the same file from sharing a temporary.
  temporary_ = destination_.parent_path() /
               ("." + destination_.filename().string() + "." + std::to_string(::getpid()) + ".tmp");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

namespace {

// Data on disk before the rename, so that after a crash of the machine (not only of the run) the
// name never points at a file whose blocks were not written yet.
bool sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace

void AtomicFile::commit() {
  if (!sync_path(temporary_, O_RDONLY)) {
    throw std::runtime_error("cannot write " + destination_.string() + " to disk (disk full?)");
  }
  std::error_code error;
  std::filesystem::rename(temporary_, destination_, error);
  if (error) {
    throw std::runtime_error("cannot move " + temporary_.string() + " to " + destination_.string() +
                             ": " + error.message());
  }
  committed_ = true;
  // The rename itself is durable once the folder is synced; failing that is not worth an error.
  const std::filesystem::path folder = destination_.has_parent_path() ? destination_.parent_path() : ".";
  sync_path(folder, O_RDONLY | O_DIRECTORY);
}

std::size_t remove_stale_temporaries(const std::filesystem::path& folder) {
  std::error_code error;
  std::size_t removed = 0;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    // .NAME.PID.tmp: the PID is the part between the last two dots.
    if (name.size() < 6 || name[0] != '.' || name.compare(name.size() - 4, 4, ".tmp") != 0) continue;
    const std::size_t dot = name.rfind('.', name.size() - 5);
    if (dot == std::string::npos || dot == 0) continue;
    const std::string pid_text = name.substr(dot + 1, name.size() - 4 - dot - 1);
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    if (std::filesystem::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

void write_text_file_atomically(const std::filesystem::path& destination, const std::string& text) {
  AtomicFile file(destination);
  {
    std::ofstream out(file.temporary_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + destination.string() + " (folder missing or not writable?)");
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + destination.string() + " (disk full?)");
  }
  file.commit();
}

}  // namespace fluidbed
