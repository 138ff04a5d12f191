// step_timer: elastic_solver::step() of the wave-slope scene (tiled, as BM_ElasticStep) on a
// tbb_executor of T workers; each step timed on its own; prints the best and the median step.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>
#include <mpsquake/executor.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/sim/scenes.hpp>
#include <mpsquake/solver.hpp>
#include <mpsquake/timestep.hpp>
using namespace mpsquake;
template <class Real> void perturb(model<Real>& m) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    m.set_displacement(i, 1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng));
    m.vx[i] = Real(1e-2 * u(rng)); m.vy[i] = Real(1e-2 * u(rng)); m.om[i] = Real(5e-3 * u(rng));
  }
}
int main(int argc, char** argv) {
  const unsigned T = argc > 1 ? unsigned(std::atoi(argv[1])) : 2;
  const int n = argc > 2 ? std::atoi(argv[2]) : 400;
  model<double> m = build_lattice<double>(wave_slope_spec(2));
  perturb(m);
  dt_estimate e; e.dt_limit = 1.0; e.dt_undamped = 1.0;
  tbb_executor ex(T);
  elastic_solver<double> sol(m, 1e-5, e, ex, {best_isa(), 1024, false});
  sol.step(5);
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) {
    auto t0 = std::chrono::steady_clock::now(); sol.step();
    t[std::size_t(s)] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(t.begin(), t.end());
  const double np = double(m.particles());
  std::printf("T=%u best %.3g median %.3g particle-steps/s\n", T, np / t[0], np / t[t.size() / 2]);
}
