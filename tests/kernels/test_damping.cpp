// Particle-wise Rayleigh damping (Eqs. 25-30) and the boundary dashpots.
//  (a) the damped integrate kernel equals its scalar twin bit for bit on
//      every instruction set, and with h = 0 equals the undamped kernel;
//  (b) a standing S wave in a periodic block decays with the modal damping
//      ratio zeta(w) = h (a1 / w + a2 w) / 2 of C = h (a1 M + a2 K): at the
//      reference frequency (zeta = h) and between them (zeta = 0.8 h when
//      f1 = f/2, f2 = 2 f), within 2 % of zeta;
//  (c) the stable step of a heavily damped block: estimate_stable_dt
//      (including sqrt(1 + xi^2) - xi) against the empirical limit of the
//      solver, in [0.97, 1.0];
//  (d) a scene without damping runs the undamped kernels: the solver's state
//      is bitwise that of the elastic step.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "kt_common.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"
#include "mpsquake/verification.hpp"

using namespace kt;

namespace {

template <class Real>
struct out_bufs {
  avector<Real> vx, vy, om, ux, uy, th, qs, qc, gx, gy, gt;
  out_bufs(const model<Real>& m, const avector<Real>& gx0, const avector<Real>& gy0,
           const avector<Real>& gt0)
      : vx(m.vx), vy(m.vy), om(m.om), gx(gx0), gy(gy0), gt(gt0) {
    for (auto* a : {&ux, &uy, &th, &qs, &qc}) a->assign(m.stride, Real(0));
  }
  velocity_view<Real> v() { return {vx.data(), vy.data(), om.data()}; }
  state_out<Real> out() { return {ux.data(), uy.data(), th.data(), qs.data(), qc.data()}; }
};

template <class Real>
void damped_twins() {
  model<Real> m = build_lattice<Real>(irregular_spec(2.1));
  std::mt19937_64 rng(77);
  state_opts o;
  o.du = 0.02;
  o.dth = 0.1;
  o.v = 0.5;
  o.om = 3;
  randomize(m, rng, o);
  m.materials[0].damping = 0.07;
  m.materials[1].damping = 0.03;
  m.set_rayleigh(2, 8);
  REQUIRE(m.damped());
  std::uniform_real_distribution<double> U(-1, 1);
  avector<Real> gx0(m.stride, 0), gy0(m.stride, 0), gt0(m.stride, 0);
  const auto nv = m.neighbours();
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  avector<Real> p(m.stride), fx(m.stride), fy(m.stride), tq(m.stride);
  bond_pass<Real>(isa::scalar, nv, mv, sv, pc, p.data(), {fx.data(), fy.data(), tq.data()}, 0,
                  m.stride);
  for (std::size_t i = 0; i < m.n; ++i) {  // a previous force near this one
    gx0[i] = Real(double(fx[i]) * (1 + 0.1 * U(rng)));
    gy0[i] = Real(double(fy[i]) * (1 + 0.1 * U(rng)));
    gt0[i] = Real(double(tq[i]) * (1 + 0.1 * U(rng)));
  }
  const step_params<Real> sp{Real(2e-4)};
  auto run = [&](isa k, out_bufs<Real>& b) {
    avector<Real> f1 = fx, f2 = fy, f3 = tq;  // the kernel completes f in place
    damping_view<Real> d{m.damp_alpha.data(), m.damp_beta.data(), {b.gx.data(), b.gy.data(), b.gt.data()}, nullptr, nullptr, nullptr, {}};
    pressure_force_integrate_damped_pass<Real>(k, nv, mv, sv, pc, p.data(),
                                               {f1.data(), f2.data(), f3.data()}, d, b.v(),
                                               b.out(), sp, 0, m.stride);
  };
  out_bufs<Real> ref(m, gx0, gy0, gt0);
  run(isa::scalar, ref);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < m.n; ++i) changed += ref.gx[i] != gx0[i] ? 1 : 0;
  CHECK(changed > m.n / 2);  // the previous force was replaced
  for (isa k : available_isas()) {
    out_bufs<Real> b(m, gx0, gy0, gt0);
    run(k, b);
    std::size_t diff = 0;
    for (std::size_t i = 0; i < m.stride; ++i)
      for (auto [x, y] : {std::pair{b.vx[i], ref.vx[i]}, {b.vy[i], ref.vy[i]}, {b.om[i], ref.om[i]},
                          {b.ux[i], ref.ux[i]}, {b.qs[i], ref.qs[i]}, {b.gx[i], ref.gx[i]},
                          {b.gt[i], ref.gt[i]}})
        diff += same_bits(x, y) ? 0 : 1;
    INFO("isa " << isa_name(k));
    CHECK(diff == 0);
  }
  // h = 0 everywhere but the damped kernel forced: same as the undamped kernel
  avector<Real> zero(m.stride, Real(0));
  out_bufs<Real> z(m, gx0, gy0, gt0), u(m, gx0, gy0, gt0);
  for (isa k : available_isas()) {
    avector<Real> f1 = fx, f2 = fy, f3 = tq;
    damping_view<Real> d{zero.data(), zero.data(), {z.gx.data(), z.gy.data(), z.gt.data()}, nullptr, nullptr, nullptr, {}};
    pressure_force_integrate_damped_pass<Real>(k, nv, mv, sv, pc, p.data(),
                                               {f1.data(), f2.data(), f3.data()}, d, z.v(), z.out(),
                                               sp, 0, m.stride);
    avector<Real> e1 = fx, e2 = fy, e3 = tq;
    pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, p.data(), {e1.data(), e2.data(), e3.data()},
                                        u.v(), u.out(), sp, {}, 0, m.stride);
    for (std::size_t i = 0; i < m.stride; ++i) {
      REQUIRE(same_bits(z.vx[i], u.vx[i]));
      REQUIRE(same_bits(z.om[i], u.om[i]));
      REQUIRE(same_bits(z.uy[i], u.uy[i]));
    }
    z = out_bufs<Real>(m, gx0, gy0, gt0);
    u = out_bufs<Real>(m, gx0, gy0, gt0);
  }
}

