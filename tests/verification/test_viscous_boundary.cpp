// The viscous (Lysmer) base, Eqs. 21-24.
//  (a) a plane P pulse and a plane S pulse travelling down a periodic column
//      of rock leave through the base: the energy left in the column after
//      the pulse has passed the base (the reflection) is below 2 % of the
//      initial energy (normal incidence), D = 2 m, for re = 2.1 D;
//  (b) under a static surface load q the dashpots alone let the column sink
//      at the steady speed q / (rho Vp) (they carry no static load: creep
//      without bound); holding the static reaction on the base particles
//      (viscous_boundary::fy) stops it: the base settles, and the column
//      takes the static compression q H / (lambda + 2 mu).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/solver.hpp"

using namespace mpsquake;

namespace {
const material rock = material::from_engineering("rock", 26, 11000, 0.35);

model<double> column(double D, int width, int rows) {
  lattice_spec s;
  s.D = D;
  s.domain = polygon::rectangle(0, 0, width * D, rows * D);
  s.period_x = width * D;
  s.materials = {rock};
  return build_lattice<double>(s);
}

std::vector<std::int32_t> top_row(const model<double>& m) {
  double ymax = -1e300;
  for (std::size_t i = 0; i < m.n; ++i) ymax = std::max(ymax, m.y0[i]);
  std::vector<std::int32_t> ids;
  for (std::size_t i = 0; i < m.n; ++i)
    if (m.y0[i] > ymax - 0.5 * m.D) ids.push_back(m.id[i]);
  return ids;
}

viscous_boundary base_of(const model<double>& m) {
  viscous_boundary vb;
  vb.ids = base_row(m);
  vb.rate_x = rock.vs() / m.D;
  vb.rate_y = rock.vp() / m.D;
  return vb;
}

double pulse_reflection(bool p_wave) {
  const double D = 2;
  const int rows = 300;
  model<double> m = column(D, 8, rows);
  const double V = p_wave ? rock.vp() : rock.vs();
  const double sigma = 10 * D, yc = 400;
  serial_executor ex;
  const dt_estimate est = estimate_stable_dt(m);
  const double dt = 0.9 * est.dt_limit;
  // downgoing pulse u = f(y + V t), f Gaussian; leapfrog velocity at -dt/2
  for (std::size_t i = 0; i < m.n; ++i) {
    const double y = m.y0[i];
    const double f = 1e-3 * std::exp(-std::pow((y - yc) / sigma, 2));
    const double yh = y - V * dt / 2;
    const double fp = 1e-3 * std::exp(-std::pow((yh - yc) / sigma, 2)) * (-2 * (yh - yc) / (sigma * sigma));
    // the S pulse carries the continuum rotation theta = -1/2 d(ux)/dy (and
    // its rate), else the particle rotation starts out of step with it
    const double df = 1e-3 * std::exp(-std::pow((y - yc) / sigma, 2)) * (-2 * (y - yc) / (sigma * sigma));
    const double fpp = 1e-3 * std::exp(-std::pow((yh - yc) / sigma, 2)) *
                       (4 * (yh - yc) * (yh - yc) / std::pow(sigma, 4) - 2 / (sigma * sigma));
    m.set_displacement(i, p_wave ? 0 : f, p_wave ? f : 0, p_wave ? 0 : -0.5 * df);
    (p_wave ? m.vy[i] : m.vx[i]) = V * fp;
    if (!p_wave) m.om[i] = -0.5 * V * fpp;
  }
  elastic_solver<double> s(m, dt, est, ex, {}, {base_of(m)});
  auto sync_energy = [&] {
    const avector<double> ax = m.vx, ay = m.vy, ao = m.om;
    model<double> c = m;
    elastic_solver<double> sc(c, dt, est, ex, {}, {base_of(c)});
    sc.step();
    avector<double> vx(m.stride), vy(m.stride), om(m.stride);
    for (std::size_t i = 0; i < m.stride; ++i) {
      vx[i] = 0.5 * (ax[i] + c.vx[i]);
      vy[i] = 0.5 * (ay[i] + c.vy[i]);
      om[i] = 0.5 * (ao[i] + c.om[i]);
    }
    return total_energy(m, vx.data(), vy.data(), om.data()).total();
  };
  const double e0 = sync_energy();
  const double t1 = 1.2 * (yc + 4 * sigma) / V;  // the whole pulse has reached the base
  s.step(std::size_t(t1 / dt));
  const double e1 = sync_energy();
  std::printf("  %s pulse (sigma = %.0f m, V = %.0f m/s): energy %.4e -> %.4e J/m after %.3f s: "
              "reflected %.3f %%\n",
              p_wave ? "P" : "S", sigma, V, e0, e1, t1, 100 * e1 / e0);
  return e1 / e0;
}
}  // namespace

