#include "fluidbed/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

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

void AtomicFile::commit() {
  std::error_code error;
  std::filesystem::rename(temporary_, destination_, error);
  if (error) {
    throw std::runtime_error("cannot move " + temporary_.string() + " to " + destination_.string() +
                             ": " + error.message());
  }
  committed_ = true;
}

void write_text_file_atomically(const std::filesystem::path& destination, const std::string& text) {
  AtomicFile file(destination);
  {
    std::ofstream out(file.temporary_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + file.temporary_path().string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed (disk full?): " + file.temporary_path().string());
  }
  file.commit();
}

}  // namespace fluidbed
