// The result files of a writer killed by SIGKILL at arbitrary points (a
// forked child writing samples and snapshots): readable without h5clear,
// under their .part names, everything reported before the kill there
// (docs/result-files.md, "Runs that stop part way").
#include <catch2/catch.hpp>

#include "output_checks.hpp"

namespace {

// The child: writes samples (a snapshot every `every` samples) until killed,
// reporting on `report` after each append returned (its flush completed):
// one byte 's' per sample, 'n' per snapshot.
[[noreturn]] void writer_child(const fs::path& dir, int report, std::size_t every) {
  try {
    const run_data rd;
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    for (std::size_t k = 0; k < 1000000; ++k) {
      add_sample_k(w, k, 3);
      if (::write(report, "s", 1) != 1) ::_exit(3);
      if (every > 0 && k % every == every - 1) {
        add_snapshot_k(w, k / every);
        if (::write(report, "n", 1) != 1) ::_exit(3);
      }
    }
  } catch (...) {
    ::_exit(2);
  }
  ::_exit(4);  // never killed
}

struct kill_result {
  std::size_t samples = 0, snapshots = 0;  // reported before the kill
};

// Forks a writer, reads its reports until `samples` samples were flushed,
// then SIGKILLs it at once. The child does not wait for the parent: by then
// it is a few appends further, at an arbitrary point of one.
kill_result run_and_kill(const fs::path& dir, std::size_t samples, std::size_t every) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    writer_child(dir, fds[1], every);
  }
  ::close(fds[1]);
  kill_result r;
  char c = 0;
  while (r.samples < samples && ::read(fds[0], &c, 1) == 1) {
    if (c == 's') ++r.samples;
    if (c == 'n') ++r.snapshots;
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(fds[0]);
  INFO("child exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  REQUIRE(r.samples == samples);
  return r;
}

// Everything reported before the kill is there and readable, and the files
// are consistent: every snapshot counted is complete, the XMF names only
// existing datasets, the CSV has only complete rows.
void check_killed(const fs::path& dir, const kill_result& r) {
  const run_data rd;
  CHECK(!fs::exists(dir / "result.h5"));  // never the final name before finish()
  h5_file f(dir / "result.h5.part");
  REQUIRE(f.id >= 0);  // opens as is: no h5clear needed
  CHECK(attr_double(f.id, "completed") == 0);
  const std::size_t n = check_receivers(f.id, r.samples);
  const double count = attr_double(f.id, "/snapshots", "count");
  REQUIRE(count >= double(r.snapshots));
  for (std::size_t k = 0; k < std::size_t(count); ++k) check_snapshot(f.id, k, rd);
  if (count > 0) {  // the XMF is rewritten after the flush that counted the snapshot
    const std::size_t grids = check_xmf(dir, f.id, "result.xmf.part", "result.h5.part").size();
    CHECK(grids >= r.snapshots);
    CHECK(double(grids) <= count);
    CHECK(double(grids) >= count - 1);
  }
  // the CSV row goes out before the HDF5 append: at most one row ahead
  const std::size_t rows = check_csv(dir, "receivers.csv.part");
  CHECK(rows >= n);
  CHECK(rows <= n + 1);
}

}  // namespace

TEST_CASE("a writer killed by SIGKILL leaves readable files", "[output][kill]") {
  // Kills land at arbitrary points of the next append: in the CSV write,
  // in the HDF5 appends, in a flush, in a snapshot, in the XMF rewrite.
  const std::size_t counts[] = {1, 5, 37, 120, 301};
  for (std::size_t i = 0; i < std::size(counts); ++i) {
    const fs::path dir = fresh_dir("killed-" + std::to_string(i));
    INFO("killed after " << counts[i] << " samples");
    const kill_result r = run_and_kill(dir, counts[i], 4);
    check_killed(dir, r);
    if (i + 1 == std::size(counts) && have_python_module("h5py")) {
      const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_h5py.py").string() +
                              " " + dir.string() + " " + std::to_string(r.samples) + " " +
                              std::to_string(r.snapshots) + " 300 --killed";
      CHECK(std::system(cmd.c_str()) == 0);
    }
  }
}

// Many kills, most of them inside an H5Fflush (the writer does little
// else): whether a kill in the middle of a flush can leave files that do not
// read back. Not run by default (about 30 s): `sim_output "[.stress]"`.
TEST_CASE("kill stress", "[.stress]") {
  const int rounds = 300;
  for (int i = 0; i < rounds; ++i) {
    const fs::path dir = fresh_dir("stress");
    const std::size_t samples = std::size_t(1 + (i * 7919) % 400);
    INFO("round " << i << ", killed after " << samples << " samples");
    const kill_result r = run_and_kill(dir, samples, std::size_t(2 + i % 5));
    check_killed(dir, r);
  }
}
