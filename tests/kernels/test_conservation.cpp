// Conservation on a free body (12 x 12 particles, double, re = 2.1 D), run
// by the elastic solver undamped at 0.9 of the stable step for 10^5 steps:
//
//  * spinning (v = Omega x (r - c), omega = Omega; centrifugal strain ~1e-4)
//    and vibrating (smooth random displacement field, theta its continuum
//    rotation): total linear and angular momentum conserved to round-off,
//    relative 1e-12 of M vmax and M R vmax. For leapfrog with pair forces
//    whose moments cancel against the spin torques (method spec, Torque),
//    sum m r^n x v^{n-1/2} + I omega^{n-1/2} is invariant exactly, so any
//    drift is round-off;
//  * vibrating only: energy at integer steps with synchronised velocities
//    v_n = (v_{n-1/2} + v_{n+1/2}) / 2 bounded (leapfrog's O((w dt)^2)
//    oscillation of the non-shadow energy) and without linear trend (means of
//    the first and last 10 % of the run);
//  * the energy function is the potential of the restoring force at small
//    strain: directional derivative of total_energy against -f . y, for
//    Poisson 0.3 and for an auxetic Poisson -0.3 (lambda < 0, accepted by
//    material::from_engineering).
#include <catch2/catch.hpp>

#include "kt_common.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

using namespace kt;

namespace {

constexpr std::size_t n_steps = 100000;

// A smooth random field: cubic polynomials in xi, eta in [-1, 1], scaled so
// that max |u| = amp; theta = 1/2 (d uy/dx - d ux/dy).
struct smooth_field {
  double a[2][4][4] = {};  // component, power of xi, power of eta
  double scale = 1, cx = 0, cy = 0, half = 1;
  double comp(int c, double xi, double eta) const {
    double s = 0;
    for (int p = 0; p < 4; ++p)
      for (int q = 0; p + q < 4; ++q) s += a[c][p][q] * std::pow(xi, p) * std::pow(eta, q);
    return scale * s;
  }
  double dcomp(int c, double xi, double eta, int dir) const {  // d/dxi or d/deta
    double s = 0;
    for (int p = 0; p < 4; ++p)
      for (int q = 0; p + q < 4; ++q) {
        if (dir == 0 && p > 0) s += a[c][p][q] * p * std::pow(xi, p - 1) * std::pow(eta, q);
        if (dir == 1 && q > 0) s += a[c][p][q] * q * std::pow(xi, p) * std::pow(eta, q - 1);
      }
    return scale * s;
  }
};

template <class Real>
smooth_field make_field(const model<Real>& m, std::mt19937_64& rng, double amp) {
  smooth_field f;
  std::uniform_real_distribution<double> U(-1, 1);
  for (auto& c : f.a)
    for (auto& r : c)
      for (double& v : r) v = U(rng);
  f.a[0][0][0] = f.a[1][0][0] = 0;  // no rigid translation
  double xmin = 1e300, xmax = -1e300;
  for (std::size_t i = 0; i < m.n; ++i) {
    xmin = std::min({xmin, m.x0[i], m.y0[i]});
    xmax = std::max({xmax, m.x0[i], m.y0[i]});
  }
  f.cx = f.cy = 0.5 * (xmin + xmax);
  f.half = 0.5 * (xmax - xmin);
  double umax = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double xi = (m.x0[i] - f.cx) / f.half, eta = (m.y0[i] - f.cy) / f.half;
    umax = std::max({umax, std::abs(f.comp(0, xi, eta)), std::abs(f.comp(1, xi, eta))});
  }
  f.scale = amp / umax;
  return f;
}

template <class Real>
void set_field(model<Real>& m, const smooth_field& f) {
  for (std::size_t i = 0; i < m.n; ++i) {
    const double xi = (m.x0[i] - f.cx) / f.half, eta = (m.y0[i] - f.cy) / f.half;
    const double th = 0.5 * (f.dcomp(1, xi, eta, 0) - f.dcomp(0, xi, eta, 1)) / f.half;
    m.set_displacement(i, f.comp(0, xi, eta), f.comp(1, xi, eta), th);
  }
}

struct run_result {
  double dp_max = 0, dl_max = 0;  // momentum errors (absolute)
  double p_scale = 0, l_scale = 0;
  double e0 = 0, e_dev_max = 0, e_first = 0, e_last = 0;
  std::size_t samples = 0;
  double dt = 0, dt_limit = 0, theta_max = 0;
};

