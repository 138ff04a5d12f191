// sim/result_folder.cpp: one run per result directory (see
// mpsquake/sim/result_folder.hpp, docs/result-files.md).
#include "mpsquake/sim/result_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <system_error>

namespace mpsquake {

namespace {

namespace fs = std::filesystem;

std::string errno_text(int e) { return std::error_code(e, std::generic_category()).message(); }

[[noreturn]] void refuse(const fs::path& dir, const std::string& why) {
  throw std::runtime_error("--out " + dir.string() + ": " + why);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
bool starts_with(const std::string& s, const std::string& head) { return s.rfind(head, 0) == 0; }

// What the lock file says about the run holding it ("pid 123, started ...").
std::string holder_of(int fd) {
  char buf[256] = {};
  const ssize_t got = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = got > 0 ? std::string(buf, std::size_t(got)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? std::string("a process that has not written its pid yet") : s;
}

// Opens and locks DIR/.mpsquake.lock; retries when the file it locked was
// unlinked (by the run that held it, on its way out) in between.
int lock_dir(const fs::path& dir) {
  const fs::path lp = dir / result_folder::lock_name;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lp.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      refuse(dir, "cannot create the lock file " + lp.filename().string() + " (is the directory writable?): " +
                      errno_text(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string who = holder_of(fd);
      ::close(fd);
      if (e == EWOULDBLOCK)
        refuse(dir, "in use by another mpsquake run (" + who +
                        "); wait for it to end or give another --out");
      refuse(dir, "cannot lock " + lp.filename().string() + ": " + errno_text(e));
    }
    struct stat held{}, now{};
    if (::fstat(fd, &held) == 0 && ::stat(lp.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev)
      return fd;
    ::close(fd);  // the file was replaced while we locked it: take the new one
  }
  refuse(dir, "cannot lock " + lp.filename().string() + " (it keeps being replaced)");
}

void write_holder(int fd) {
  char when[32] = "?";
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (gmtime_r(&now, &tm) != nullptr) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  char host[128] = "?";
  ::gethostname(host, sizeof host - 1);
  const std::string s = "pid " + std::to_string(::getpid()) + " on " + host + ", started " + when + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, s.data(), s.size(), 0) != ssize_t(s.size())) {
    // the lock is held all the same; a second run just cannot say who holds it
  }
}

void remove_run_files(const fs::path& dir, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    std::error_code ec;
    fs::remove(dir / n, ec);
    if (ec) refuse(dir, "--overwrite: cannot remove " + n + " of the earlier run: " + ec.message());
  }
}

}  // namespace

bool result_folder::is_run_file(const std::string& n) {
  static const char* const fixed[] = {"receivers.csv",      "result.h5",          "result.xmf",
                                      "receivers.csv.part", "result.h5.part",     "result.xmf.part",
                                      "result.xmf.tmp",     "receivers.png",      "collapse_final.png",
                                      "biaxial.csv",        "biaxial.png",        "biaxial_band.png",
                                      "biaxial_band_peak.png"};
  for (const char* f : fixed)
    if (n == f) return true;
  return ends_with(n, ".png") && (starts_with(n, "collapse_stage_") || starts_with(n, "snapshot_"));
}

std::vector<std::string> result_folder::run_files(const fs::path& dir) {
  std::vector<std::string> r;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (is_run_file(n)) r.push_back(n);
  }
  if (ec) refuse(dir, "cannot list the directory: " + ec.message());
  std::sort(r.begin(), r.end());
  return r;
}

std::shared_ptr<result_folder> result_folder::acquire(const fs::path& dir, bool overwrite) {
  if (dir.empty()) throw std::runtime_error("--out is empty: give the result directory");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) refuse(dir, "exists and is not a directory");
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) refuse(dir, "cannot create the directory: " + ec.message());
  }
  const int fd = lock_dir(dir);
  std::shared_ptr<result_folder> f(new result_folder(dir, fd));
  const std::vector<std::string> old = run_files(dir);  // under the lock: no run is writing them
  if (!old.empty()) {
    if (!overwrite) {
      std::string list;
      for (std::size_t k = 0; k < old.size() && k < 6; ++k) list += (k ? ", " : "") + old[k];
      if (old.size() > 6) list += ", ...";
      const bool partial = std::any_of(old.begin(), old.end(), [](const std::string& n) {
        return ends_with(n, ".part") || ends_with(n, ".tmp");
      });
      refuse(dir, std::string("holds the results of ") +
                      (partial ? "an earlier run that did not finish" : "an earlier run") + " (" + list +
                      "); give another --out, or --overwrite to replace them");
    }
    remove_run_files(dir, old);
  }
  write_holder(fd);
  return f;
}

result_folder::~result_folder() {
  if (fd_ < 0) return;
  // unlinked while still locked: a run waiting for this lock file retries
  // on the new one (lock_dir's inode check)
  std::error_code ec;
  fs::remove(dir_ / lock_name, ec);
  ::close(fd_);
}

}  // namespace mpsquake
