// mpsquake/sim/result_folder.hpp: a result directory held by one run
// (sim/result_folder.cpp, docs/result-files.md "One run per directory").
//
// A result directory is a unit: the files of one run, complete or clearly
// marked otherwise. result_folder::acquire, called before any work and
// before any result file is opened,
//   * creates the directory (and its parents) if needed;
//   * takes an exclusive lock on DIR/.mpsquake.lock (flock(2), held for the
//     object's lifetime, released by the kernel if the process dies). It is
//     mpsquake's own lock, independent of HDF5's file locking, so it also
//     holds with HDF5_USE_FILE_LOCKING=FALSE. A second run into a directory
//     in use is refused before it opens or truncates anything;
//   * refuses a directory that holds the files of another run (complete or
//     not: result.h5, result.h5.part, receivers.csv, plots, ...) unless
//     `overwrite` is given; then it removes them all, so the new run never
//     opens an old file and leaves none of the old run's files behind.
// Files that are not mpsquake's are left alone in both cases.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mpsquake {

class result_folder {
 public:
  /// Takes `dir` for one run (see above). Throws std::runtime_error naming
  /// the directory and the cause: empty path, not a directory, cannot be
  /// created or written, in use by another run (its pid), or holding
  /// another run's files (without `overwrite`).
  static std::shared_ptr<result_folder> acquire(const std::filesystem::path& dir, bool overwrite);

  ~result_folder();  ///< removes the lock file and releases the lock
  result_folder(const result_folder&) = delete;
  result_folder& operator=(const result_folder&) = delete;

  const std::filesystem::path& path() const noexcept { return dir_; }

  /// The name of the lock file in every result directory.
  static constexpr const char* lock_name = ".mpsquake.lock";
  /// Whether `name` (a file name, no directory) is one of the files a run
  /// writes: receivers.csv, result.h5, result.xmf, their `.part` names while
  /// a run is going, result.xmf.tmp, receivers.png, collapse_*.png,
  /// snapshot_*.png.
  static bool is_run_file(const std::string& name);
  /// The run files in `dir` (names, sorted); empty when there is none.
  static std::vector<std::string> run_files(const std::filesystem::path& dir);

 private:
  result_folder(std::filesystem::path dir, int fd) : dir_(std::move(dir)), fd_(fd) {}
  std::filesystem::path dir_;
  int fd_ = -1;
};

}  // namespace mpsquake