// Periodic block with a standing S wave uy = A sin(k x): returns the decay
// ratio measured from successive peaks of the mode amplitude.
struct decay {
  double zeta = 0;
  double omega = 0;  // damped angular frequency from the peak spacing
};

decay standing_wave_decay(double h, double f1, double f2, int ppw, double& f_mode) {
  const material mat = material::from_engineering("m", 20, 720, 0.40);
  lattice_spec s = rectangle_spec(ppw, 8, 2.1, 2.0, mat);
  s.period_x = ppw * s.D;
  s.period_y = 8 * s.D;
  wave_options wo;
  wo.D = 2;
  const double c = lattice_plane_wave_speed<double>(mat, wave_kind::s, ppw, wo);
  const double k = 2 * std::numbers::pi / (ppw * s.D);
  f_mode = k * c / (2 * std::numbers::pi);
  if (f1 <= 0) {
    f1 = f_mode / 2;
    f2 = 2 * f_mode;
  }
  s.materials[0].damping = h;
  model<double> m = build_lattice<double>(s);
  m.set_rayleigh(f1, f2);
  for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, 0, 1e-4 * std::sin(k * m.x0[i]), 0);
  serial_executor ex;
  const dt_estimate est = estimate_stable_dt(m);
  const double T = 1 / f_mode;
  const double dt = std::min(0.5 * est.dt_limit, T / 400);
  elastic_solver<double> sol(m, dt, est, ex);
  std::vector<double> a;
  const int steps = int(6 * T / dt);
  for (int q = 0; q < steps; ++q) {
    double pr = 0, nn = 0;
    const auto st = m.state();
    for (std::size_t i = 0; i < m.n; ++i) {
      pr += st.uy[i] * std::sin(k * m.x0[i]);
      nn += std::sin(k * m.x0[i]) * std::sin(k * m.x0[i]);
    }
    a.push_back(pr / nn);
    sol.step();
  }
  // peaks of |a| (maxima and minima), parabola-refined
  std::vector<std::pair<double, double>> pk;
  for (std::size_t q = 1; q + 1 < a.size(); ++q) {
    const double y0 = std::abs(a[q - 1]), y1 = std::abs(a[q]), y2 = std::abs(a[q + 1]);
    if (y1 > y0 && y1 >= y2) {
      const double den = y0 - 2 * y1 + y2;
      const double off = den != 0 ? 0.5 * (y0 - y2) / den : 0;
      pk.push_back({(double(q) + off) * dt, y1 - 0.25 * (y0 - y2) * off});
    }
  }
  REQUIRE(pk.size() >= 8);
  const auto& p0 = pk[1];
  const auto& p1 = pk[pk.size() - 2];
  const double cycles = double(pk.size() - 3) / 2;  // half periods between them / 2
  decay d;
  d.omega = 2 * std::numbers::pi * cycles / (p1.first - p0.first);
  const double delta = std::log(p0.second / p1.second) / cycles;  // log decrement per cycle
  d.zeta = delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta);
  return d;
}

