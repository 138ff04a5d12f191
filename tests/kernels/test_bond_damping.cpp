// The bond form of the stiffness-proportional Rayleigh damping
// (rayleigh.form = "bond", model.hpp rayleigh_form): C_K = K_beta, the
// stiffness matrix of the same model with every particle's moduli scaled by
// beta_i = a2 h_i.
//  (a) the bond-form kernels equal their scalar twin bit for bit on every
//      instruction set and both neighbour layouts, and leave p and f bitwise
//      those of the undamped bond pass;
//  (b) K_beta is symmetric and positive semi-definite (x^T K_beta y =
//      y^T K_beta x, y^T K_beta y >= 0), where the paper's H K is not
//      symmetric at a jump of h (the check can fail);
//  (c) free vibration of a body of two materials (h 20 % and 2 %) loses
//      energy at every sample; with the sign of the damping flipped it gains
//      (the check can fail);
//  (d) with one h for every particle the bond form equals the particle form
//      to round-off (K_beta = beta K in exact arithmetic; the sums are
//      rounded in another order);
//  (e) the damped stable step of the bond form against the empirical limit;
//  (f) bitwise the same state for 1 and 2 threads;
//  (g) the fast tiles (model::damp_full: the particle form's arithmetic,
//      exact there) against every tile full: a layered body with a jump of
//      h agrees to round-off over hundreds of steps, and the fraction of
//      full tiles is strictly between 0 and 1 (0 for one h: then the bond
//      form is bitwise the particle form, (d));
//  (h) the solver with both kinds of tiles: bitwise the same state and
//      g_prev on every instruction set and for 1 and 2 threads.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "kt_common.hpp"
#include "mpsquake/diagnostics.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

using namespace kt;

namespace {

// two materials with a jump of h (and of mu) along a diagonal
model<double> two_h_body(double h_soft, double h_stiff, rayleigh_form form, double f2 = 8) {
  lattice_spec s = irregular_spec(2.1, 2.0);
  s.materials[0].damping = h_soft;
  s.materials[1].damping = h_stiff;
  model<double> m = build_lattice<double>(s);
  m.set_rayleigh(2, f2, form);
  return m;
}

template <class Real>
void bond_twins(layout lay) {
  model<Real> m = build_lattice<Real>(irregular_spec(2.1));
  std::mt19937_64 rng(41);
  state_opts o;
  o.du = 0.02;
  o.v = 0.5;
  o.om = 3;
  randomize(m, rng, o);
  m.materials[0].damping = 0.07;
  m.materials[1].damping = 0.02;
  m.set_rayleigh(2, 8, rayleigh_form::bond);
  REQUIRE(m.bond_damped());
  // both kinds of tiles (fast and full), so both bodies are compared
  REQUIRE(m.bond_full_fraction() > 0);
  REQUIRE(m.bond_full_fraction() < 1);
  const auto nv = view_of(m, lay);
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  const step_params<Real> sp{Real(2e-4)};
  struct result {
    avector<Real> p, f, pb, g, prev, v;
  };
  auto run = [&](isa k) {
    const std::size_t S = m.stride;
    model<Real> c = m;  // fresh velocities and prev
    for (std::size_t i = 0; i < m.n; ++i) c.gx_prev[i] = Real(0.01 * double(i));
    avector<Real> p(S), fx(S), fy(S), tq(S);
    const damping_view<Real> d = c.damping();
    bond_damped_pass<Real>(k, nv, mv, sv, pc, p.data(), {fx.data(), fy.data(), tq.data()}, d, 0, S);
    result r;
    r.p = p;
    r.f = fx;
    r.pb = c.damp_p;
    r.g = c.damp_fx;
    avector<Real> q(S), gx(S), gy(S), gt(S);
    bond_pass<Real>(k, nv, mv, sv, pc, q.data(), {gx.data(), gy.data(), gt.data()}, 0, S);
    for (std::size_t i = 0; i < S; ++i) {  // the undamped bond pass, bitwise
      REQUIRE(same_bits(q[i], p[i]));
      REQUIRE(same_bits(gx[i], fx[i]));
      REQUIRE(same_bits(gt[i], tq[i]));
    }
    pressure_force_integrate_bond_damped_pass<Real>(k, nv, mv, sv, pc, p.data(),
                                                    {fx.data(), fy.data(), tq.data()}, d,
                                                    c.velocities(), c.next_state(), sp, 0, S);
    r.prev = c.gx_prev;
    r.v = c.vy;
    r.v.insert(r.v.end(), c.om.begin(), c.om.end());
    return r;
  };
  const result ref = run(isa::scalar);
  double gmax = 0;
  for (std::size_t i = 0; i < m.n; ++i) gmax = std::max(gmax, std::abs(double(ref.g[i])));
  CHECK(gmax > 0);
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k) << ", layout " << layout_name(lay));
    const result r = run(k);
    for (auto [a, b] : {std::pair{&ref.p, &r.p}, {&ref.f, &r.f}, {&ref.pb, &r.pb}, {&ref.g, &r.g},
                        {&ref.prev, &r.prev}, {&ref.v, &r.v}})
      for (std::size_t i = 0; i < a->size(); ++i) REQUIRE(same_bits((*a)[i], (*b)[i]));
  }
}