// Runs n steps; energy sampled every `every` steps at the integer level.
// at_rest: v^{-1/2} = -dt/2 a^0, so that the synchronised v^0 is zero (the
// initial energy is then the same for every dt).
run_result run(model<double>& m, double dt_factor, std::size_t n, std::size_t every,
               bool at_rest = false) {
  run_result r;
  const dt_estimate est = estimate_stable_dt(m);
  r.dt_limit = est.dt_limit;
  r.dt = dt_factor * est.dt_limit;
  serial_executor ex;
  elastic_solver<double> sol(m, r.dt, est, ex);
  if (at_rest) {
    forces_full(m, isa::scalar);
    for (std::size_t i = 0; i < m.n; ++i) {
      m.vx[i] = -0.5 * r.dt * m.fx[i] * m.inv_m[i];
      m.vy[i] = -0.5 * r.dt * m.fy[i] * m.inv_m[i];
      m.om[i] = -0.5 * r.dt * m.tq[i] * m.inv_i[i];
    }
  }
  double M = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    M += 1 / m.inv_m[i];
    cx += m.x0[i] / m.inv_m[i];
    cy += m.y0[i] / m.inv_m[i];
  }
  cx /= M;
  cy /= M;
  double vmax = 0, R = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    vmax = std::max(vmax, std::hypot(m.vx[i], m.vy[i]));
    R = std::max(R, std::hypot(m.x0[i] - cx, m.y0[i] - cy));
  }
  r.p_scale = M * vmax;
  r.l_scale = M * R * vmax;
  const momentum p0 = total_momentum(m);
  const std::size_t S = m.stride;
  avector<double> vx0(S), vy0(S), om0(S), vxs(S), vys(S), oms(S);
  std::vector<double> e;
  e.reserve(n / every + 1);
  for (std::size_t s = 0; s < n; ++s) {
    const bool sample = s % every == 0;
    if (sample) {
      vx0 = m.vx;
      vy0 = m.vy;
      om0 = m.om;
    }
    sol.step();
    const momentum p = total_momentum(m);
    r.dp_max = std::max({r.dp_max, std::abs(p.px - p0.px), std::abs(p.py - p0.py)});
    r.dl_max = std::max(r.dl_max, std::abs(p.lz - p0.lz));
    if (sample) {
      // level s: u^s is in the other buffer, v_s = (v^{s-1/2} + v^{s+1/2}) / 2
      for (std::size_t i = 0; i < S; ++i) {
        vxs[i] = 0.5 * (vx0[i] + m.vx[i]);
        vys[i] = 0.5 * (vy0[i] + m.vy[i]);
        oms[i] = 0.5 * (om0[i] + m.om[i]);
      }
      m.cur ^= 1;
      e.push_back(total_energy(m, vxs.data(), vys.data(), oms.data()).total());
      m.cur ^= 1;
    }
  }
  for (std::size_t i = 0; i < m.n; ++i) r.theta_max = std::max(r.theta_max, std::abs(m.state().th[i]));
  r.samples = e.size();
  r.e0 = e.front();
  for (double v : e) r.e_dev_max = std::max(r.e_dev_max, std::abs(v - r.e0));
  const std::size_t w = e.size() / 10;
  for (std::size_t k = 0; k < w; ++k) {
    r.e_first += e[k] / double(w);
    r.e_last += e[e.size() - w + k] / double(w);
  }
  return r;
}

model<double> body() { return build_lattice<double>(rectangle_spec(12, 12, 2.1)); }

}  // namespace

TEST_CASE("free spinning, vibrating body: momentum conserved to round-off", "[conservation][long]") {
  model<double> m = body();
  REQUIRE(m.n == 144);
  std::mt19937_64 rng(2718);
  const double amp = 1e-4 * m.D;
  set_field(m, make_field(m, rng, amp));
  const double vs = m.materials[0].vs();
  const double c = 6 * m.D, R = std::sqrt(2.0) * 5.5 * m.D;
  const double Omega = 0.01 * vs / R;  // vmax = 0.01 Vs: centrifugal strain ~1e-4
  for (std::size_t i = 0; i < m.n; ++i) {
    m.vx[i] = -Omega * (m.y0[i] + m.state().uy[i] - c);
    m.vy[i] = Omega * (m.x0[i] + m.state().ux[i] - c);
    m.om[i] = Omega;
  }
  const run_result r = run(m, 0.9, n_steps, 10);
  std::printf("spin + vibration: %zu steps of %.4g s (0.9 of dt_limit %.4g s), Omega = %.4g rad/s, final max |theta| = %.1f rad\n",
              n_steps, r.dt, r.dt_limit, Omega, r.theta_max);
  std::printf("  max |p - p0| = %.3g of M vmax, max |L - L0| = %.3g of M R vmax\n",
              r.dp_max / r.p_scale, r.dl_max / r.l_scale);
  std::printf("  energy: max |E - E0|/E0 = %.3g, (mean last 10%% - mean first 10%%)/E0 = %.3g\n",
              r.e_dev_max / r.e0, (r.e_last - r.e_first) / r.e0);
  CHECK(r.theta_max > 6.3);  // it has turned more than a full revolution
  // energy (dominated by the rotation): bounded, no trend
  CHECK(r.e_dev_max <= 5e-2 * r.e0);
  CHECK(std::abs(r.e_last - r.e_first) <= 1e-2 * r.e_dev_max);
  CHECK(r.dp_max <= 1e-12 * r.p_scale);
  CHECK(r.dl_max <= 1e-12 * r.l_scale);
}

