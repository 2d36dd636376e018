#include "fluidbed/io/hdf5_util.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace fluidbed::h5 {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + ")";
}

void write_dataset(hid_t parent, const std::string& name, hid_t type, const void* data,
                   const std::vector<hsize_t>& dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (space.id() < 0) fail("HDF5: cannot create dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) fail("HDF5: cannot create dataset " + name);
  bool empty = false;
  for (hsize_t d : dims) empty |= d == 0;
  if (!empty && H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail("HDF5: cannot write dataset " + name + " (disk full?)");
  }
}

template <class T>
std::vector<T> read_dataset(hid_t parent, const std::string& name, hid_t type,
                            const std::vector<hsize_t>& expected, const std::string& file) {
  const auto dims = dataset_dims(parent, name, file);
  if (dims != expected) {
    fail(file + ": dataset " + name + " has shape " + dims_text(dims) + ", expected " + dims_text(expected));
  }
  std::size_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<T> out(count);
  if (count == 0) return out;
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.id() < 0 || H5Dread(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    fail(file + ": cannot read dataset " + name + " (truncated or corrupt file?)");
  }
  return out;
}

Handle open_attribute(hid_t object, const std::string& name, const std::string& file) {
  if (H5Aexists(object, name.c_str()) <= 0) fail(file + ": attribute " + name + " is missing");
  Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.id() < 0) fail(file + ": cannot open attribute " + name);
  return a;
}

void write_scalar_attribute(hid_t object, const std::string& name, hid_t type, const void* value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(object, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.id() < 0 || H5Awrite(a.id(), type, value) < 0) fail("HDF5: cannot write attribute " + name);
}

}  // namespace

void silence_library_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_file(const std::filesystem::path& path) {
  silence_library_errors();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (f.id() < 0) fail("cannot create HDF5 file " + path.string() + " (folder missing or not writable?)");
  return f;
}

Handle create_file_in_memory(const std::filesystem::path& path) {
  silence_library_errors();
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Grown 1 MiB at a time; no backing store: the disk is touched only by close_file.
  if (access.id() < 0 || H5Pset_fapl_core(access.id(), 1 << 20, 0) < 0) fail("HDF5: cannot set up an in-memory file");
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), H5Fclose);
  if (f.id() < 0) fail("HDF5: cannot create the in-memory file for " + path.string());
  return f;
}

void close_file(Handle& file, const std::filesystem::path& path, const std::filesystem::path& destination) {
  const hid_t id = file.release();
  if (id < 0) return;
  std::vector<char> image;
  bool ok = H5Fflush(id, H5F_SCOPE_LOCAL) >= 0;
  const ssize_t size = ok ? H5Fget_file_image(id, nullptr, 0) : -1;
  if (size > 0) {
    image.resize(static_cast<std::size_t>(size));
    ok = H5Fget_file_image(id, image.data(), image.size()) == size;
  } else {
    ok = false;
  }
  ok = H5Fclose(id) >= 0 && ok;
  if (!ok) fail("HDF5: cannot assemble " + destination.string());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    fail("cannot write " + destination.string() + ": " + std::strerror(errno) + " (folder missing or not writable?)");
  }
  std::size_t done = 0;
  int error = 0;
  while (done < image.size()) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) fail("cannot write " + destination.string() + ": " + std::strerror(error) + " (disk full?)");
}

Handle open_file_read_only(const std::filesystem::path& path) {
  silence_library_errors();
  if (!std::filesystem::exists(path)) fail(path.string() + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(path.string() + ": not an HDF5 file (or truncated)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.id() < 0) fail(path.string() + ": cannot open as HDF5 (truncated or corrupt?)");
  return f;
}

Handle create_group(hid_t parent, const std::string& name) {
  Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.id() < 0) fail("HDF5: cannot create group " + name);
  return g;
}

bool has_link(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

Handle open_group(hid_t parent, const std::string& name, const std::string& file) {
  if (!has_link(parent, name)) fail(file + ": group /" + name + " is missing (not a fluidbed snapshot?)");
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (g.id() < 0) fail(file + ": cannot open group " + name);
  return g;
}

void write_doubles(hid_t parent, const std::string& name, const double* data, const std::vector<hsize_t>& dims) {
  write_dataset(parent, name, H5T_NATIVE_DOUBLE, data, dims);
}

void write_int64s(hid_t parent, const std::string& name, const std::int64_t* data, const std::vector<hsize_t>& dims) {
  write_dataset(parent, name, H5T_NATIVE_INT64, data, dims);
}

std::vector<hsize_t> dataset_dims(hid_t parent, const std::string& name, const std::string& file) {
  if (!has_link(parent, name)) fail(file + ": dataset " + name + " is missing");
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) fail(file + ": cannot open dataset " + name);
  Handle space(H5Dget_space(set.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail(file + ": cannot read the shape of dataset " + name);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

std::vector<double> read_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& expected,
                                 const std::string& file) {
  return read_dataset<double>(parent, name, H5T_NATIVE_DOUBLE, expected, file);
}

std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name, const std::vector<hsize_t>& expected,
                                      const std::string& file) {
  return read_dataset<std::int64_t>(parent, name, H5T_NATIVE_INT64, expected, file);
}

void write_text(hid_t parent, const std::string& name, const std::string& text) {
  write_dataset(parent, name, H5T_NATIVE_UCHAR, text.data(), {static_cast<hsize_t>(text.size())});
}

std::string read_text(hid_t parent, const std::string& name, const std::string& file) {
  const auto dims = dataset_dims(parent, name, file);
  if (dims.size() != 1) fail(file + ": dataset " + name + " must be one-dimensional text");
  const auto bytes = read_dataset<unsigned char>(parent, name, H5T_NATIVE_UCHAR, dims, file);
  return std::string(bytes.begin(), bytes.end());
}

void write_attribute(hid_t object, const std::string& name, double value) {
  write_scalar_attribute(object, name, H5T_NATIVE_DOUBLE, &value);
}

void write_attribute(hid_t object, const std::string& name, std::int64_t value) {
  write_scalar_attribute(object, name, H5T_NATIVE_INT64, &value);
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_scalar_attribute(object, name, type.id(), padded.data());
}

double read_double_attribute(hid_t object, const std::string& name, const std::string& file) {
  Handle a = open_attribute(object, name, file);
  double v = 0.0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail(file + ": cannot read attribute " + name);
  return v;
}

std::int64_t read_int64_attribute(hid_t object, const std::string& name, const std::string& file) {
  Handle a = open_attribute(object, name, file);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail(file + ": cannot read attribute " + name);
  return v;
}

std::string read_string_attribute(hid_t object, const std::string& name, const std::string& file) {
  Handle a = open_attribute(object, name, file);
  Handle type(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(type.id()) != H5T_STRING || H5Tis_variable_str(type.id()) > 0) {
    fail(file + ": attribute " + name + " is not a fixed-length string");
  }
  const std::size_t size = H5Tget_size(type.id());
  std::string v(size, '\0');
  if (H5Aread(a.id(), type.id(), v.data()) < 0) fail(file + ": cannot read attribute " + name);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

}  // namespace fluidbed::h5
