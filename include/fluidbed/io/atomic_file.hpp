#pragma once
// Writes a file under a temporary name beside its destination and renames it into place only
// when complete, so a reader (or a run killed mid-write) never sees a half-written file.
#include <filesystem>
#include <string>

namespace fluidbed {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path destination);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temporary_path() const { return temporary_; }
  const std::filesystem::path& destination() const { return destination_; }
  void commit();  // rename into place; throws std::runtime_error naming the file on failure

 private:
  std::filesystem::path destination_, temporary_;
  bool committed_ = false;
};

// Removes the temporaries (".NAME.PID.tmp") that killed writers left in a folder: those of
// processes that no longer run. Returns how many it removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& folder);

// Whole text files (config copies, CSV tables), written atomically.
void write_text_file_atomically(const std::filesystem::path& destination, const std::string& text);

}  // namespace fluidbed
