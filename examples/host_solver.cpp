// examples/host_solver.cpp: a host solver that owns its arrays and threads
// and calls the mpsquake kernels through the public API only.
//
// It builds a small bar of particles by hand (its own neighbour search), fills
// the views with pointers into its own vectors, runs the bond pass and the
// pressure-force/integrate pass on two std::threads of its own (an executor
// it implements), and compares the end state with the library's own solver on
// the same lattice: they must agree bit for bit.
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/executor.hpp>
#include <mpsquake/solver.hpp>
#include <mpsquake/timestep.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

// The host's job system: two threads, each takes every other chunk.
class two_thread_executor final : public mpsquake::executor {
 public:
  unsigned concurrency() const noexcept override { return 2; }
  void parallel_for(std::size_t n, std::size_t grain, mpsquake::range_fn body) override {
    auto work = [&](std::size_t first) {
      for (std::size_t b = first * grain; b < n; b += 2 * grain) body(b, std::min(n, b + grain));
    };
    std::thread t(work, 1);
    work(0);
    t.join();
  }
};

template <class T>
using avec = mpsquake::avector<T>;

}  // namespace

int main() {
  using Real = double;
  using idx = mpsquake::index_t<Real>;
  const double D = 0.1, q = 2.1, re = q * D;
  const double rho = 2000, mu = 50e6, lam = 75e6;
  const int nx = 60, ny = 6;
  const std::size_t n = std::size_t(nx * ny), S = mpsquake::pad_count(n);

  // --- the host's own particle arrays (row-major order is fine too)
  std::vector<double> X(n), Y(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      X[std::size_t(j * nx + i)] = D / 2 + i * D;
      Y[std::size_t(j * nx + i)] = D / 2 + j * D;
    }
  avec<Real> inv_m(S, 0), inv_i(S, 0), mus(S, 0), lams(S, 0);
  for (std::size_t i = 0; i < n; ++i) {
    inv_m[i] = 1 / (rho * (D * D));  // the library forms rho V, V = D^2
    inv_i[i] = 6 / (rho * (D * D) * (D * D));
    mus[i] = mu;
    lams[i] = lam;
  }
  // clamp the left column
  for (int j = 0; j < ny; ++j) inv_m[std::size_t(j * nx)] = inv_i[std::size_t(j * nx)] = 0;

  // --- full neighbour list, padded with inert self slots, in the blocked
  //     layout of the views (slot k of particle i at slot_index(slots, k, i))
  std::vector<std::vector<std::size_t>> nb(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && std::hypot(X[b] - X[a], Y[b] - Y[a]) < re) nb[a].push_back(b);
  int slots = 0;
  for (auto& v : nb) slots = std::max(slots, int(v.size()));
  const std::size_t T = S * std::size_t(slots);
  avec<idx> J(T);
  avec<Real> r0x(T), r0y(T), ir0(T);
  for (std::size_t i = 0; i < S; ++i)
    for (int k = 0; k < slots; ++k) {
      const std::size_t o = mpsquake::slot_index(slots, k, i);
      J[o] = idx(i);
      r0x[o] = re;
      r0y[o] = 0;
      ir0[o] = (1 / re) * (1 - 1e-3);  // w = max(re/|r0| - 1, 0) = 0
      if (i < n && std::size_t(k) < nb[i].size()) {
        const std::size_t j = nb[i][std::size_t(k)];
        J[o] = idx(j);
        r0x[o] = X[j] - X[i];
        r0y[o] = Y[j] - Y[i];
        ir0[o] = 1 / std::hypot(X[j] - X[i], Y[j] - Y[i]);
      }
    }

  // --- state: two buffers, initial bending velocity
  avec<Real> ux[2], uy[2], th[2], qs[2], qc[2], vx(S, 0), vy(S, 0), om(S, 0), p(S, 0);
  avec<Real> fx(S, 0), fy(S, 0), tq(S, 0);
  for (int b = 0; b < 2; ++b) {
    ux[b].assign(S, 0);
    uy[b].assign(S, 0);
    th[b].assign(S, 0);
    qs[b].assign(S, 0);
    qc[b].assign(S, 1);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (inv_m[i] != 0) vy[i] = 0.01 * X[i] / (nx * D);

  const double V = D * D, n0 = mpsquake::lattice_n0(q);
  const mpsquake::pair_coeffs<Real> pc{Real(re), Real(V * 4 * 2 / n0), Real(2 / n0), Real(V * 2 / n0)};
  const mpsquake::neighbour_view<Real> nv{S, slots, J.data(), r0x.data(), r0y.data(), ir0.data()};
  const mpsquake::material_view<Real> mv{mus.data(), lams.data(), inv_m.data(), inv_i.data()};
  const double dt = 0.9 * 2 * D / (std::sqrt(24.0) * std::sqrt(mu / rho));  // rotation-mode bound
  const mpsquake::step_params<Real> sp{Real(dt)};
  const mpsquake::isa k = mpsquake::best_isa();

  two_thread_executor ex;
  int cur = 0;
  const int steps = std::getenv("STEPS") ? std::atoi(std::getenv("STEPS")) : 2000;
  for (int s = 0; s < steps; ++s) {
    const mpsquake::state_view<Real> sv{ux[cur].data(), uy[cur].data(), th[cur].data(),
                                        qs[cur].data(), qc[cur].data()};
    const mpsquake::state_out<Real> so{ux[cur ^ 1].data(), uy[cur ^ 1].data(), th[cur ^ 1].data(),
                                       qs[cur ^ 1].data(), qc[cur ^ 1].data()};
    const mpsquake::force_view<Real> f{fx.data(), fy.data(), tq.data()};
    // pass 1: pressure and elastic pair force/torque; pass 2: pressure force + leapfrog
    ex.parallel_for(S, 64, [&](std::size_t b, std::size_t e) {
      mpsquake::bond_pass<Real>(k, nv, mv, sv, pc, p.data(), f, b, e);
    });
    ex.parallel_for(S, 64, [&](std::size_t b, std::size_t e) {
      mpsquake::pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, p.data(), f,
                                                    {vx.data(), vy.data(), om.data()}, so, sp, f, b, e);
    });
    cur ^= 1;
  }
  const std::size_t tip = std::size_t((ny / 2) * nx + nx - 1);
  std::printf("host solver: %zu particles, %d slots, %d steps of %.3g s on %s: tip uy = %.9e m\n", n,
              slots, steps, dt, std::string(mpsquake::isa_name(k)).c_str(), double(uy[cur][tip]));

  // --- the same bar through the library's own model and solver
  std::vector<mpsquake::point2> pts(n);
  std::vector<int> mi(n, 0);
  for (std::size_t i = 0; i < n; ++i) pts[i] = {X[i], Y[i]};
  mpsquake::material mat{"bar", rho, mu, lam};
  // general layout: the same slot order (by neighbour index) as the host table
  auto m = mpsquake::build_from_points<Real>(pts, mi, {mat}, D, q, 0, 0, 0, false);
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.x0[i] < D) m.fix(i);
    else m.vy[i] = Real(0.01 * m.x0[i] / (nx * D));
  }
  const auto est = mpsquake::estimate_stable_dt(m);
  mpsquake::serial_executor se;
  mpsquake::elastic_solver<Real> sol(m, dt, est, se);
  sol.step(steps);
  const std::size_t lt = std::size_t(m.index_of_id[tip]);
  const double a = double(uy[cur][tip]), b = double(m.state().uy[lt]);
  std::printf("library solver: tip uy = %.9e m  (%s)\n", b, a == b ? "bitwise equal" : "DIFFERENT");
  return a == b ? 0 : 1;
}
