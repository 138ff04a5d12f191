#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <mpsquake/executor.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/solver.hpp>
#include <mpsquake/timestep.hpp>
using namespace mpsquake;
int main(int argc, char** argv) {
  int nx = atoi(argv[1]), ny = atoi(argv[2]);
  double cell = atof(argv[3]); int tw = atoi(argv[4]), th = atoi(argv[5]);
  int lat = argc > 6 ? atoi(argv[6]) : 1;
  lattice_spec s; s.D = 1; s.re_over_D = 2.1;
  s.domain = polygon::rectangle(0, 0, nx, ny);
  material mt = material::from_engineering("soil", 16, 60, 0.30);
  s.materials = {mt}; s.lattice_layout = lat; s.cell_over_D = cell; s.tile_w = tw; s.tile_h = th;
  model<double> m = build_lattice<double>(s);
  if (getenv("RUNS")) { m.tiled = true; m.compute_runs(); std::size_t r=0; for (auto v : m.runs) r += v >= 0; printf("runs %.1f%%\n", 100.0*r/m.runs.size()); }
  std::mt19937_64 rng(12345); std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i) { if (m.id[i] < 0) continue; m.set_displacement(i, 1e-5*u(rng), 1e-5*u(rng), 1e-5*u(rng)); m.vx[i]=1e-2*u(rng); m.vy[i]=1e-2*u(rng);}
  auto lim = estimate_stable_dt(m);
  tbb_executor ex(1);
  elastic_solver<double> sol(m, 0.5*lim.dt_limit, lim, ex);
  sol.step(5);
  double best = 1e9;
  for (int r = 0; r < 5; ++r) {
    int steps = std::max(3, int(2e7 / m.n));
    auto t0 = std::chrono::steady_clock::now(); sol.step(steps);
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, 1e9 * t / (double(m.n) * steps));
  }
  printf("n=%zu stride=%zu cell=%g tile=%dx%d lattice=%d: %.1f ns/particle-step (best of 5)\n", m.n, m.stride, cell, tw, th, lat, best);
}
