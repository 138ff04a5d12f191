// Invariants of the pair terms (method spec, "Kinematics of a bond" and
// "Forces"):
//  (a) each bond's force seen from its two ends is exactly opposite and its
//      torque exactly equal (two-particle systems, and every bond of a random
//      body in isolation); a random body's forces and torques balance;
//  (b) a rigid translation of a stress-free body gives exactly zero force; a
//      rigid rotation (small, 0.3, 90 and 180 degrees and more, about an
//      arbitrary centre, theta = alpha) gives zero force and torque to
//      round-off;
//  (c) a pre-strained body rotated rigidly: F' = R F and torque unchanged, to
//      round-off (this is what fails if the pressure force used r0 instead of
//      r_ij, or the torque were not objective).
// Round-off is measured against eps<Real> times the sum of |terms| of each
// particle (kt::scales_at), including |u| where u itself was rounded.
#include <catch2/catch.hpp>

#include "kt_common.hpp"

using namespace kt;

namespace {

// a == -b exactly; bitwise unless zero (a zero component of r0 is +0 in
// both rows, which changes no force: the forces themselves are compared).
template <class Real>
bool negated(Real a, Real b) {
  return a == -b && (a == Real(0) || same_bits(a, Real(-b)));
}

template <class Real>
model<Real> two_particles(double re, point2 a, point2 b) {
  std::vector<point2> pts{a, b};
  std::vector<int> mi{0, 1};
  return build_from_points<Real>(pts, mi, {soft(), stiff()}, 1.0, re);
}

// rotation of (x, y) by alpha
inline point2 rot(double a, double x, double y) {
  return {std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y};
}
// (R(alpha) - I) (x, y) without the cancellation of cos - 1 (= -2 sin^2(alpha/2)),
// so that a rigid displacement carries an error eps |u|, not eps |X|
inline point2 rot_minus_id(double a, double x, double y) {
  const double h = -2 * std::sin(0.5 * a) * std::sin(0.5 * a), s = std::sin(a);
  return {h * x - s * y, s * x + h * y};
}

template <class Real>
void two_particle_case(double re) {
  std::mt19937_64 rng(11 + unsigned(10 * re));
  std::uniform_real_distribution<double> U(-1, 1);
  std::size_t nonzero = 0, trials = 0;
  for (int t = 0; t < 300; ++t) {
    // a random bond inside re, random displacements and rotations (some large)
    const double len = 0.6 + (re - 0.7) * 0.5 * (U(rng) + 1), ang = 3.14159 * U(rng);
    model<Real> m = two_particles<Real>(re, {0.3, 0.1}, {0.3 + len * std::cos(ang), 0.1 + len * std::sin(ang)});
    REQUIRE(m.n == 2);
    REQUIRE(m.bond_count() == 1);
    for (std::size_t i = 0; i < 2; ++i) {
      const double th = (t % 3 == 0) ? 3.0 * U(rng) : 0.2 * U(rng);
      m.set_displacement(i, 0.05 * U(rng), 0.05 * U(rng), th);
    }
    for (isa k : available_isas()) {
      forces_full(m, k);
      INFO("isa " << isa_name(k) << " trial " << t << " fx " << m.fx[0] << " " << m.fx[1]);
      ++trials;
      nonzero += (m.fx[0] != 0 || m.fy[0] != 0) ? 1 : 0;
      REQUIRE(m.fx[0] == -m.fx[1]);
      REQUIRE(m.fy[0] == -m.fy[1]);
      REQUIRE(same_bits(m.tq[0], m.tq[1]));
      if (m.fx[0] != 0) REQUIRE(same_bits(m.fx[0], Real(-m.fx[1])));
      if (m.fy[0] != 0) REQUIRE(same_bits(m.fy[0], Real(-m.fy[1])));
      // swapping the two particles (index order) changes nothing by identity
      model<Real> s = m;
      const std::int32_t perm[2] = {1, 0};
      s.reorder(perm);
      forces_full(s, k);
      for (std::int32_t id = 0; id < 2; ++id) {
        const std::size_t a = std::size_t(m.index_of_id[std::size_t(id)]);
        const std::size_t b = std::size_t(s.index_of_id[std::size_t(id)]);
        REQUIRE(same_bits(m.fx[a], s.fx[b]));
        REQUIRE(same_bits(m.fy[a], s.fy[b]));
        REQUIRE(same_bits(m.tq[a], s.tq[b]));
        REQUIRE(same_bits(m.p[a], s.p[b]));
      }
    }
  }
  CHECK(nonzero == trials);  // the test saw real forces
}

// Every bond of a random body on its own: a one-slot table holding only the
// bond (i, j) in i's row and its mirror (j, i) in j's row, with the pressure
// of the whole body. f_i = -f_j exactly, t_i = t_j exactly. Also checks the
// mirror entries of the table itself (r0 negated bitwise, same 1/|r0|).
template <class Real>
void every_bond_case(double re, isa k) {
  model<Real> m = build_lattice<Real>(irregular_spec(re));
  std::mt19937_64 rng(3 + unsigned(10 * re));
  state_opts o;
  o.large_fraction = 0.3;
  randomize(m, rng, o);
  pressure_full(m, k);
  const std::size_t S = m.stride;
  avector<index_t<Real>> j1(S);
  avector<Real> r0x(S), r0y(S), ir0(S, Real(0.5 / re));  // w = max(re/(2 re) - 1, 0) = 0
  for (std::size_t i = 0; i < S; ++i) {
    j1[i] = index_t<Real>(i);
    r0x[i] = Real(re);
    r0y[i] = 0;
  }
  avector<Real> fx(S), fy(S), tq(S);
  std::size_t bonds = 0;
  for (std::size_t i = 0; i < m.n; ++i)
    for (int kk = 0; kk < m.slots; ++kk) {
      const std::size_t off = m.slot(kk, i);
      const std::size_t j = std::size_t(m.nbr[off]);
      if (j <= i) continue;  // j == i: no bond in this slot; j < i: seen from j
      // the mirror slot
      int km = -1;
      for (int q = 0; q < m.slots; ++q)
        if (std::size_t(m.nbr[m.slot(q, j)]) == i) {
          REQUIRE(km < 0);  // a bond appears once in each row
          km = q;
        }
      REQUIRE(km >= 0);
      if (m.lattice_layout) {  // the per-direction constants mirror as well
        REQUIRE(negated(m.lat_r0x[std::size_t(km)], m.lat_r0x[std::size_t(kk)]));
        REQUIRE(negated(m.lat_r0y[std::size_t(km)], m.lat_r0y[std::size_t(kk)]));
        REQUIRE(same_bits(m.lat_inv_r0[std::size_t(km)], m.lat_inv_r0[std::size_t(kk)]));
        REQUIRE(same_bits(m.r0x[off], m.lat_r0x[std::size_t(kk)]));
        REQUIRE(same_bits(m.r0y[off], m.lat_r0y[std::size_t(kk)]));
        REQUIRE(same_bits(m.inv_r0[off], m.lat_inv_r0[std::size_t(kk)]));
      }
      const std::size_t offm = m.slot(km, j);
      REQUIRE(negated(m.r0x[offm], m.r0x[off]));
      REQUIRE(negated(m.r0y[offm], m.r0y[off]));
      REQUIRE(same_bits(m.inv_r0[offm], m.inv_r0[off]));
      j1[i] = index_t<Real>(j);
      r0x[i] = m.r0x[off];
      r0y[i] = m.r0y[off];
      ir0[i] = m.inv_r0[off];
      j1[j] = index_t<Real>(i);
      r0x[j] = m.r0x[offm];
      r0y[j] = m.r0y[offm];
      ir0[j] = m.inv_r0[offm];
      const neighbour_view<Real> nv{S, 1, j1.data(), r0x.data(), r0y.data(), ir0.data()};
      // the batches holding i and j
      for (std::size_t b : {i / max_lanes * max_lanes, j / max_lanes * max_lanes})
        force_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), m.p.data(),
                         {fx.data(), fy.data(), tq.data()}, b, b + max_lanes);
      INFO("bond " << i << "-" << j << " isa " << isa_name(k));
      REQUIRE(fx[i] != Real(0));
      REQUIRE(fx[i] == -fx[j]);
      REQUIRE(fy[i] == -fy[j]);
      REQUIRE(same_bits(tq[i], tq[j]));
      // the solver's split: bond_pass (elastic part) + pressure_force_integrate_pass
      {
        avector<Real> p1(S), vx(m.vx), vy(m.vy), om(m.om), ux(S), uy(S), th(S), qs(S), qc(S);
        const force_view<Real> fv{fx.data(), fy.data(), tq.data()};
        for (std::size_t b : {i / max_lanes * max_lanes, j / max_lanes * max_lanes}) {
          bond_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), p1.data(), fv, b,
                          b + max_lanes);
          pressure_force_integrate_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(),
                                              m.p.data(), fv, {vx.data(), vy.data(), om.data()},
                                              {ux.data(), uy.data(), th.data(), qs.data(), qc.data()},
                                              step_params<Real>{Real(1e-6)}, fv, b, b + max_lanes);
        }
        REQUIRE(fx[i] == -fx[j]);
        REQUIRE(fy[i] == -fy[j]);
        REQUIRE(same_bits(tq[i], tq[j]));
      }
      ++bonds;
      // restore the padding entries
      for (std::size_t q : {i, j}) {
        j1[q] = index_t<Real>(q);
        r0x[q] = Real(re);
        r0y[q] = 0;
        ir0[q] = Real(0.5 / re);
      }
    }
  REQUIRE(bonds == m.bond_count());
}

