// tests/sim/test_simulation.cpp: the simulation object (issue 13): stepped
// in pieces it gives the bits of one run_scene; two simulations stepping at
// once on two threads give the bits each gives alone; the stop flag and
// request_stop end a run, also during the static stage under gravity; the
// particle views show the state.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

namespace {

fs::path case_file(const char* name) { return fs::path(MPSQUAKE_SOURCE_DIR) / "cases" / name; }

// a small elastic scene (viscous base, damping, 2E input) and a small one
// with failure, gravity, walls and a shaking table
scene wave_slope_small() {
  return load_scene(case_file("wave-slope.toml"), std::vector<std::string>{"lattice.D=8", "run.duration_s=0.6"});
}
scene centrifuge_small() {
  return load_scene(case_file("centrifuge-collapse.toml"),
                    std::vector<std::string>{"lattice.D=2", "run.duration_s=7.5"});
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_receivers(const receiver_history& a, const receiver_history& b) {
  return same_bits(a.t, b.t) && same_bits(a.acc, b.acc) && same_bits(a.vel, b.vel) &&
         same_bits(a.disp, b.disp);
}
bool same_stages(const collapse_report& a, const collapse_report& b) {
  return a.stage == b.stage && same_bits(a.slope_top_ux, b.slope_top_ux) &&
         same_bits(a.slope_top_uy, b.slope_top_uy) && a.broken == b.broken &&
         a.slipping == b.slipping && a.contacts == b.contacts && a.collapse_stage == b.collapse_stage;
}

run_result alone(const scene& sc, unsigned threads) {
  run_options o;
  o.threads = threads;
  return run_scene(sc, o);
}

}  // namespace

TEST_CASE("simulation: stepped in pieces, the bits of one run", "[simulation]") {
  for (const scene& sc : {wave_slope_small(), centrifuge_small()}) {
    INFO(sc.name);
    const run_result ref = alone(sc, 2);
    REQUIRE(ref.stats.completed);
    simulation_options so;
    so.threads = 2;
    simulation s(sc, so);
    REQUIRE(s.time() == 0);
    REQUIRE(s.step(7));
    REQUIRE(s.steps() == 7);
    REQUIRE(s.run_until(0.25 * sc.duration));
    CHECK(s.time() >= 0.25 * sc.duration);
    CHECK(s.time() < 0.25 * sc.duration + s.dt());
    while (s.step(333)) {
    }
    CHECK(s.completed());
    CHECK(s.unstable().empty());
    CHECK(s.steps() == ref.stats.steps);
    CHECK(same_receivers(s.receivers(), ref.receivers));
    CHECK(same_stages(s.stages(), ref.collapse));
    // the view shows the state the receivers saw last
    const particle_state_view v = s.particles();
    REQUIRE(v.n >= s.result().particles);
    std::size_t real = 0;
    for (std::size_t i = 0; i < v.n; ++i) real += v.id[i] >= 0;
    CHECK(real == s.result().particles);
    REQUIRE(v.ux != nullptr);  // double precision
    const std::size_t rp = s.receivers().particle[0];
    for (std::size_t i = 0; i < v.n; ++i)
      if (v.id[i] == std::int32_t(rp)) {
        const std::size_t last = s.receivers().t.size() - 1;
        const std::size_t R = s.receivers().names.size();
        // the last sample's displacement was taken before the final step
        CHECK(std::isfinite(v.ux[i]));
        CHECK(s.receivers().disp.size() == (last + 1) * R * 2);
      }
  }
}

TEST_CASE("simulation: two at once on two threads give each one's bits alone", "[simulation][determinism]") {
  const scene a = wave_slope_small(), b = centrifuge_small();
  const run_result ra = alone(a, 1), rb = alone(b, 1);
  run_result ca, cb;
  std::thread ta([&] { ca = alone(a, 1); });
  std::thread tb([&] { cb = alone(b, 1); });
  ta.join();
  tb.join();
  CHECK(same_receivers(ca.receivers, ra.receivers));
  CHECK(same_receivers(cb.receivers, rb.receivers));
  CHECK(same_stages(cb.collapse, rb.collapse));
  // and two of the same scene at once, with 2 workers each
  run_result c1, c2;
  std::thread t1([&] { c1 = alone(b, 2); });
  std::thread t2([&] { c2 = alone(b, 2); });
  t1.join();
  t2.join();
  CHECK(same_receivers(c1.receivers, rb.receivers));
  CHECK(same_receivers(c2.receivers, rb.receivers));
  CHECK(same_stages(c2.collapse, rb.collapse));
}

TEST_CASE("simulation: request_stop and the stop flag end a run", "[simulation]") {
  SECTION("request_stop between steps") {
    simulation s(wave_slope_small());
    REQUIRE(s.step(10));
    s.request_stop();
    CHECK_FALSE(s.step(10));
    CHECK(s.over());
    CHECK_FALSE(s.completed());
    CHECK(s.steps() == 10);
    CHECK(s.result().stats.completed == false);
  }
  SECTION("the stop flag during the static stage under gravity") {
    std::atomic<bool> flag{true};  // set before the first step: the static stage sees it
    simulation_options so;
    so.stop = &flag;
    simulation s(centrifuge_small(), so);
    CHECK_FALSE(s.step(1));
    CHECK(s.over());
    CHECK_FALSE(s.completed());
    CHECK(s.steps() == 0);
    CHECK(s.receivers().t.empty());
  }
}

TEST_CASE("simulation: an elastic state that stops being finite ends the run, naming the particle",
          "[simulation][instability]") {
  scene sc = wave_slope_small();
  // an input no scene file accepts (amplitudes are capped at 100 m/s2): the
  // base velocity overflows within a few steps
  sc.input_x = make_ricker(1e306, 4.0, 0.25);
  simulation s(sc, {});
  s.run();
  INFO(s.unstable());
  CHECK(s.over());
  CHECK_FALSE(s.completed());
  CHECK(s.unstable().find("no longer finite") != std::string::npos);
  CHECK(s.unstable().find("particle") != std::string::npos);
  CHECK(s.steps() < s.total_steps());
}

TEST_CASE("simulation: a scene that cannot fit is refused before anything is built",
          "[simulation][limits]") {
  // 2.7e7 particles at D = 0.1 m (about 43 GB): refused from the scene alone
  scene big = load_scene(case_file("wave-slope.toml"), std::vector<std::string>{"lattice.D=0.1"});
  const auto t0 = std::chrono::steady_clock::now();
  simulation_options o;
  run_limits lim;
  lim.memory_bytes = 16e9;
  CHECK_THROWS_WITH(check_fits(estimate_run(big), big, lim),
                    Catch::Contains("lattice.D") && Catch::Contains("particles") && Catch::Contains("GB"));
  // a duration of 1e9 s: too many steps
  scene longrun = load_scene(case_file("wave-slope.toml"), std::vector<std::string>{"run.duration_s=1e9"});
  CHECK_THROWS_WITH(check_fits(estimate_run(longrun), longrun, run_limits{}),
                    Catch::Contains("run.duration_s") && Catch::Contains("steps"));
  // a receiver interval of 1e-9 s sets the step: named
  scene fine = load_scene(case_file("wave-slope.toml"), std::vector<std::string>{"output.sample_dt_s=1e-9"});
  CHECK_THROWS_WITH(check_fits(estimate_run(fine), fine, run_limits{}), Catch::Contains("output.sample_dt_s"));
  // and the simulation object refuses them itself, in well under a second
  CHECK_THROWS_AS(simulation(longrun, o), scene_error);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 1.0);
  // the shipped case fits, and the estimate bounds what the solver does
  scene ws = wave_slope_small();
  const run_estimate guess = estimate_run(ws);
  CHECK_NOTHROW(check_fits(guess, ws, run_limits{}));
  simulation s(ws, o);
  CHECK(guess.steps >= double(s.total_steps()));
  CHECK(guess.steps <= 4.0 * double(s.total_steps()));
  CHECK(std::abs(guess.particles / double(s.particles().n) - 1) < 0.05);
  const run_estimate exact = estimate_run(ws, s.dt());
  CHECK(std::abs(exact.steps - double(s.total_steps())) <= 1);
}

