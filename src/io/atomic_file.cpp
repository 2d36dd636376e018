#include "fluidbed/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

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
    throw std::runtime_error("cannot write " + temporary_.string() + " to disk (disk full?)");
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

void write_text_file_atomically(const std::filesystem::path& destination, const std::string& text) {
  AtomicFile file(destination);
  {
    std::ofstream out(file.temporary_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + file.temporary_path().string());
    out << text;
    out.close();
    if (!out) throw std::runtime_error("write failed (disk full?): " + file.temporary_path().string());
  }
  file.commit();
}

}  // namespace fluidbed