// Sum of forces and of moments (r x f + torque) of a random body vanish to
// round-off: linear and angular momentum balance at the force level.
template <class Real>
void balance_case(double re) {
  model<Real> m = build_lattice<Real>(irregular_spec(re));
  std::mt19937_64 rng(5 + unsigned(10 * re));
  state_opts o;
  o.large_fraction = 0.3;
  randomize(m, rng, o);
  forces_full(m, best_isa());
  const auto s = m.state();
  double sx = 0, sy = 0, sm = 0, tolf = 0, tolm = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    const scales sc = scales_at(m, i, m.p.data());
    const double x = m.x0[i] + double(s.ux[i]), y = m.y0[i] + double(s.uy[i]);
    sx += double(m.fx[i]);
    sy += double(m.fy[i]);
    sm += x * double(m.fy[i]) - y * double(m.fx[i]) + double(m.tq[i]);
    const double ef = (m.slots + 8) * eps<Real>() * sc.f;
    tolf += ef;
    tolm += (std::abs(x) + std::abs(y)) * ef + (m.slots + 8) * eps<Real>() * sc.t;
  }
  std::printf("  %s re=%.1f: |sum f| = %.3g (bound %.3g), |sum r x f + t| = %.3g (bound %.3g)\n",
              sizeof(Real) == 8 ? "double" : "float ", re, std::hypot(sx, sy), tolf, std::abs(sm),
              tolm);
  CHECK(std::abs(sx) <= tolf);
  CHECK(std::abs(sy) <= tolf);
  CHECK(std::abs(sm) <= tolm);
}