// x^T C y for the stiffness damping of m, C = K_beta (bond) or B K (particle),
// by differences of the restoring force about u = 0
struct damping_form_probe {
  model<double> m;
  std::vector<double> apply(const std::vector<double>& y) {
    const double eps = 1e-6;
    for (std::size_t i = 0; i < m.n; ++i)
      m.set_displacement(i, eps * y[3 * i], eps * y[3 * i + 1], eps * y[3 * i + 2]);
    const bool bond = m.bond_damped();
    const auto mv = bond ? m.damping_material() : m.material_data();
    pressure_pass<double>(isa::scalar, m.neighbours(), mv, m.state(), m.coeffs(), m.p.data(), 0, m.stride);
    force_pass<double>(isa::scalar, m.neighbours(), mv, m.state(), m.coeffs(), m.p.data(), m.forces(),
                       0, m.stride);
    std::vector<double> out(3 * m.n);
    for (std::size_t i = 0; i < m.n; ++i) {
      const double b = bond ? 1.0 : m.damp_beta[i];  // particle form: the row scaled by beta_i
      out[3 * i] = -b * m.fx[i] / eps;
      out[3 * i + 1] = -b * m.fy[i] / eps;
      out[3 * i + 2] = -b * m.tq[i] / eps;
    }
    return out;
  }
  static double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t d = 0; d < a.size(); ++d) s += a[d] * b[d];
    return s;
  }
};

// the mechanical energy after each of `samples` blocks of `steps` steps
std::vector<double> free_vibration(model<double> m, double sign, int samples, int steps) {
  for (std::size_t i = 0; i < m.n; ++i)
    m.set_displacement(i, 1e-3 * std::sin(0.3 * m.x0[i]) * std::cos(0.2 * m.y0[i]),
                       1e-3 * std::cos(0.25 * m.x0[i]), 0);
  // the stable step of the model as set (estimate_stable_dt reads beta)
  const dt_estimate est = estimate_stable_dt(m);
  // the damping model and beta (the fast tiles' particle-form arithmetic
  // uses beta_i) scaled alike; the tiles do not change
  for (auto* a : {&m.damp_mu, &m.damp_lam, &m.damp_beta})
    for (auto& x : *a) x *= sign;
  for (auto& x : m.damp_alpha) x = 0;  // the stiffness part alone
  serial_executor ex;
  elastic_solver<double> sol(m, 0.5 * est.dt_limit, est, ex);
  std::vector<double> e;
  for (int q = 0; q < samples; ++q) {
    sol.step(std::size_t(steps));
    // the energy at u^n with the synchronous velocity (v^{n-1/2} + v^{n+1/2}) / 2
    const model<double> at_n = m;
    sol.step(1);
    avector<double> vx(m.stride), vy(m.stride), om(m.stride);
    for (std::size_t i = 0; i < m.stride; ++i) {
      vx[i] = 0.5 * (at_n.vx[i] + m.vx[i]);
      vy[i] = 0.5 * (at_n.vy[i] + m.vy[i]);
      om[i] = 0.5 * (at_n.om[i] + m.om[i]);
    }
    e.push_back(total_energy(at_n, vx.data(), vy.data(), om.data()).total());
  }
  return e;
}

}  // namespace

TEMPLATE_TEST_CASE("(a) bond-form kernels equal their scalar twin", "[bond_damping][twins]", float,
                   double) {
  bond_twins<TestType>(layout::model_default);
  bond_twins<TestType>(layout::general);
}

