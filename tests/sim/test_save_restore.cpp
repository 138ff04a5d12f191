// tests/sim/test_save_restore.cpp: saved states (issue 13, item 3). A run of
// N steps straight and one of k steps, saved, destroyed, restored and
// stepped N - k more agree bitwise: every array of the state (the leading
// part of the saved file, which holds all of them: docs/result-files.md
// "Saved states"), the particle views, the receivers and the stage report.
// Also: saves before the first step and after the static stage, a run
// saved after a stop goes on, and a file that is not a saved state, or is
// truncated or corrupt, is refused with a message naming it; a scene built
// in code round-trips (its motions by their motion_record).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

namespace {

fs::path case_file(const char* name) { return fs::path(MPSQUAKE_SOURCE_DIR) / "cases" / name; }

scene wave_slope_small(bool single = false) {
  std::vector<std::string> o{"lattice.D=8", "run.duration_s=0.6"};
  if (single) o.push_back("lattice.precision=\"float\"");
  return load_scene(case_file("wave-slope.toml"), o);
}
// failure, gravity (static stage), walls, a shaking table; the weaker soil
// breaks in stage 1, collapses in stage 2 and re-sorts as it runs out
scene centrifuge_small() {
  return load_scene(case_file("centrifuge-collapse.toml"),
                    std::vector<std::string>{"lattice.D=2", "run.duration_s=21",
                                             "materials.0.cohesion_kPa=50"});
}

fs::path temp_dir(const char* name) {
  const fs::path d =
      fs::temp_directory_path() / ("mpsquake-save-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const fs::path& f, const std::string& s) {
  std::ofstream(f, std::ios::binary | std::ios::trunc).write(s.data(), std::streamsize(s.size()));
}

// The state proper of a saved file: its payload (after the 32-byte header)
// without the wall-clock figures at its end (their length in the last 8 bytes).
std::string state_part(const fs::path& f) {
  const std::string s = read_bytes(f);
  REQUIRE(s.size() > 40);
  std::uint64_t wall = 0;
  std::memcpy(&wall, s.data() + s.size() - 8, 8);
  REQUIRE(wall + 8 + 32 <= s.size());
  return s.substr(32, s.size() - 32 - 8 - std::size_t(wall));
}

template <class T>
bool same_array(const T* a, const T* b, std::size_t n) {
  return (a == nullptr) == (b == nullptr) && (n == 0 || !a || std::memcmp(a, b, n * sizeof(T)) == 0);
}
bool same_particles(const particle_state_view& a, const particle_state_view& b) {
  return a.n == b.n && a.single == b.single && same_array(a.id, b.id, a.n) &&
         same_array(a.material, b.material, a.n) && same_array(a.x0, b.x0, a.n) &&
         same_array(a.y0, b.y0, a.n) && same_array(a.ux, b.ux, a.n) && same_array(a.uy, b.uy, a.n) &&
         same_array(a.theta, b.theta, a.n) && same_array(a.vx, b.vx, a.n) &&
         same_array(a.vy, b.vy, a.n) && same_array(a.ux_f, b.ux_f, a.n) &&
         same_array(a.uy_f, b.uy_f, a.n) && same_array(a.theta_f, b.theta_f, a.n) &&
         same_array(a.vx_f, b.vx_f, a.n) && same_array(a.vy_f, b.vy_f, a.n);
}
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_receivers(const receiver_history& a, const receiver_history& b) {
  return a.names == b.names && same_bits(a.t, b.t) && same_bits(a.acc, b.acc) &&
         same_bits(a.vel, b.vel) && same_bits(a.disp, b.disp);
}
bool same_stages(const collapse_report& a, const collapse_report& b) {
  return a.stage == b.stage && same_bits(a.amplitude, b.amplitude) && same_bits(a.t_end, b.t_end) &&
         same_bits(a.slope_top_ux, b.slope_top_ux) && same_bits(a.slope_top_uy, b.slope_top_uy) &&
         a.broken == b.broken && a.slipping == b.slipping && a.contacts == b.contacts &&
         a.snapshot == b.snapshot && a.collapse_stage == b.collapse_stage;
}

simulation_options two_threads() {
  simulation_options o;
  o.threads = 2;
  return o;
}

// Where the split run saves: before its first step, or after step(k)
// (k = 0: the static stage only).
struct save_point {
  bool before_first = false;
  std::size_t k = 0;
};

// N steps straight against save at `at`, restore, N - k more; then both to
// the end of the run.
void check_continues(const scene& sc, save_point at, std::size_t N, const fs::path& dir,
                     bool to_end = true) {
  INFO(sc.name << " (" << sc.precision << "), saved at " << (at.before_first ? "the start" : "step")
               << " " << at.k << ", compared at step " << N);
  const fs::path ref_file = dir / "ref.state", mid_file = dir / "mid.state",
                 end_file = dir / "end.state";
  simulation ref(sc, two_threads());
  ref.step(N);
  ref.save(ref_file);

  std::optional<simulation> first(std::in_place, sc, two_threads());
  if (!at.before_first) first->step(at.k);
  first->save(mid_file);
  const std::size_t k = at.before_first ? 0 : at.k;
  first.reset();  // gone: the restore needs the file alone
  simulation again = simulation::restore(mid_file, two_threads());
  CHECK(again.steps() == k);
  CHECK(again.dt() == ref.dt());
  again.step(N - k);
  again.save(end_file);
  CHECK(again.steps() == ref.steps());
  {
    const std::string a = state_part(end_file), b = state_part(ref_file);
    std::size_t first_diff = 0;
    while (first_diff < a.size() && first_diff < b.size() && a[first_diff] == b[first_diff]) ++first_diff;
    INFO("the states differ from byte " << first_diff << " of " << a.size() << " and " << b.size());
    CHECK(first_diff == a.size());
    CHECK(a.size() == b.size());
  }
  CHECK(same_particles(again.particles(), ref.particles()));
  CHECK(same_receivers(again.receivers(), ref.receivers()));
  CHECK(same_stages(again.stages(), ref.stages()));

  if (!to_end) return;
  // and on to the end
  while (ref.step(100000)) {
  }
  while (again.step(100000)) {
  }
  CHECK(ref.completed());
  CHECK(again.completed());
  CHECK(same_particles(again.particles(), ref.particles()));
  CHECK(same_receivers(again.receivers(), ref.receivers()));
  CHECK(same_stages(again.stages(), ref.stages()));
  CHECK(again.result().broken == ref.result().broken);
  CHECK(again.result().contacts_formed == ref.result().contacts_formed);
  CHECK(again.result().broken_midpoints.size() == ref.result().broken_midpoints.size());
}

}  // namespace

TEST_CASE("save/restore: the wave-slope scene goes on bitwise", "[save]") {
  const fs::path dir = temp_dir("wave");
  const scene sc = wave_slope_small();
  const std::size_t total = simulation(sc).total_steps();
  REQUIRE(total > 20);
  check_continues(sc, {true, 0}, total / 2, dir);
  check_continues(sc, {false, total / 3}, 2 * total / 3, dir);
  fs::remove_all(dir);
}

TEST_CASE("save/restore: filtered receivers of a radius go on bitwise", "[save][filter]") {
  const fs::path dir = temp_dir("filter");
  const scene sc = load_scene(case_file("wave-slope.toml"),
                              std::vector<std::string>{"lattice.D=8", "run.duration_s=0.6",
                                                       "output.receiver_filter=\"lowpass\"",
                                                       "receivers.0.radius_m=12"});
  REQUIRE(sc.filter == receiver_filter::lowpass);
  const std::size_t total = simulation(sc).total_steps();
  // saved while the filter holds samples not yet given out
  check_continues(sc, {false, total / 3 + 5}, 2 * total / 3, dir);
  fs::remove_all(dir);
}

TEST_CASE("save/restore: rayleigh.form = bond goes on bitwise", "[save][bond]") {
  const fs::path dir = temp_dir("bond");
  const scene sc = load_scene(case_file("wave-slope.toml"),
                              std::vector<std::string>{"lattice.D=8", "run.duration_s=0.6",
                                                       "rayleigh.form=\"bond\""});
  REQUIRE(sc.damping_form == rayleigh_form::bond);
  const std::size_t total = simulation(sc).total_steps();
  check_continues(sc, {false, total / 3}, 2 * total / 3, dir);
  fs::remove_all(dir);
}

// The option is in the saved scene; the factors are recomputed from it when
// the restored simulation builds its body (format version 4).
TEST_CASE("save/restore: lattice.surface_correction = moment goes on bitwise", "[save][surface]") {
  const fs::path dir = temp_dir("surface");
  const scene sc = load_scene(case_file("wave-slope.toml"),
                              std::vector<std::string>{"lattice.D=8", "run.duration_s=0.6",
                                                       "lattice.surface_correction=\"moment\""});
  REQUIRE(sc.lattice.surface == surface_correction::moment);
  const std::size_t total = simulation(sc).total_steps();
  check_continues(sc, {false, total / 3}, 2 * total / 3, dir);
  fs::remove_all(dir);
}

TEST_CASE("save/restore: in float precision", "[save]") {
  const fs::path dir = temp_dir("float");
  const scene sc = wave_slope_small(true);
  REQUIRE(sc.precision == "float");
  const std::size_t total = simulation(sc).total_steps();
  check_continues(sc, {false, 7}, total / 2, dir);
  fs::remove_all(dir);
}

TEST_CASE("save/restore: the centrifuge scene (static stage, breakage, contacts, re-sorts)", "[save]") {
  const fs::path dir = temp_dir("centrifuge");
  const scene sc = centrifuge_small();
  simulation probe(sc);
  const std::size_t total = probe.total_steps();
  const std::vector<std::int32_t> built(probe.particles().id, probe.particles().id + probe.particles().n);
  // the scene exercises what it should: bonds break and contacts form in
  // stage 1; the particles are re-sorted later (first seen at step `resorted`)
  std::size_t resorted = 0;
  while (!resorted && probe.step(50)) {
    const particle_state_view v = probe.particles();
    if (!std::equal(built.begin(), built.end(), v.id)) resorted = probe.steps();
  }
  const collapse_report& rep = probe.stages();
  REQUIRE(rep.broken.size() >= 1);
  REQUIRE(rep.broken.front() > 0);
  REQUIRE(std::any_of(rep.contacts.begin(), rep.contacts.end(), [](auto c) { return c > 0; }));
  REQUIRE(resorted > 2000);
  REQUIRE(resorted + 2000 < total);

  SECTION("saved before the first step") { check_continues(sc, {true, 0}, 1000, dir, false); }
  SECTION("saved after the static stage") { check_continues(sc, {false, 0}, 1000, dir, false); }
  SECTION("saved after bonds broke, on across a re-sort and a stage end") {
    check_continues(sc, {false, resorted - 1000}, resorted + 1000, dir);
  }
  SECTION("saved after a re-sort") {
    check_continues(sc, {false, resorted + 1}, resorted + 1500, dir, false);
  }
  fs::remove_all(dir);
}

TEST_CASE("save/restore: a run saved after a stop goes on; output after a restore", "[save]") {
  const fs::path dir = temp_dir("stop");
  const scene sc = wave_slope_small();
  simulation ref(sc);
  ref.step(60);
  simulation s(sc);
  s.step(25);
  s.request_stop();
  CHECK_FALSE(s.step(10));
  CHECK(s.over());
  s.save(dir / "stopped.state");
  simulation r = simulation::restore(dir / "stopped.state");
  CHECK_FALSE(r.over());
  CHECK(r.steps() == 25);
  r.attach_output(dir / "out");
  CHECK(r.step(35));
  CHECK_THROWS_AS(r.attach_output(dir / "out2"), std::logic_error);
  CHECK(!fs::exists(dir / "out2"));  // refused before the directory is taken
  CHECK(same_particles(r.particles(), ref.particles()));
  CHECK(same_receivers(r.receivers(), ref.receivers()));
  // a finished run stays over
  while (r.step(100000)) {
  }
  r.finish();
  CHECK(fs::exists(dir / "out" / "result.h5"));  // completed: the final names
  CHECK(fs::exists(dir / "out" / "receivers.csv"));
  CHECK(!fs::exists(dir / "out" / "result.h5.part"));
  r.save(dir / "done.state");
  CHECK(simulation::restore(dir / "done.state").over());
  // a static stage stopped part way holds no state to go on from
  std::atomic<bool> flag{true};
  simulation_options so;
  so.stop = &flag;
  simulation g(centrifuge_small(), so);
  CHECK_FALSE(g.step(1));
  CHECK_THROWS_AS(g.save(dir / "g.state"), std::logic_error);
  fs::remove_all(dir);
}

TEST_CASE("save/restore: bad files are refused with their name", "[save]") {
  const fs::path dir = temp_dir("bad");
  const fs::path good = dir / "good.state";
  simulation s(wave_slope_small());
  s.step(5);
  s.save(good);
  s.save(good);  // over an existing one
  for (const auto& e : fs::directory_iterator(dir))  // no temporary left beside it
    CHECK(e.path().filename() == "good.state");
  const std::string bytes = read_bytes(good);

  auto refused = [&](const fs::path& f, const std::string& says) {
    INFO(f.string() << ": expected a message with \"" << says << "\"");
    try {
      (void)simulation::restore(f);
      FAIL("restored");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      INFO(msg);
      CHECK(msg.find(f.string()) != std::string::npos);
      CHECK(msg.find(says) != std::string::npos);
    }
  };
  refused(dir / "missing.state", "cannot open");
  write_bytes(dir / "text.state", "name = \"wave-slope\"\n[lattice]\nD = 8\n");
  refused(dir / "text.state", "no MPSQSAVE header");
  write_bytes(dir / "empty.state", "");
  refused(dir / "empty.state", "no MPSQSAVE header");
  write_bytes(dir / "head.state", bytes.substr(0, 20));
  refused(dir / "head.state", "truncated");
  write_bytes(dir / "half.state", bytes.substr(0, bytes.size() / 2));
  refused(dir / "half.state", "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  write_bytes(dir / "flipped.state", flipped);
  refused(dir / "flipped.state", "checksum");
  std::string longer = bytes + "x";
  write_bytes(dir / "longer.state", longer);
  refused(dir / "longer.state", "corrupt");
  std::string v9 = bytes;
  v9[8] = 9;
  write_bytes(dir / "v9.state", v9);
  refused(dir / "v9.state", "format version 9");
  // the good one still restores
  CHECK(simulation::restore(good).steps() == 5);
  fs::remove_all(dir);
}

namespace {
struct own_motion final : motion {
  double acceleration(double) const override { return 0; }
  double velocity(double) const override { return 0; }
  double displacement(double) const override { return 0; }
  double duration() const override { return 0; }
  std::string describe() const override { return "own"; }
};
}  // namespace

TEST_CASE("save/restore: a scene built in code round-trips", "[save]") {
  const fs::path dir = temp_dir("code");
  scene sc = wave_slope_small();
  sc.path.clear();
  sc.text.clear();
  sc.overrides.clear();
  sc.name = "built in code";
  sc.input_x = make_ricker(0.5, 3.0, 0.4);
  sc.input_y = make_stepped_sine(2.0, {{1.0, 4}, {0.0, 1}, {2.0, 4}}, 1.0, 0.1);
  sc.receivers.push_back({"extra", 300, 261});
  check_continues(sc, {false, 33}, 200, dir, false);
  simulation r = simulation::restore(dir / "mid.state");
  const scene& back = r.scene_spec();
  CHECK(back.name == sc.name);
  CHECK(back.text.empty());
  CHECK(back.receivers.size() == sc.receivers.size());
  CHECK(back.lattice.materials.size() == sc.lattice.materials.size());
  CHECK(back.lattice.regions.size() == sc.lattice.regions.size());
  CHECK(back.input_x->describe() == sc.input_x->describe());
  CHECK(back.input_y->describe() == sc.input_y->describe());
  for (double t : {0.0, 0.37, 1.234, 5.0}) {
    CHECK(back.input_x->velocity(t) == sc.input_x->velocity(t));
    CHECK(back.input_y->acceleration(t) == sc.input_y->acceleration(t));
  }
  // a motion of the caller's own class has no record: not savable
  sc.input_y = std::make_shared<own_motion>();
  simulation own(sc);
  CHECK_THROWS_AS(own.save(dir / "own.state"), std::invalid_argument);
  CHECK_FALSE(fs::exists(dir / "own.state"));
  fs::remove_all(dir);
}