// Sets a rigid motion: translation (tx, ty), rotation alpha about c.
template <class Real>
void set_rigid(model<Real>& m, double alpha, point2 c, double tx, double ty) {
  const double a = double(Real(alpha));  // the angle the kernels will see
  for (std::size_t i = 0; i < m.n; ++i) {
    const point2 r = rot_minus_id(a, m.x0[i] - c.x, m.y0[i] - c.y);  // R (X - c) + c - X
    m.set_displacement(i, r.x + tx, r.y + ty, a);
  }
}

struct zero_stats {
  double fmax = 0, tmax = 0, pmax = 0;  // max |value| / round-off bound
  bool exact = true;
};

template <class Real>
zero_stats check_zero(const model<Real>& m) {
  zero_stats z;
  for (std::size_t i = 0; i < m.n; ++i) {
    const scales sc = scales_at(m, i, m.p.data(), true);
    const double b = (m.slots + 8) * eps<Real>();
    z.fmax = std::max({z.fmax, std::abs(double(m.fx[i])) / (b * sc.f),
                       std::abs(double(m.fy[i])) / (b * sc.f)});
    z.tmax = std::max(z.tmax, std::abs(double(m.tq[i])) / (b * sc.t));
    z.pmax = std::max(z.pmax, std::abs(double(m.p[i])) / (b * sc.p));
    z.exact = z.exact && m.fx[i] == 0 && m.fy[i] == 0 && m.tq[i] == 0;
    INFO("particle " << i << " f " << m.fx[i] << " " << m.fy[i] << " t " << m.tq[i] << " p "
                     << m.p[i] << " scales " << sc.f << " " << sc.t << " " << sc.p);
    REQUIRE(std::abs(double(m.fx[i])) <= b * sc.f);
    REQUIRE(std::abs(double(m.fy[i])) <= b * sc.f);
    REQUIRE(std::abs(double(m.tq[i])) <= b * sc.t);
    REQUIRE(std::abs(double(m.p[i])) <= b * sc.p);
  }
  return z;
}