TEST_CASE("(b) the bond form's damping matrix is symmetric and positive semi-definite",
          "[bond_damping][spd]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  damping_form_probe bond{two_h_body(0.2, 0.02, rayleigh_form::bond)};
  damping_form_probe part{two_h_body(0.2, 0.02, rayleigh_form::particle)};
  const std::size_t N = 3 * bond.m.n;
  double worst_sym = 0, worst_sym_particle = 0, min_q = 1e300;
  for (int t = 0; t < 10; ++t) {
    std::vector<double> x(N), y(N);
    for (auto& a : x) a = U(rng);
    for (auto& a : y) a = U(rng);
    const auto cx = bond.apply(x), cy = bond.apply(y);
    const double xy = damping_form_probe::dot(x, cy), yx = damping_form_probe::dot(y, cx);
    worst_sym = std::max(worst_sym, std::abs(xy - yx) / std::sqrt(damping_form_probe::dot(x, cx) *
                                                                   damping_form_probe::dot(y, cy)));
    min_q = std::min({min_q, damping_form_probe::dot(x, cx), damping_form_probe::dot(y, cy)});
    const auto px = part.apply(x), py = part.apply(y);
    worst_sym_particle = std::max(
        worst_sym_particle,
        std::abs(damping_form_probe::dot(x, py) - damping_form_probe::dot(y, px)) /
            std::sqrt(std::abs(damping_form_probe::dot(x, px) * damping_form_probe::dot(y, py))));
  }
  std::printf("  asymmetry |x'Cy - y'Cx| / sqrt(x'Cx y'Cy): bond %.2e, particle %.2e; min y'Cy %.3e\n",
              worst_sym, worst_sym_particle, min_q);
  CHECK(worst_sym < 1e-6);
  CHECK(min_q > 0);
  CHECK(worst_sym_particle > 1e-3);  // the paper's H K is not symmetric here
}

TEST_CASE("(c) free vibration with the bond form loses energy at every sample",
          "[bond_damping][energy]") {
  const model<double> m = two_h_body(0.2, 0.02, rayleigh_form::bond, 40);
  const std::vector<double> e = free_vibration(m, 1, 30, 20);
  bool monotone = true;
  for (std::size_t q = 1; q < e.size(); ++q) monotone = monotone && e[q] < e[q - 1];
  std::printf("  energy %.4e -> %.4e over %zu samples\n", e.front(), e.back(), e.size());
  CHECK(monotone);
  CHECK(e.back() < 0.8 * e.front());
  // the same body with the damping's sign flipped gains energy: the check can fail
  const std::vector<double> g = free_vibration(m, -0.2, 30, 20);
  CHECK(g.back() > g.front());
}

TEST_CASE("(d) one h for every particle: the bond form is the particle form to round-off",
          "[bond_damping][uniform]") {
  auto body = [](rayleigh_form form, double pert, bool all_full = false) {
    lattice_spec s = irregular_spec(2.1, 2.0);
    for (auto& mt : s.materials) mt.damping = 0.05;
    model<double> m = build_lattice<double>(s);
    m.bond_all_full = all_full;
    m.set_rayleigh(2, 40, form);
    std::mt19937_64 rng(9);
    state_opts o;
    o.du = 1e-4;
    o.dth = 1e-4;
    randomize(m, rng, o);
    if (pert != 0)  // one displacement moved by a few ulp: the growth of round-off
      m.set_displacement(7, m.state().ux[7] * (1 + pert), m.state().uy[7], m.state().th[7]);
    return m;
  };
  const dt_estimate ea = estimate_stable_dt(body(rayleigh_form::particle, 0));
  const dt_estimate eb = estimate_stable_dt(body(rayleigh_form::bond, 0));
  auto run = [&](rayleigh_form form, double pert, bool all_full = false) {
    model<double> m = body(form, pert, all_full);
    serial_executor ex;
    elastic_solver<double> sol(m, 0.5 * ea.dt_limit, ea, ex);  // the same dt for both
    sol.step(400);
    return m;
  };
  auto diff = [](const model<double>& a, const model<double>& b) {
    double du = 0, u = 0;
    for (std::size_t i = 0; i < a.n; ++i) {
      du = std::max({du, std::abs(a.state().ux[i] - b.state().ux[i]),
                     std::abs(a.state().uy[i] - b.state().uy[i])});
      u = std::max({u, std::abs(a.state().ux[i]), std::abs(a.state().uy[i])});
    }
    return du / u;
  };
  const model<double> a = run(rayleigh_form::particle, 0);
  // every tile full: the bond form's own arithmetic, to round-off
  const double d_bond = diff(a, run(rayleigh_form::bond, 0, true));
  const double d_ulp = diff(a, run(rayleigh_form::particle, 4e-16));
  std::printf("  uniform h, 400 steps: max |u_bond - u_particle| / max |u| = %.2e (a 4e-16 change of one "
              "u in the particle form: %.2e); dt_limit %.9e / %.9e s\n",
              d_bond, d_ulp, eb.dt_limit, ea.dt_limit);
  CHECK(d_bond > 0);  // another sum order: not bitwise
  CHECK(d_bond <= 1e-11);
  // with the fast tiles (all of them here) it is the particle form's
  // arithmetic: bitwise the same state
  const model<double> fast = run(rayleigh_form::bond, 0);
  CHECK(fast.bond_damped());
  CHECK(fast.bond_full_fraction() == 0);
  CHECK(body(rayleigh_form::bond, 0, true).bond_full_fraction() == 1);
  CHECK(state_hash(fast) == state_hash(a));
  CHECK(std::abs(eb.dt_limit / ea.dt_limit - 1) < 1e-4);
}