TEST_CASE("simulation: filtered records and receivers of a radius", "[simulation][filter]") {
  const std::vector<std::string> base{"lattice.D=8", "run.duration_s=0.6"};
  std::vector<std::string> o = base;
  o.push_back("output.receiver_filter=\"lowpass\"");
  o.push_back("receivers.0.radius_m=12");
  const scene raw = load_scene(case_file("wave-slope.toml"), base);
  const scene sc = load_scene(case_file("wave-slope.toml"), o);
  const run_result a = alone(raw, 2), b = alone(sc, 2), c = alone(sc, 1);
  // as many samples at the same times; the same bits for any thread count
  REQUIRE(b.receivers.t.size() == a.receivers.t.size());
  CHECK(same_bits(a.receivers.t, b.receivers.t));
  CHECK(same_receivers(b.receivers, c.receivers));
  CHECK(b.receivers.filter.find("lowpass") != std::string::npos);
  CHECK(a.receivers.filter.find("none") != std::string::npos);
  // the filtered, averaged record differs from the point value but follows it
  const std::size_t R = a.receivers.names.size(), S = a.receivers.t.size();
  double diff = 0, peak = 0;
  for (std::size_t k = 0; k < S; ++k) {
    diff = std::max(diff, std::abs(b.receivers.ax(k, 0) - a.receivers.ax(k, 0)));
    peak = std::max(peak, std::abs(a.receivers.ax(k, 0)));
  }
  CHECK(diff > 0);
  CHECK(diff < 0.5 * peak);
  // receivers without a radius, filtered: displacements agree closely (low frequency)
  for (std::size_t r = 1; r < R; ++r)
    for (std::size_t k = 0; k < S; ++k)
      CHECK(std::abs(b.receivers.disp[(k * R + r) * 2] - a.receivers.disp[(k * R + r) * 2]) <
            1e-3 * (1 + std::abs(a.receivers.disp[(k * R + r) * 2])) + 1e-6);
  // stepped in pieces: the bits of one run
  simulation s(sc, {});
  while (s.step(37)) {
  }
  CHECK(same_receivers(s.receivers(), c.receivers));
}