template <class Real>
void rigid_case(double re) {
  model<Real> m = build_lattice<Real>(irregular_spec(re));
  const double fu = force_unit(m);
  // translation: exactly zero (u_j - u_i = 0 exactly, theta = 0)
  for (auto [tx, ty] : {std::pair{0.37, -1.2}, {1e3, 2e3}, {-1e-7, 3e-9}}) {
    set_rigid(m, 0.0, {0, 0}, tx, ty);
    for (isa k : available_isas()) {
      forces_full(m, k);
      for (std::size_t i = 0; i < m.n; ++i) {
        INFO("translation (" << tx << ", " << ty << "), isa " << isa_name(k) << ", particle " << i);
        REQUIRE(m.p[i] == 0);
        REQUIRE(m.fx[i] == 0);
        REQUIRE(m.fy[i] == 0);
        REQUIRE(m.tq[i] == 0);
      }
    }
  }
  // rotation about the origin and about an arbitrary centre, with a translation
  const double pi = std::numbers::pi;
  for (double alpha : {1e-3, -0.3, pi / 2, pi, -pi / 2, 2.5, 3 * pi / 2, 2 * pi}) {
    for (auto [c, t] : {std::pair{point2{0, 0}, point2{0, 0}}, {point2{3.7, -2.2}, point2{0.4, 1.3}}}) {
      set_rigid(m, alpha, c, t.x, t.y);
      forces_full(m, best_isa());
      const zero_stats z = check_zero(m);
      double fmax = 0;
      for (std::size_t i = 0; i < m.n; ++i)
        fmax = std::max({fmax, std::abs(double(m.fx[i])), std::abs(double(m.fy[i]))});
      std::printf("  %s re=%.1f rotation %+.4f about (%.1f, %.1f): max |f| = %.2g K D, |f| <= %.2f, |t| <= %.2f, |p| <= %.2f of the bound%s\n",
                  sizeof(Real) == 8 ? "double" : "float ", re, alpha, c.x, c.y, fmax / fu, z.fmax,
                  z.tmax, z.pmax, z.exact ? " (exactly zero)" : "");
    }
  }
}

