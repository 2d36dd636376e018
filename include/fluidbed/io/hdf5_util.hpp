#pragma once
// Thin RAII layer over the HDF5 C API: handles close themselves, every failure throws with the
// file and object named, and the library's own error printing is off (our message says it all).
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fluidbed::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) { reset(); id_ = o.id_; close_ = o.close_; o.id_ = H5I_INVALID_HID; }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  // Gives up ownership without closing (for closes whose result must be checked).
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

void silence_library_errors();

Handle create_file(const std::filesystem::path& path);
// A file built in memory and written to `path` in one piece by close_file. Every disk error
// (full disk, quota, I/O) then surfaces in our own write, with the file named; HDF5 itself
// cannot be left holding a half-closed file, which its library shutdown does not survive.
Handle create_file_in_memory(const std::filesystem::path& path);
// destination: the name the messages give (the file the temporary `path` will become).
void close_file(Handle& file, const std::filesystem::path& path, const std::filesystem::path& destination);
Handle open_file_read_only(const std::filesystem::path& path);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name, const std::string& file_for_errors);
bool has_link(hid_t parent, const std::string& name);

// Datasets of doubles or int64 with the given dims (row-major).
void write_doubles(hid_t parent, const std::string& name, const double* data, const std::vector<hsize_t>& dims);
void write_int64s(hid_t parent, const std::string& name, const std::int64_t* data, const std::vector<hsize_t>& dims);
std::vector<hsize_t> dataset_dims(hid_t parent, const std::string& name, const std::string& file_for_errors);
std::vector<double> read_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& expected_dims,
                                 const std::string& file_for_errors);
// Text of any length as a one-dimensional byte dataset (attributes are limited to 64 KiB).
void write_text(hid_t parent, const std::string& name, const std::string& text);
std::string read_text(hid_t parent, const std::string& name, const std::string& file_for_errors);
std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name,
                                      const std::vector<hsize_t>& expected_dims, const std::string& file_for_errors);

void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
double read_double_attribute(hid_t object, const std::string& name, const std::string& file_for_errors);
std::int64_t read_int64_attribute(hid_t object, const std::string& name, const std::string& file_for_errors);
std::string read_string_attribute(hid_t object, const std::string& name, const std::string& file_for_errors);

}  // namespace fluidbed::h5