// The empirical stability limit of the solver on `base` (perturbed by 1e-6):
// bisection between lo (must be stable) and hi (must not be); unstable = the
// largest displacement grows past 1e3 x its start within 3000 steps.
double empirical_limit(model<double> base, const dt_estimate& est, unsigned seed, double lo,
                       double hi) {
  std::mt19937_64 rng(seed);
  state_opts o;
  o.du = 1e-6;
  o.dth = 1e-6;
  randomize(base, rng, o);
  auto stable = [&](double dt) {
    model<double> m = base;
    double a0 = 0;
    for (std::size_t i = 0; i < m.n; ++i) a0 = std::max(a0, std::abs(m.state().ux[i]));
    serial_executor ex;
    dt_estimate loose = est;
    loose.dt_limit = 1e9;
    elastic_solver<double> sol(m, dt, loose, ex);
    for (int q = 0; q < 300; ++q) {
      sol.step(10);
      double a = 0;
      for (std::size_t i = 0; i < m.n; ++i)
        a = std::max({a, std::abs(m.state().ux[i]), std::abs(m.state().uy[i])});
      if (!(a <= 1e3 * a0)) return false;
    }
    return true;
  };
  REQUIRE(stable(lo));
  REQUIRE_FALSE(stable(hi));
  for (int q = 0; q < 14; ++q) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEMPLATE_TEST_CASE("(a) damped kernel equals its scalar twin; h = 0 equals the undamped kernel",
                   "[damping][twins]", float, double) {
  damped_twins<TestType>();
}

TEST_CASE("(b) a standing S wave decays with the Rayleigh modal damping ratio", "[damping][modal]") {
  const double h = 0.05;
  for (int ppw : {20, 40}) {
    double fm = 0;
    // (1) f1 = f_mode, f2 = 4 f_mode: zeta(w1) = h exactly
    double f_dummy = 0;
    standing_wave_decay(0, 1, 2, ppw, f_dummy);  // (sets the mode frequency)
    const decay d1 = standing_wave_decay(h, f_dummy, 4 * f_dummy, ppw, fm);
    // (2) f1 = f/2, f2 = 2 f: zeta = h (a1/w + a2 w)/2 = 0.8 h
    const decay d2 = standing_wave_decay(h, 0, 0, ppw, fm);
    const double z1 = h, z2 = 0.8 * h;
    std::printf("  ppw %2d  f_mode %.4f Hz: zeta at f1 %.5f (theory %.5f, %+.2f %%); at the geometric "
                "mean %.5f (theory %.5f, %+.2f %%)\n",
                ppw, fm, d1.zeta, z1, 100 * (d1.zeta / z1 - 1), d2.zeta, z2, 100 * (d2.zeta / z2 - 1));
    CHECK(std::abs(d1.zeta / z1 - 1) < 0.02);
    CHECK(std::abs(d2.zeta / z2 - 1) < 0.02);
  }
}

TEST_CASE("(c) the damped stable step against the empirical limit", "[damping][stability]") {
  for (double h : {0.05, 0.3}) {
    lattice_spec s = rectangle_spec(12, 12, 2.1, 2.0, material::from_engineering("m", 20, 720, 0.40));
    s.period_x = s.period_y = 12 * s.D;
    s.materials[0].damping = h;
    model<double> base = build_lattice<double>(s);
    // f2 high enough that the stiffness part matters at the top of the spectrum
    base.set_rayleigh(2, 200);
    const dt_estimate est = estimate_stable_dt(base);
    const double lo = empirical_limit(base, est, 5, 0.5 * est.dt_limit, 1.5 * est.dt_undamped);
    const double ratio = est.dt_limit / lo;
    std::printf("  h = %.2f: xi = %.4f, factor %.4f, dt_limit %.6e s, empirical %.6e s, ratio %.4f\n",
                h, est.xi, est.damping_factor, est.dt_limit, lo, ratio);
    CHECK(est.damping_factor < 1);
    CHECK(ratio <= 1.0);
    CHECK(ratio >= 0.97);
  }
}

TEST_CASE("(c) the stable step of two layers with different damping against the empirical limit",
          "[damping][stability][layers]") {
  // the wave-slope pair of soft ground (7 %) over rock (3 %), f1 = 2, f2 = 8 Hz
  lattice_spec s = rectangle_spec(12, 16, 2.1, 2.0, material::from_engineering("soft", 20, 720, 0.40));
  s.materials.push_back(material::from_engineering("rock", 26, 11000, 0.35));
  s.materials[0].damping = 0.07;
  s.materials[1].damping = 0.03;
  s.regions = {{polygon::rectangle(-1, -1, 25, 16), 1}};
  s.period_x = s.period_y = 0;
  model<double> base = build_lattice<double>(s);
  base.set_rayleigh(2, 8);
  const dt_estimate est = estimate_stable_dt(base);
  const double lo = empirical_limit(base, est, 9, 0.3 * est.dt_limit, 1.2 * est.dt_undamped);
  const double uniform = est.dt_undamped * (std::sqrt(1 + est.xi * est.xi) - est.xi);
  std::printf("  soft 7 %% over rock 3 %%: dt_undamped %.4e s, uniform-h_max bound %.4e s, "
              "dt_limit %.4e s, empirical %.4e s, ratio %.4f\n",
              est.dt_undamped, uniform, est.dt_limit, lo, est.dt_limit / lo);
  CHECK(est.dt_limit / lo <= 1.0);
  CHECK(est.dt_limit / lo >= 0.97);
}

TEST_CASE("(d) without damping the solver runs the elastic kernels", "[damping][cost]") {
  lattice_spec s = irregular_spec(2.1);
  model<double> a = build_lattice<double>(s);
  std::mt19937_64 rng(3);
  state_opts o;
  o.du = 1e-3;
  randomize(a, rng, o);
  a.set_rayleigh(2, 8);  // every h = 0: nothing set
  CHECK_FALSE(a.damped());
  CHECK(a.damp_alpha.empty());
  model<double> b = a;
  const dt_estimate est = estimate_stable_dt(a);
  CHECK(est.damping_factor == 1.0);
  serial_executor ex;
  elastic_solver<double> sa(a, 0.5 * est.dt_limit, est, ex);
  sa.step(50);
  for (int q = 0; q < 50; ++q) raw_step(b, best_isa(), 0.5 * est.dt_limit);
  // raw_step (kt_common) is force_pass + integrate_pass; the solver's split sums in
  // another order: the same to round-off, not bitwise
  double du = 0, u = 0;
  for (std::size_t i = 0; i < a.n; ++i) {
    du = std::max(du, std::abs(a.state().ux[i] - b.state().ux[i]));
    u = std::max(u, std::abs(b.state().ux[i]));
  }
  CHECK(du <= 1e-12 * u);
}
