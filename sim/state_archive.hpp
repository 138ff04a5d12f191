// sim/state_archive.hpp: the byte stream of a saved state (simulation::save,
// simulation::restore; sim/simulation_state.cpp, docs/result-files.md
// "Saved states"). Internal to the simulation layer.
//
// One archive either writes or reads; every item is passed by reference to
// the same function in both directions (`io(a, x)`), so the order of the
// writer and the reader cannot drift apart. Vectors are a 64-bit count and
// their bytes; strings the same; a section is a name written by the writer
// and checked by the reader. A read past the end or a wrong section name
// throws std::runtime_error naming the file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "mpsquake/model.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"

namespace mpsquake::detail {

class state_archive {
 public:
  /// A writer.
  state_archive() = default;
  /// A reader of `bytes` (the payload of `file`, named in messages).
  state_archive(std::string bytes, std::string file)
      : buf_(std::move(bytes)), file_(std::move(file)), reading_(true) {}

  bool reading() const noexcept { return reading_; }
  const std::string& bytes() const noexcept { return buf_; }
  const std::string& file() const noexcept { return file_; }
  bool at_end() const noexcept { return pos_ == buf_.size(); }
  /// Bytes written or read so far.
  std::size_t position() const noexcept { return reading_ ? pos_ : buf_.size(); }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file_ + ": not a usable mpsquake saved state: " + what);
  }

  template <class T>
  void pod(T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&x, sizeof(T));
  }
  void flag(bool& b) {
    std::uint8_t v = b ? 1 : 0;
    pod(v);
    if (reading_) {
      if (v > 1) fail("a flag reads " + std::to_string(int(v)));
      b = v == 1;
    }
  }
  void size(std::size_t& n) {
    std::uint64_t v = n;
    pod(v);
    n = std::size_t(v);
  }
  template <class V>
  void vec(V& v) {
    using T = typename V::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t n = v.size();
    pod(n);
    if (reading_) {
      if (n > (buf_.size() - pos_) / (sizeof(T) ? sizeof(T) : 1))
        fail("truncated or corrupt: an array of " + std::to_string(n) + " entries at byte " +
             std::to_string(pos_) + " runs past the end");
      v.resize(std::size_t(n));
    }
    if (n) raw(v.data(), std::size_t(n) * sizeof(T));
  }
  void str(std::string& s) {
    std::uint64_t n = s.size();
    pod(n);
    if (reading_) {
      if (n > buf_.size() - pos_)
        fail("truncated or corrupt: a text of " + std::to_string(n) + " bytes runs past the end");
      s.resize(std::size_t(n));
    }
    if (n) raw(s.data(), std::size_t(n));
  }
  void strs(std::vector<std::string>& v) {
    std::size_t n = v.size();
    size(n);
    if (reading_) {
      if (n > buf_.size() - pos_) fail("truncated or corrupt: a list of texts runs past the end");
      v.resize(n);
    }
    for (std::string& s : v) str(s);
  }
  /// The writer writes `name`; the reader expects it there.
  void section(const char* name) {
    std::string s = name;
    str(s);
    if (reading_ && s != name) fail("expected the section \"" + std::string(name) + "\" at byte " +
                                    std::to_string(pos_) + ", found \"" + s.substr(0, 40) + "\"");
  }
  /// The reader checks that a value rebuilt from the scene equals the one
  /// saved (the writer writes it).
  template <class T>
  void same(const T& rebuilt, const char* what) {
    T v = rebuilt;
    pod(v);
    if (reading_ && std::memcmp(&v, &rebuilt, sizeof(T)) != 0)
      fail(std::string(what) + " of the saved run differs from the scene rebuilt here");
  }

 private:
  void raw(void* p, std::size_t n) {
    if (!reading_) {
      buf_.append(static_cast<const char*>(p), n);
      return;
    }
    if (n > buf_.size() - pos_)
      fail("truncated or corrupt: " + std::to_string(n) + " bytes wanted at byte " +
           std::to_string(pos_) + " of " + std::to_string(buf_.size()));
    std::memcpy(p, buf_.data() + pos_, n);
    pos_ += n;
  }
  std::string buf_;
  std::string file_;
  std::size_t pos_ = 0;
  bool reading_ = false;
};

/// Every field of a scene (its motions as motion_record; a motion without
/// one makes the writer throw std::invalid_argument).
void io_scene(state_archive& a, scene& sc);
/// Every array and constant of a model.
template <class Real>
void io_model(state_archive& a, model<Real>& m);
/// The figures of a run so far (receivers, stage report, counts).
void io_result(state_archive& a, run_result& r);

/// The file: header (magic, version, payload size, checksum) + payload,
/// written to a temporary file beside `file` and renamed over it.
void write_state_file(const std::filesystem::path& file, const std::string& payload);
/// The payload of `file`, after checking its header and checksum.
std::string read_state_file(const std::filesystem::path& file);

}  // namespace mpsquake::detail
