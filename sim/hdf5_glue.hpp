// sim/hdf5_glue.hpp: the HDF5 glue of the result writer (sim/output.cpp),
// private to sim/: an owning handle, checked calls that throw with the file
// and what failed (and HDF5's own reason), dataspaces and string types.
#pragma once
#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mpsquake::h5glue {

namespace fs = std::filesystem;

// Silences HDF5's automatic error-stack printing for the lifetime of the
// object and restores whatever was installed before (the process may use
// HDF5 elsewhere).
class hdf5_quiet {
 public:
  hdf5_quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~hdf5_quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  hdf5_quiet(const hdf5_quiet&) = delete;
  hdf5_quiet& operator=(const hdf5_quiet&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost description on HDF5's error stack (the most specific one,
// e.g. "unable to open file: name = '...', errno = 21, error message = 'Is a
// directory', ..."), then clears the stack.
inline std::string hdf5_reason() {
  std::string innermost;
  auto walk = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    if (e->desc != nullptr && e->desc[0] != '\0') *static_cast<std::string*>(out) = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &innermost);
  H5Eclear2(H5E_DEFAULT);
  return innermost;
}

// The system's error text in an HDF5 description ("..., errno = 28, error
// message = 'No space left on device', ..."); empty if it has none.
inline std::string system_cause(const std::string& reason) {
  const std::string key = "error message = '";
  const std::size_t a = reason.find(key);
  if (a == std::string::npos) return {};
  const std::size_t b = reason.find('\'', a + key.size());
  return b == std::string::npos ? std::string() : reason.substr(a + key.size(), b - a - key.size());
}

// Throws "FILE: WHAT: CAUSE", CAUSE the system's error text when HDF5's
// innermost error has one (the usual case for I/O: "No space left on
// device"), else "(HDF5: its description)".
[[noreturn]] inline void fail_h5(const fs::path& file, const std::string& what) {
  const std::string reason = hdf5_reason();
  const std::string cause = system_cause(reason);
  if (!cause.empty()) throw std::runtime_error(file.string() + ": " + what + ": " + cause);
  throw std::runtime_error(file.string() + ": " + what +
                           (reason.empty() ? std::string() : " (HDF5: " + reason + ")"));
}

// An HDF5 identifier with its close function.
class h5_id {
 public:
  using closer = herr_t (*)(hid_t);
  h5_id() = default;
  h5_id(hid_t id, closer c) noexcept : id_(id), close_(c) {}
  h5_id(h5_id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  h5_id& operator=(h5_id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  ~h5_id() { reset(); }
  hid_t get() const noexcept { return id_; }
  explicit operator bool() const noexcept { return id_ >= 0; }
  /// Closes; returns the close status (negative on failure).
  herr_t reset() noexcept {
    herr_t st = 0;
    if (id_ >= 0) st = close_(id_);
    id_ = H5I_INVALID_HID;
    return st;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  closer close_ = nullptr;
};

inline h5_id checked(hid_t id, h5_id::closer c, const fs::path& file, const std::string& what) {
  if (id < 0) fail_h5(file, what);
  return h5_id(id, c);
}

inline void checked(herr_t st, const fs::path& file, const std::string& what) {
  if (st < 0) fail_h5(file, what);
}

using dims = std::vector<hsize_t>;

inline h5_id make_space(const dims& cur, const dims& max, const fs::path& file) {
  return checked(H5Screate_simple(int(cur.size()), cur.data(), max.empty() ? nullptr : max.data()),
                 H5Sclose, file, "cannot create a dataspace");
}

// A variable-length UTF-8 string type (h5py reads it back as str).
inline h5_id vlen_string_type(const fs::path& file) {
  h5_id t = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "cannot create a string type");
  checked(H5Tset_size(t.get(), H5T_VARIABLE), file, "cannot create a string type");
  checked(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "cannot create a string type");
  return t;
}

}  // namespace mpsquake::h5glue
