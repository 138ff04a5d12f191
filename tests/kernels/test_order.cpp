// Particle order (lattice_spec::order, rows or Morton) and the run table
// (neighbour_view::runs): the physics must not notice. The same scene stored
// in row and in Morton order gives bitwise the same state by identity, on
// every instruction set, and so does the row order with its run table
// cleared (every neighbour gathered).
#include <catch2/catch.hpp>

#include <random>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/sim/scenes.hpp"
#include "mpsquake/solver.hpp"

using namespace mpsquake;

namespace {
template <class Real>
void randomise(model<Real>& m, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  // by identity, so both orders get the same state
  for (std::size_t id = 0; id < m.n; ++id) {
    const std::size_t i = std::size_t(m.index_of_id[id]);
    m.set_displacement(i, 1e-3 * U(g), 1e-3 * U(g), 1e-3 * U(g));
    m.vx[i] = Real(1e-2 * U(g));
    m.vy[i] = Real(1e-2 * U(g));
    m.om[i] = Real(1e-2 * U(g));
  }
}
// 200 undamped steps at half the stable step `est` (the same for every order)
template <class Real>
void step_200(model<Real>& m, isa k, const dt_estimate& est) {
  serial_executor ex;
  elastic_solver<Real> sol(m, 0.5 * est.dt_limit, est, ex, {k, 16});
  sol.step(200);
}
// the same random state (by identity) in a and b, then 200 steps each at the
// step of a's estimate (returned)
template <class Real>
dt_estimate randomise_and_step(model<Real>& a, model<Real>& b, unsigned seed, isa k) {
  randomise(a, seed);
  randomise(b, seed);
  const dt_estimate est = estimate_stable_dt(a);
  step_200(a, k, est);
  step_200(b, k, est);
  return est;
}
}  // namespace

TEMPLATE_TEST_CASE("row and Morton order give bitwise the same state by id; the runs are used",
                   "[order][runs]", float, double) {
  using Real = TestType;
  for (double q : {2.1, 3.1})
    for (isa k : available_isas()) {
      lattice_spec s = wave_slope_spec(16, q);
      s.order = particle_order::morton;
      model<Real> a = build_lattice<Real>(s);
      REQUIRE(a.order == particle_order::morton);
      s.order = particle_order::rows;
      model<Real> b = build_lattice<Real>(s);
      REQUIRE(b.order == particle_order::rows);
      REQUIRE(b.n == a.n);
      // rows: y rounded to the lattice row, then x, non-decreasing along the index
      double ymin = 1e300;
      for (std::size_t i = 0; i < b.n; ++i) ymin = std::min(ymin, b.y0[i]);
      for (std::size_t i = 1; i < b.n; ++i) {
        const long long r0 = std::llround((b.y0[i - 1] - ymin) / b.D), r1 = std::llround((b.y0[i] - ymin) / b.D);
        REQUIRE((r0 < r1 || (r0 == r1 && b.x0[i - 1] < b.x0[i])));
      }
      std::size_t ra = 0, rb = 0;
      for (auto r : a.runs) ra += r >= 0;
      for (auto r : b.runs) rb += r >= 0;
      INFO("re " << q << " isa " << isa_name(k) << ": runs " << 100.0 * double(ra) / double(a.runs.size())
                 << " % (Morton), " << 100.0 * double(rb) / double(b.runs.size()) << " % (rows)");
      CHECK(2 * rb > b.runs.size());
      CHECK(rb > 2 * ra);
      const dt_estimate est = randomise_and_step(a, b, 11, k);
      CHECK(state_hash(a) == state_hash(b));
      // and without the run table (every neighbour gathered): the same bits
      model<Real> c = build_lattice<Real>(s);
      c.runs.clear();
      randomise(c, 11);
      step_200(c, k, est);
      CHECK(state_hash(c) == state_hash(b));
    }
}