TEST_CASE("(e) the bond form's stable step against the empirical limit", "[bond_damping][stability]") {
  for (double f2 : {8.0, 200.0}) {
    model<double> base = two_h_body(0.3, 0.02, rayleigh_form::bond, f2);
    const dt_estimate est = estimate_stable_dt(base);
    std::mt19937_64 rng(5);
    state_opts o;
    o.du = 1e-6;
    o.dth = 1e-6;
    randomize(base, rng, o);
    auto stable = [&](double dt) {
      model<double> m = base;
      serial_executor ex;
      dt_estimate loose = est;
      loose.dt_limit = 1e9;
      elastic_solver<double> sol(m, dt, loose, ex);
      for (int q = 0; q < 300; ++q) {
        sol.step(10);
        double a = 0;
        for (std::size_t i = 0; i < m.n; ++i)
          a = std::max({a, std::abs(m.state().ux[i]), std::abs(m.state().uy[i])});
        if (!(a <= 1e-3 * m.D)) return false;
      }
      return true;
    };
    double lo = 0.5 * est.dt_limit, hi = 1.5 * est.dt_undamped;
    REQUIRE(stable(lo));
    REQUIRE_FALSE(stable(hi));
    for (int q = 0; q < 12; ++q) {
      const double mid = 0.5 * (lo + hi);
      (stable(mid) ? lo : hi) = mid;
    }
    std::printf("  f2 = %.0f Hz: dt_undamped %.4e s, dt_limit %.4e s (factor %.4f), empirical %.4e s, "
                "ratio %.4f\n",
                f2, est.dt_undamped, est.dt_limit, est.damping_factor, lo, est.dt_limit / lo);
    CHECK(est.dt_limit / lo <= 1.0);
    CHECK(est.dt_limit / lo >= 0.95);
  }
}

TEST_CASE("(f) the bond form: the same bits for 1 and 2 threads", "[bond_damping][determinism]") {
  std::uint64_t h[2] = {0, 0};
  for (unsigned t : {1u, 2u}) {
    model<double> m = two_h_body(0.1, 0.02, rayleigh_form::bond);
    std::mt19937_64 rng(2);
    state_opts o;
    o.du = 1e-4;
    randomize(m, rng, o);
    const dt_estimate est = estimate_stable_dt(m);
    tbb_executor ex(t);
    solver_options so;
    so.grain = 16;
    elastic_solver<double> sol(m, 0.5 * est.dt_limit, est, ex, so);
    sol.step(200);
    h[t - 1] = state_hash(m);
  }
  CHECK(h[0] == h[1]);
}

namespace {
// A rectangle of two layers, h 10 % above y = 10 D and 2 % below (and
// another mu), in rows order: full tiles only in the band about the jump.
model<double> layered_body(bool all_full, particle_order order = particle_order::rows) {
  lattice_spec s = rectangle_spec(48, 24, 2.1, 1.0);
  s.materials = {soft(), stiff()};
  s.materials[0].damping = 0.10;
  s.materials[1].damping = 0.02;
  s.regions = {{polygon::rectangle(-1, -1, 50, 10), 1}};
  s.order = order;
  model<double> m = build_lattice<double>(s);
  m.bond_all_full = all_full;
  m.set_rayleigh(2, 40, rayleigh_form::bond);
  std::mt19937_64 rng(13);
  state_opts o;
  o.du = 1e-4;
  o.dth = 1e-4;
  o.v = 0.01;
  randomize(m, rng, o);
  return m;
}
}  // namespace