TEST_CASE("(a) plane P and S pulses leave through the viscous base", "[boundary][reflection]") {
  CHECK(pulse_reflection(true) < 0.02);
  CHECK(pulse_reflection(false) < 0.02);
}

TEST_CASE("(b) static load on a viscous base: creep without the reaction, none with it",
          "[boundary][static]") {
  const double D = 2, q = 1e5;  // 100 kPa on the surface
  const int rows = 200, width = 8;
  const double H = rows * D;
  serial_executor ex;
  double creep_speed = 0, drift_with = 0, moved_without = 0, compression = 0;
  for (int with_reaction = 0; with_reaction < 2; ++with_reaction) {
    model<double> m = column(D, width, rows);
    const dt_estimate est = estimate_stable_dt(m);
    const double dt = 0.9 * est.dt_limit;
    viscous_boundary load;
    load.ids = top_row(m);
    load.fy.assign(load.ids.size(), -q * D);
    viscous_boundary base = base_of(m);
    if (with_reaction) base.fy.assign(base.ids.size(), q * D);
    const std::size_t b0 = std::size_t(m.index_of_id[std::size_t(base.ids[0])]);
    const std::size_t t0 = std::size_t(m.index_of_id[std::size_t(load.ids[0])]);
    elastic_solver<double> s(m, dt, est, ex, {}, {base, load});
    const double T = 1.0;
    std::printf("  %s reaction:   t (s)   base uy (m)   top - base uy (m)\n", with_reaction ? "with" : "without");
    double ub_half = 0, ub_end = 0, ub_08 = 0;
    for (int k = 1; k <= 10; ++k) {
      s.step(std::size_t(T / 10 / dt));
      const double ub = m.state().uy[b0], ut = m.state().uy[t0];
      std::printf("                 %5.2f  %12.5e  %12.5e\n", s.time(), ub, ut - ub);
      if (k == 5) ub_half = ub;
      if (k == 8) ub_08 = ub;
      if (k == 10) {
        ub_end = ub;
        if (with_reaction) compression = ut - ub;
      }
    }
    if (!with_reaction) {
      creep_speed = (ub_end - ub_08) / (0.2);
      moved_without = std::abs(ub_end - ub_half);
    } else {
      drift_with = std::abs(ub_end - ub_half);
    }
  }
  const double theory_speed = -q / (rock.rho * rock.vp());
  const double static_comp = -q * (H - D) / (rock.lambda + 2 * rock.mu);
  std::printf("  creep speed without the reaction %.5e m/s (q / (rho Vp) = %.5e); base drift with it "
              "%.3e m over 0.5 s (%.2e of the creep); compression %.5e m (static %.5e)\n",
              creep_speed, theory_speed, drift_with, drift_with / moved_without, compression,
              static_comp);
  CHECK(std::abs(creep_speed / theory_speed - 1) < 0.05);
  CHECK(drift_with < 0.01 * moved_without);
  CHECK(std::abs(compression / static_comp - 1) < 0.05);
}
