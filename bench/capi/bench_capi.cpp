// bench/capi/bench_capi.cpp: the cost of the C API's boundary (issue 18,
// "What must be measured").
//
//   bench_capi            (no flags; MPSQUAKE_SOURCE_DIR finds the scenes)
//
// 1. A step through the C API (mpsq_step(s, 1), libmpsquake.so) against the
//    direct C++ call (mpsquake::simulation::step(1), the static library), on
//    a small scene (~300 particles) and a large one (~100 k), both serial so
//    the boundary is all that differs. Rounds alternate C++ / C API to share
//    the machine's noise; the best round of each is reported, in steps/s and
//    particle-steps/s (items per second), with the per-step difference and
//    the median and range of the rounds' ratios.
//    The floor of any call: mpsq_time in a loop.
// 2. Two handles stepped at once on two std::threads against one after the
//    other (each serial): the wall-clock speed-up of the no-global-state API.
#include <mpsquake/mpsquake.h>
#include <mpsquake/executor.hpp>
#include <mpsquake/sim/scene.hpp>
#include <mpsquake/sim/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#ifndef MPSQUAKE_SOURCE_DIR
#define MPSQUAKE_SOURCE_DIR "."
#endif

namespace {

using clk = std::chrono::steady_clock;
double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

struct scene_case {
  const char* name;
  std::vector<std::string> sets;
  std::size_t steps;  // per round
};

mpsq_sim* open_c(const scene_case& c) {
  std::vector<const char*> ov;
  for (const auto& s : c.sets) ov.push_back(s.c_str());
  mpsq_options o;
  mpsq_options_init(&o);  // serial
  mpsq_sim* s = nullptr;
  char err[1024];
  const std::string path = std::string(MPSQUAKE_SOURCE_DIR) + "/cases/column-1d.toml";
  if (mpsq_create_from_file(path.c_str(), ov.data(), ov.size(), &o, &s, err, sizeof err) != MPSQ_OK) {
    std::fprintf(stderr, "bench_capi: %s\n", err);
    return nullptr;
  }
  return s;
}

}  // namespace

int main() {
  const std::string path = std::string(MPSQUAKE_SOURCE_DIR) + "/cases/column-1d.toml";
  // small: 8 x 37 = 296 particles (D = 4 m, a 150 m column); large: 96 x 1044 =
  // 100,224 particles (D = 0.25 m, 24 m wide, the case's 261 m)
  const std::vector<scene_case> cases = {
      {"small", {"lattice.D=4", "geometry.domain=[[0,0],[32,0],[32,150],[0,150]]", "receivers.0.y=150",
                 "run.duration_s=1000"}, 10000},
      {"large", {"lattice.D=0.25", "geometry.domain=[[0,0],[24,0],[24,261],[0,261]]", "receivers.0.x=12",
                 "run.duration_s=1"}, 20},
  };
  const int rounds = 9;
  std::printf("bench_capi: mpsquake C API %s (header %d), serial executor; best of %d alternating rounds\n",
              mpsq_version_string(), MPSQ_VERSION, rounds);
  std::printf("%-6s %9s %8s %-8s %14s %18s %14s\n", "scene", "particles", "steps", "path", "steps/s",
              "particle-steps/s", "us/step");
  for (const scene_case& c : cases) {
    mpsquake::serial_executor ser;
    mpsquake::simulation_options so;
    so.host = &ser;
    mpsquake::simulation direct(mpsquake::load_scene(path, c.sets), so);
    mpsq_sim* api = open_c(c);
    if (!api) return 1;
    const double n = double(direct.particles().n);
    // warm-up (also the first step's one-off work)
    direct.step(c.steps / 10 + 1);
    mpsq_step(api, c.steps / 10 + 1);
    double best_cpp = 1e30, best_c = 1e30;
    std::vector<double> ratio;  // C API / C++ of each round
    for (int r = 0; r < rounds; ++r) {
      auto t0 = clk::now();
      for (std::size_t k = 0; k < c.steps; ++k) direct.step(1);
      const double w_cpp = since(t0);
      t0 = clk::now();
      for (std::size_t k = 0; k < c.steps; ++k)
        if (mpsq_step(api, 1) != MPSQ_OK) {
          std::fprintf(stderr, "bench_capi: %s\n", mpsq_last_error(api));
          return 1;
        }
      const double w_c = since(t0);
      best_cpp = std::min(best_cpp, w_cpp);
      best_c = std::min(best_c, w_c);
      ratio.push_back(w_c / w_cpp);
    }
    std::sort(ratio.begin(), ratio.end());
    const bool same = direct.time() == mpsq_time(api);
    for (int p = 0; p < 2; ++p) {
      const double w = p ? best_c : best_cpp;
      std::printf("%-6s %9.0f %8zu %-8s %14.1f %18.4g %14.3f\n", c.name, n, c.steps, p ? "C API" : "C++",
                  double(c.steps) / w, n * double(c.steps) / w, 1e6 * w / double(c.steps));
    }
    std::printf("%-6s C API - C++: best %+.3f us/step (%+.2f %%); per round C API / C++ median %.4f, range "
                "%.4f..%.4f%s\n",
                c.name, 1e6 * (best_c - best_cpp) / double(c.steps), 100 * (best_c / best_cpp - 1),
                ratio[ratio.size() / 2], ratio.front(), ratio.back(),
                same ? "" : "  (the two are at different times: check)");
    mpsq_destroy(api);
  }

  // the floor of a call across the boundary: a query that does no work
  {
    mpsq_sim* s = open_c(cases[0]);
    if (!s) return 1;
    const std::size_t calls = 20000000;
    volatile double sink = 0;
    auto t0 = clk::now();
    for (std::size_t k = 0; k < calls; ++k) sink = sink + mpsq_time(s);
    const double w = since(t0);
    std::printf("call floor: mpsq_time %.2f ns per call (%zu calls; %.3g calls/s)\n", 1e9 * w / double(calls),
                calls, double(calls) / w);
    mpsq_destroy(s);
  }

  // two handles on two threads against one after the other
  const scene_case& c = cases[0];
  const std::size_t steps = 20000;
  auto run = [&](mpsq_sim* s) { mpsq_step(s, steps); };
  double seq = 1e30, par = 1e30;
  for (int r = 0; r < 3; ++r) {
    mpsq_sim *a = open_c(c), *b = open_c(c);
    if (!a || !b) return 1;
    auto t0 = clk::now();
    run(a);
    run(b);
    seq = std::min(seq, since(t0));
    mpsq_destroy(a);
    mpsq_destroy(b);
    a = open_c(c);
    b = open_c(c);
    t0 = clk::now();
    std::thread ta(run, a), tb(run, b);
    ta.join();
    tb.join();
    par = std::min(par, since(t0));
    mpsq_destroy(a);
    mpsq_destroy(b);
  }
  std::printf("two handles (%s, %zu steps each, serial each): one after the other %.3f s, on two threads %.3f s: "
              "speed-up %.2f (2 cores)\n",
              c.name, steps, seq, par, seq / par);
  return 0;
}