// Leapfrog conserves a shadow energy; the energy at integer steps with the
// synchronised velocity oscillates about it by O((w dt)^2) and does not
// drift. The test checks: no trend (first vs last 10 % window), and that the
// oscillation is the integrator's, i.e. shrinks as dt^2 (same physical time
// at half the step: ratio 1/4 to leading order; a model energy error, such as
// a torque that is not the derivative of the bond energy, would not shrink).
TEST_CASE("free vibrating body: energy bounded, no drift", "[conservation][long]") {
  std::mt19937_64 rng(31415);
  model<double> m0 = body();
  const smooth_field f = make_field(m0, rng, 1e-4 * m0.D);
  model<double> m = m0;
  set_field(m, f);
  const run_result r = run(m, 0.9, n_steps, 5, true);
  model<double> h = m0;
  set_field(h, f);
  const run_result r2 = run(h, 0.45, 2 * n_steps, 10, true);
  const double dev = r.e_dev_max / r.e0, dev2 = r2.e_dev_max / r2.e0;
  const double drift = (r.e_last - r.e_first) / r.e0, drift2 = (r2.e_last - r2.e_first) / r2.e0;
  std::printf("vibration: %zu steps of %.4g s (0.9 of dt_limit), %zu energy samples, E0 = %.4g J/m\n",
              n_steps, r.dt, r.samples, r.e0);
  std::printf("  energy: max |E - E0|/E0 = %.3g, (mean last 10%% - mean first 10%%)/E0 = %.3g\n", dev,
              drift);
  std::printf("  same time at 0.45 of dt_limit (%zu steps): max |E - E0|/E0 = %.3g (ratio %.3f, dt^2 gives 0.25), drift %.3g\n",
              2 * n_steps, dev2, dev2 / dev, drift2);
  CHECK(std::abs(r.e0 - r2.e0) <= 1e-12 * r.e0);  // the same initial state
  CHECK(dev <= 5e-2);
  CHECK(dev2 / dev >= 0.15);
  CHECK(dev2 / dev <= 0.35);
  // no trend: the window means agree far below the oscillation amplitude
  CHECK(std::abs(drift) <= 1e-2 * dev);
  CHECK(std::abs(drift2) <= 1e-2 * dev2);
}

// E(u + h y) - E(u - h y) / (2 h) = -f . y (with f from the kernels), at a
// small random strain where the pressure term is conservative to O(strain).
// With the surface correction's factors too (the pressure force's
// a_ij p_i + a_ji p_j is the gradient of the pressure energy with a_ij in p_i,
// the pair term's f_ij w that of the bond energy).
TEST_CASE("total_energy is the potential of the restoring force", "[conservation][energy]") {
  for (surface_correction sc : {surface_correction::none, surface_correction::moment, surface_correction::volume})
  for (double nu : {0.3, -0.3}) {
    lattice_spec s = rectangle_spec(10, 9, 2.1, 1.0, material::from_engineering("m", 20, 100, nu));
    s.surface = sc;
    model<double> m = build_lattice<double>(s);
    REQUIRE(m.bond_factor.empty() == (sc == surface_correction::none));
    std::mt19937_64 rng(7);
    state_opts o;
    o.du = 1e-6;
    o.dth = 1e-6;
    randomize(m, rng, o);
    const auto s0 = m.state();
    std::vector<double> ux(s0.ux, s0.ux + m.n), uy(s0.uy, s0.uy + m.n), th(s0.th, s0.th + m.n);
    forces_full(m, isa::scalar);
    std::vector<double> fx(m.fx.begin(), m.fx.end()), fy(m.fy.begin(), m.fy.end()),
        tq(m.tq.begin(), m.tq.end());
    std::uniform_real_distribution<double> U(-1, 1);
    avector<double> zero(m.stride, 0.0);
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> yx(m.n), yy(m.n), yt(m.n);
      double work = 0, wscale = 0;
      for (std::size_t i = 0; i < m.n; ++i) {
        yx[i] = U(rng);
        yy[i] = U(rng);
        yt[i] = U(rng);
        work += fx[i] * yx[i] + fy[i] * yy[i] + tq[i] * yt[i];
        wscale += std::abs(fx[i] * yx[i]) + std::abs(fy[i] * yy[i]) + std::abs(tq[i] * yt[i]);
      }
      const double h = 1e-8;
      auto energy_at = [&](double sgn) {
        for (std::size_t i = 0; i < m.n; ++i)
          m.set_displacement(i, ux[i] + sgn * h * yx[i], uy[i] + sgn * h * yy[i],
                             th[i] + sgn * h * yt[i]);
        return total_energy(m, zero.data(), zero.data(), zero.data());
      };
      const energy ep = energy_at(1), em = energy_at(-1);
      const double dE = (ep.total() - em.total()) / (2 * h);
      INFO("Poisson " << nu << ": dE/dh = " << dE << ", -f.y = " << -work << " (pressure energy "
                      << ep.pressure << ", bond energy " << ep.bond << ")");
      std::printf("  surface %s Poisson %+.1f trial %d: dE/dh = %.6e, -f.y = %.6e, rel. diff %.2e\n",
                  to_string(sc), nu, trial, dE, -work, std::abs(dE + work) / wscale);
      CHECK(std::abs(dE + work) <= 1e-4 * wscale);
    }
  }
}