// Pre-strained body, rotated rigidly by alpha about c: F' = R F, t' = t, p' = p.
template <class Real>
void objectivity_case(double re) {
  model<Real> m = build_lattice<Real>(irregular_spec(re));
  std::mt19937_64 rng(17 + unsigned(10 * re));
  std::uniform_real_distribution<double> U(-1, 1);
  const double G[2][2] = {{1e-3, 4e-4}, {-2e-4, -6e-4}};
  const double w = 0.5 * (G[1][0] - G[0][1]);
  for (std::size_t i = 0; i < m.n; ++i) {
    const double x = m.x0[i] - 8, y = m.y0[i] - 7;
    m.set_displacement(i, G[0][0] * x + G[0][1] * y + 1e-4 * U(rng),
                       G[1][0] * x + G[1][1] * y + 1e-4 * U(rng), w + 1e-4 * U(rng));
  }
  const isa k = best_isa();
  forces_full(m, k);
  const model<Real> base = m;
  std::vector<scales> sc0(m.n);
  double fmag = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    sc0[i] = scales_at(base, i, base.p.data(), true);
    fmag = std::max(fmag, std::hypot(double(m.fx[i]), double(m.fy[i])));
  }
  REQUIRE(fmag > 1e-4 * force_unit(m));  // the body is really stressed
  const double pi = std::numbers::pi;
  for (double alpha : {0.3, pi / 2, pi, -2.0}) {
    const point2 c{-4.1, 5.3};
    const double a = double(Real(alpha));
    const auto s0 = base.state();
    model<Real> r = base;
    for (std::size_t i = 0; i < m.n; ++i) {
      // u' = R (X + u - c) + c - X = (R - I)(X - c) + R u
      const point2 q = rot_minus_id(a, m.x0[i] - c.x, m.y0[i] - c.y);
      const point2 ru = rot(a, double(s0.ux[i]), double(s0.uy[i]));
      r.set_displacement(i, q.x + ru.x, q.y + ru.y, double(s0.th[i]) + a);
    }
    forces_full(r, k);
    double ef = 0, et = 0, ep = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      const scales sc1 = scales_at(r, i, r.p.data(), true);
      const double b = (m.slots + 8) * eps<Real>();
      const point2 RF = rot(a, double(base.fx[i]), double(base.fy[i]));
      const double dfx = std::abs(double(r.fx[i]) - RF.x), dfy = std::abs(double(r.fy[i]) - RF.y);
      const double dt = std::abs(double(r.tq[i]) - double(base.tq[i]));
      const double dp = std::abs(double(r.p[i]) - double(base.p[i]));
      const double bf = b * (sc0[i].f + sc1.f), bt = b * (sc0[i].t + sc1.t), bp = b * (sc0[i].p + sc1.p);
      ef = std::max(ef, std::max(dfx, dfy) / bf);
      et = std::max(et, dt / bt);
      ep = std::max(ep, dp / bp);
      INFO("alpha " << alpha << " particle " << i << ": F' = (" << r.fx[i] << ", " << r.fy[i]
                    << "), R F = (" << RF.x << ", " << RF.y << "), t' " << r.tq[i] << " t "
                    << base.tq[i]);
      REQUIRE(dfx <= bf);
      REQUIRE(dfy <= bf);
      REQUIRE(dt <= bt);
      REQUIRE(dp <= bp);
    }
    std::printf("  %s re=%.1f pre-strained, rotated %+.4f: |F' - R F| <= %.3f, |t' - t| <= %.3f, |p' - p| <= %.3f of the round-off bound\n",
                sizeof(Real) == 8 ? "double" : "float ", re, alpha, ef, et, ep);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("(a) a bond's two ends: exactly opposite forces, equal torques",
                   "[invariants][pair]", float, double) {
  SECTION("two particles, re = 2.1 D") { two_particle_case<TestType>(2.1); }
  SECTION("two particles, re = 3.1 D") { two_particle_case<TestType>(3.1); }
  SECTION("every bond of a random body") {
    for (double re : {2.1, 3.1})
      for (isa k : available_isas()) every_bond_case<TestType>(re, k);
  }
  SECTION("force and moment balance of a random body") {
    balance_case<TestType>(2.1);
    balance_case<TestType>(3.1);
  }
}

TEMPLATE_TEST_CASE("(b) rigid motions of a stress-free body give no force",
                   "[invariants][rigid]", float, double) {
  SECTION("re = 2.1 D") { rigid_case<TestType>(2.1); }
  SECTION("re = 3.1 D") { rigid_case<TestType>(3.1); }
}

TEMPLATE_TEST_CASE("(c) a rigidly rotated pre-strained body: F' = R F, same torque",
                   "[invariants][objectivity]", float, double) {
  SECTION("re = 2.1 D") { objectivity_case<TestType>(2.1); }
  SECTION("re = 3.1 D") { objectivity_case<TestType>(3.1); }
}

