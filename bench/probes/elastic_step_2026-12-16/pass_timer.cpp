// timing driver: per-pass min times on the wave-slope scene (tiled), serial.
// Build (see elastic_step_2026-12-16.md): g++ -std=c++20 -O2 -DNDEBUG -I<src>/include pass_timer.cpp <build>/sim/libmpsquake_sim.a <build>/kernels/libmpsquake_kernels.a -ltbb -lpthread
// Run: pass_timer <isa> <double|float> <repetitions>   (D=<m> in the environment for another lattice spacing)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <algorithm>
#include <mpsquake/executor.hpp>
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/sim/scenes.hpp>
using namespace mpsquake;
template <class Real> void perturb(model<Real>& m) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    m.set_displacement(i, 1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng));
    m.vx[i] = Real(1e-2 * u(rng)); m.vy[i] = Real(1e-2 * u(rng)); m.om[i] = Real(5e-3 * u(rng));
  }
}
static double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
template <class Real> void run(isa k, int reps, int tw, int th) {
  lattice_spec s = wave_slope_spec(getenv("D") ? atof(getenv("D")) : 2.0);
  if (tw >= 0) { s.tile_w = tw; s.tile_h = th; }
  model<Real> m = build_lattice<Real>(s);
  perturb(m);
  const auto nv = m.neighbours(); const auto mv = m.material_data(); const auto sv = m.state();
  const auto pc = m.coeffs(); const auto vv = m.velocities(); const auto out = m.next_state();
  const auto fv = m.forces(); const step_params<Real> sp{Real(1e-5)};
  Real* p = m.p.data();
  if (tw < 0 || true) {
    std::size_t run = 0, tot = 0;
    if (nv.runs) for (std::size_t b = 0; b < m.stride / 16; ++b) for (int q = 0; q < nv.slots; ++q) { ++tot; run += nv.runs[b * nv.slots + q] >= 0; }
    std::printf("n %zu stride %zu particles %zu runs %zu / %zu slot-blocks\n", m.n, m.stride, m.particles(), run, tot);
  }
  double tb = 1e9, tp = 1e9;
  const std::size_t g = 1024;
  for (int r = 0; r < reps; ++r) {
    double t0 = now();
    for (std::size_t b = 0; b < m.stride; b += g) bond_pass<Real>(k, nv, mv, sv, pc, p, fv, b, std::min(m.stride, b + g));
    double t1 = now();
    for (std::size_t b = 0; b < m.stride; b += g) pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, p, fv, vv, out, sp, fv, b, std::min(m.stride, b + g));
    double t2 = now();
    tb = std::min(tb, t1 - t0); tp = std::min(tp, t2 - t1);
  }
  const double np = double(m.particles());
  std::printf("%s %s: bond %.3f ms (%.1f ns/particle)  pfi %.3f ms (%.1f ns/p)  step %.1f ns/p = %.3g particle-steps/s\n",
    std::string(isa_name(k)).c_str(), sizeof(Real) == 8 ? "double" : "float", tb * 1e3, tb / np * 1e9, tp * 1e3, tp / np * 1e9, (tb + tp) / np * 1e9, np / (tb + tp));
}
int main(int argc, char** argv) {
  isa k = argc > 1 ? parse_isa(argv[1]) : best_isa();
  bool fl = argc > 2 && std::strcmp(argv[2], "float") == 0;
  int reps = argc > 3 ? std::atoi(argv[3]) : 200;
  int tw = argc > 4 ? std::atoi(argv[4]) : -1, th = argc > 5 ? std::atoi(argv[5]) : -1;
  fl ? run<float>(k, reps, tw, th) : run<double>(k, reps, tw, th);
}