TEST_CASE("(g) the fast tiles against every tile full: a layered body to round-off",
          "[bond_damping][fast]") {
  for (particle_order order : {particle_order::rows, particle_order::morton}) {
    const model<double> m0 = layered_body(false, order);
    const double frac = m0.bond_full_fraction();
    // rows order: 3 tiles of 16 per row of 48, the band of rows within re
    // of the jump (2 each side) full: 12 of 72 tiles; Morton: wider
    std::printf("  layered body (%s): %zu particles, full tiles %.3f\n",
                order == particle_order::rows ? "rows" : "morton", m0.n, frac);
    CHECK(frac > 0.1);
    CHECK(frac < 0.5);
    // fast tiles of both kinds: with p_beta for a full neighbour, and without
    std::size_t kinds[3] = {0, 0, 0};
    for (std::size_t t = 0; t < (m0.n + max_lanes - 1) / max_lanes; ++t) ++kinds[m0.damp_full[t] % 3];
    CHECK(kinds[tile_fast] > 0);
    CHECK(kinds[tile_fast_pbeta] > 0);
    CHECK(double(kinds[tile_full]) == frac * double(kinds[0] + kinds[1] + kinds[2]));
    REQUIRE(layered_body(true, order).bond_full_fraction() == 1);
    const dt_estimate est = estimate_stable_dt(m0);
    auto run = [&](bool all_full) {
      model<double> m = layered_body(all_full, order);
      serial_executor ex;
      elastic_solver<double> sol(m, 0.5 * est.dt_limit, est, ex);
      sol.step(600);
      return m;
    };
    const model<double> fast = run(false), full = run(true);
    double du = 0, u = 0, dv = 0, v = 0;
    for (std::size_t i = 0; i < fast.n; ++i) {
      du = std::max({du, std::abs(fast.state().ux[i] - full.state().ux[i]),
                     std::abs(fast.state().uy[i] - full.state().uy[i])});
      u = std::max({u, std::abs(full.state().ux[i]), std::abs(full.state().uy[i])});
      dv = std::max({dv, std::abs(fast.vx[i] - full.vx[i]), std::abs(fast.vy[i] - full.vy[i])});
      v = std::max({v, std::abs(full.vx[i]), std::abs(full.vy[i])});
    }
    std::printf("  600 steps: max |u_fast - u_full| / max |u| = %.2e, velocities %.2e\n", du / u,
                dv / v);
    CHECK(du > 0);  // the fast tiles really ran another arithmetic
    CHECK(du <= 1e-12 * u);
    CHECK(dv <= 1e-12 * v);
  }
}

template <class Real>
void fast_tile_twins() {
  auto hash_of = [](const model<Real>& m) {
    std::uint64_t h = state_hash(m);
    for (const auto* a : {&m.gx_prev, &m.gy_prev, &m.gt_prev})
      for (Real x : *a) {
        uint_of<Real> b;
        std::memcpy(&b, &x, sizeof b);
        h = (h ^ std::uint64_t(b)) * 1099511628211ull;
      }
    return h;
  };
  const model<Real> m0 = convert<Real>(layered_body(false, particle_order::morton));
  REQUIRE(m0.bond_full_fraction() > 0);
  REQUIRE(m0.bond_full_fraction() < 1);
  const dt_estimate est = estimate_stable_dt(m0);
  std::uint64_t ref = 0;
  for (isa k : available_isas())
    for (unsigned t : {1u, 2u}) {
      INFO("isa " << isa_name(k) << ", threads " << t);
      model<Real> m = m0;
      tbb_executor ex(t);
      solver_options so;
      so.grain = 16;
      so.kernels = k;
      elastic_solver<Real> sol(m, 0.5 * est.dt_limit, est, ex, so);
      sol.step(150);
      REQUIRE(m.bond_full_fraction() == m0.bond_full_fraction());
      const std::uint64_t h = hash_of(m);
      if (k == isa::scalar && t == 1) ref = h;
      CHECK(h == ref);
    }
}

TEMPLATE_TEST_CASE("(h) the solver with fast and full tiles: the same bits on every isa and thread count",
                   "[bond_damping][twins][determinism]", float, double) {
  fast_tile_twins<TestType>();
}
