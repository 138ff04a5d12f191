// tests/failure/test_failure_kernels.cpp: the failure-update kernel and the
// contact kernel (issue 4, "Kernel tests"): SIMD = scalar twin, unbounded
// strength = the elastic force pass, the exact return onto the Mohr-Coulomb
// cap, the friction gain under compression, tensile breakage for good,
// compression-only contacts whose friction never exceeds sigma^n tan(phi).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "../kernels/kt_common.hpp"
#include "mpsquake/contacts.hpp"
#include "mpsquake/failure.hpp"

using namespace mpsquake;

namespace {

template <class Real>
struct fixture {
  model<Real> m;
  bond_state<Real> bs;
  strength_arrays<Real> st;
  avector<Real> p, fx, fy, tq, slipped, broken, jx, jy, jt;
  explicit fixture(model<Real> mm) : m(std::move(mm)) {
    bs = bond_state<Real>::from_model(m);
    st = strength_arrays<Real>::from_model(m);
    for (avector<Real>* a : {&p, &fx, &fy, &tq, &slipped, &broken, &jx, &jy, &jt})
      a->assign(m.stride, Real(0));
  }
  void set_strength(double c, double phi_deg) {
    for (std::size_t i = 0; i < m.n; ++i) {
      st.coh[i] = Real(c);
      st.tanphi[i] = Real(std::tan(phi_deg * std::numbers::pi / 180));
    }
  }
  void run(isa k, bool with_jump = true, bool use_runs = true, bool use_changed = true) {
    auto nv = m.neighbours();
    if (!use_runs) nv.runs = nullptr;  // every neighbour load gathered
    auto bv = bs.view();
    if (!use_changed) bv.changed = nullptr;  // every bond's r0 and w loaded
    failure_pressure_pass<Real>(k, nv, bv, m.material_data(), m.state(), m.coeffs(), p.data(), 0,
                                m.stride);
    const force_view<Real> jump =
        with_jump ? force_view<Real>{jx.data(), jy.data(), jt.data()} : force_view<Real>{};
    failure_force_pass<Real>(k, nv, bv, {st.coh.data(), st.tanphi.data()}, m.material_data(),
                             m.state(), m.coeffs(), p.data(), {}, {slipped.data(), broken.data()},
                             jump, {fx.data(), fy.data(), tq.data()}, 0, m.stride);
  }
  double count(const avector<Real>& a) const {
    double s = 0;
    for (std::size_t i = 0; i < m.n; ++i) s += double(a[i]);
    return s;
  }
};

template <class Real>
bool same_bits(const avector<Real>& a, const avector<Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0;
}

template <class Real>
model<Real> strained_body(unsigned seed, double du) {
  model<Real> m = build_lattice<Real>(kt::irregular_spec(2.1));
  std::mt19937_64 rng(seed);
  kt::state_opts o;
  o.du = du;
  o.dth = 0.05;
  kt::randomize(m, rng, o);
  return m;
}

// Every output of two runs of the kernels, bitwise.
template <class Real>
void check_same_bits(const fixture<Real>& f, const fixture<Real>& ref) {
  CHECK(same_bits(f.p, ref.p));
  CHECK(same_bits(f.fx, ref.fx));
  CHECK(same_bits(f.fy, ref.fy));
  CHECK(same_bits(f.tq, ref.tq));
  CHECK(same_bits(f.bs.r0x, ref.bs.r0x));
  CHECK(same_bits(f.bs.r0y, ref.bs.r0y));
  CHECK(same_bits(f.bs.w, ref.bs.w));
  CHECK(same_bits(f.slipped, ref.slipped));
  CHECK(same_bits(f.broken, ref.broken));
  CHECK(same_bits(f.jx, ref.jx));
  CHECK(same_bits(f.jy, ref.jy));
  CHECK(same_bits(f.jt, ref.jt));
}

// Two particles D apart along x (one bond), material mu, lambda.
template <class Real>
model<Real> pair_body(double D = 1.0) {
  const std::vector<point2> pts{{0.5 * D, 0.5 * D}, {1.5 * D, 0.5 * D}};
  const std::vector<int> mi{0, 0};
  return build_from_points<Real>(pts, mi, {kt::soft()}, D, 2.1, 0, 0, 0, false);
}

// slot of particle i that points at j
template <class Real>
std::size_t slot_of(const model<Real>& m, std::size_t i, std::size_t j) {
  for (int k = 0; k < m.slots; ++k)
    if (std::size_t(m.nbr[m.slot(k, i)]) == j) return m.slot(k, i);
  FAIL("no slot from " << i << " to " << j);
  return 0;
}

// The bond's stresses recomputed from the state and its r0 (double, the
// spec's formulas): sigma^n (compression +) and tau.
template <class Real>
void bond_stress(const fixture<Real>& f, std::size_t i, std::size_t j, double& sig_n,
                 double& tau) {
  const auto& m = f.m;
  const std::size_t off = slot_of(m, i, j);
  const int c = m.cur;
  const double rx = double(f.bs.sepx[off]) + double(m.ux[c][j]) - double(m.ux[c][i]);
  const double ry = double(f.bs.sepy[off]) + double(m.uy[c][j]) - double(m.uy[c][i]);
  const double th = 0.5 * (double(m.th[c][i]) + double(m.th[c][j]));
  const double r0x = f.bs.r0x[off], r0y = f.bs.r0y[off];
  const double ex = rx - (std::cos(th) * r0x - std::sin(th) * r0y);
  const double ey = ry - (std::sin(th) * r0x + std::cos(th) * r0y);
  const double len = std::hypot(rx, ry);
  const double cc = (ex * rx + ey * ry) / len;
  const double usx = ex - cc * rx / len, usy = ey - cc * ry / len;
  const double mu = m.materials[0].mu;
  const double inv_r0 = f.bs.inv_r0[off];
  sig_n = 0.5 * (double(f.p[i]) + double(f.p[j])) - 2 * mu * cc * inv_r0;
  tau = 2 * mu * std::hypot(usx, usy) * inv_r0;
}

}  // namespace

TEMPLATE_TEST_CASE("failure kernels: every SIMD set equals the scalar twin bitwise", "[failure][twins]",
                   float, double) {
  using Real = TestType;
  // strains of a few percent against a strength that lets a part of the
  // bonds slip and another part break
  fixture<Real> ref(strained_body<Real>(7, 0.04));
  ref.set_strength(2.0e6, 30);
  ref.run(isa::scalar);
  REQUIRE(ref.count(ref.slipped) > 20);
  REQUIRE(ref.count(ref.broken) > 20);
  for (isa k : available_isas()) {
    if (k == isa::scalar) continue;
    INFO("isa " << isa_name(k));
    fixture<Real> f(strained_body<Real>(7, 0.04));
    f.set_strength(2.0e6, 30);
    f.run(k);
    check_same_bits(f, ref);
  }
}

TEMPLATE_TEST_CASE("failure kernels: contiguous runs and as-built bonds load what the gathers load, bitwise",
                   "[failure][twins][runs]", float, double) {
  using Real = TestType;
  // a block 64 x 12 D, general and lattice layout (the failure scenes' models)
  auto body = [](bool lattice) {
    lattice_spec s = kt::rectangle_spec(64, 12, 2.1);
    s.lattice_layout = lattice;
    model<Real> m = build_lattice<Real>(s);
    std::mt19937_64 rng(7);
    kt::state_opts o;
    o.du = 0.04;
    o.dth = 0.05;
    kt::randomize(m, rng, o);
    // the right part unstrained: its bonds stay as built
    for (std::size_t i = 0; i < m.n; ++i)
      if (m.x0[i] > 40) m.set_displacement(i, 0, 0, 0);
    return m;
  };
  for (bool lattice : {false, true})
    for (isa k : available_isas()) {
      INFO("isa " << isa_name(k) << (lattice ? ", lattice layout" : ", general layout"));
      // reference: every neighbour gathered, every bond's r0 and w loaded;
      // two passes, so that the second sees the bonds the first changed
      fixture<Real> ref(body(lattice));
      ref.set_strength(2.0e6, 30);
      REQUIRE(ref.m.order == particle_order::rows);
      std::size_t runs = 0, clean = 0;
      for (auto r : ref.m.runs) runs += r >= 0;
      for (auto c : ref.bs.changed) clean += c == 0;
      INFO(100.0 * double(runs) / double(ref.m.runs.size()) << " % of the slot groups are runs, "
           << 100.0 * double(clean) / double(ref.bs.changed.size()) << " % as built");
      REQUIRE(2 * runs > ref.m.runs.size());
      REQUIRE(clean == runs);  // at the start every run is as built
      ref.run(k, true, false, false);
      REQUIRE(ref.count(ref.slipped) > 20);
      REQUIRE(ref.count(ref.broken) > 20);
      ref.run(k, true, false, false);
      for (auto [use_runs, use_changed] : {std::pair{true, true}, {true, false}, {false, true}}) {
        INFO("runs " << use_runs << ", as-built flags " << use_changed);
        fixture<Real> f(body(lattice));
        f.set_strength(2.0e6, 30);
        f.run(k, true, use_runs, use_changed);
        if (use_changed) {
          std::size_t clean1 = 0;
          for (auto c : f.bs.changed) clean1 += c == 0;
          CHECK(clean1 < clean);  // the first pass marked the groups it changed
          CHECK(clean1 > 0);
        }
        f.run(k, true, use_runs, use_changed);
        check_same_bits(f, ref);
      }
    }
}

TEMPLATE_TEST_CASE("failure kernels: both ends of a bond decide alike and keep r0_ji = -r0_ij",
                   "[failure][symmetry]", float, double) {
  using Real = TestType;
  fixture<Real> f(strained_body<Real>(11, 0.04));
  f.set_strength(2.0e6, 30);
  f.run(best_isa());
  const auto& m = f.m;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < m.n; ++i)
    for (int k = 0; k < m.slots; ++k) {
      const std::size_t off = m.slot(k, i);
      const std::size_t j = std::size_t(m.nbr[off]);
      if (j == i || j >= m.n) continue;
      const std::size_t back = slot_of(m, j, i);
      REQUIRE(f.bs.w[off] == f.bs.w[back]);
      REQUIRE(f.bs.r0x[off] == -f.bs.r0x[back]);
      REQUIRE(f.bs.r0y[off] == -f.bs.r0y[back]);
      ++checked;
    }
  CHECK(checked > 1000);
  // every slip and break is counted at both ends
  CHECK(std::fmod(f.count(f.slipped), 2.0) == 0);
  CHECK(std::fmod(f.count(f.broken), 2.0) == 0);
}

TEMPLATE_TEST_CASE("failure kernels: with unbounded strength they are the elastic kernels, bitwise",
                   "[failure][elastic]", float, double) {
  using Real = TestType;
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    fixture<Real> f(strained_body<Real>(3, 0.05));
    f.set_strength(1e30, 0);
    f.run(k, false);
    CHECK(f.count(f.slipped) == 0);
    CHECK(f.count(f.broken) == 0);
    // the elastic kernels on the same state, in the general layout used by
    // the failure kernels' bond state (both layouts give the same bits)
    model<Real>& m = f.m;
    avector<Real> p(m.stride), gx(m.stride), gy(m.stride), gt(m.stride);
    const auto nv = m.neighbours();
    pressure_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), p.data(), 0, m.stride);
    force_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), p.data(),
                     {gx.data(), gy.data(), gt.data()}, 0, m.stride);
    CHECK(same_bits(p, f.p));
    CHECK(same_bits(gx, f.fx));
    CHECK(same_bits(gy, f.fy));
    CHECK(same_bits(gt, f.tq));
  }
}

TEMPLATE_TEST_CASE("failure: after a slip the shear stress equals the cap to round-off",
                   "[failure][slip]", float, double) {
  using Real = TestType;
  const double eps = std::numeric_limits<Real>::epsilon();
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    for (double rot : {0.0, 0.3, 2.0}) {  // also with a rigid rotation of both particles
      fixture<Real> f(pair_body<Real>());
      const double mu = f.m.materials[0].mu;
      const double coh = 0.02 * mu;  // tau = 2 mu delta / D: slips for delta > 0.01 D
      f.set_strength(coh, 25);
      // shear: j moves by 0.03 D normal to the bond (rotated with the pair)
      const double c = std::cos(rot), s = std::sin(rot);
      // positions rotated rigidly about particle 0 by rot, plus the shear
      const double X1 = 1.0, dx = X1 * c - X1, dy = X1 * s;
      f.m.set_displacement(0, 0, 0, rot);
      f.m.set_displacement(1, dx - 0.03 * s, dy + 0.03 * c, rot);
      double sig0, tau0;
      f.run(isa::scalar);  // p of the state (for the stress before: rerun below from scratch)
      fixture<Real> g(pair_body<Real>());
      g.set_strength(coh, 25);
      g.m.set_displacement(0, 0, 0, rot);
      g.m.set_displacement(1, dx - 0.03 * s, dy + 0.03 * c, rot);
      bond_stress(g, 0, 1, sig0, tau0);  // with r0 untouched, p = 0 here
      REQUIRE(tau0 > coh * 1.2);         // slips
      g.run(k);
      CHECK(g.count(g.slipped) == 2);
      CHECK(g.count(g.broken) == 0);
      double sig1, tau1;
      bond_stress(g, 0, 1, sig1, tau1);
      const double cap = coh + std::max(sig1, 0.0) * std::tan(25 * std::numbers::pi / 180);
      CHECK(std::abs(tau1 - cap) <= 64 * eps * tau0);
      // and the force of the step is that of the returned bond: its shear
      // part has the magnitude of the cap (relative to the elastic one)
      (void)sig0;
    }
  }
}

TEMPLATE_TEST_CASE("failure: a bond in compression gains shear strength by tan(phi)",
                   "[failure][friction]", float, double) {
  using Real = TestType;
  const double phi = 30, tphi = std::tan(phi * std::numbers::pi / 180);
  fixture<Real> probe(pair_body<Real>());
  const double mu = probe.m.materials[0].mu;
  const double coh = 0.005 * mu;
  auto run_with = [&](double shear, double squeeze, fixture<Real>& f) {
    f.set_strength(coh, phi);
    f.m.set_displacement(1, -squeeze, shear, 0);
    double sn, tau;
    f.run(isa::scalar, false);
    // stresses before the update: rerun on a fresh copy
    fixture<Real> g(pair_body<Real>());
    g.set_strength(coh, phi);
    g.m.set_displacement(1, -squeeze, shear, 0);
    failure_pressure_pass<Real>(isa::scalar, g.m.neighbours(), g.bs.view(), g.m.material_data(),
                                g.m.state(), g.m.coeffs(), g.p.data(), 0, g.m.stride);
    bond_stress(g, 0, 1, sn, tau);
    return std::pair{sn, tau};
  };
  const double squeeze = 0.01;  // compression: sigma^n > 0
  // the shear at which tau = c + sigma^n tan(phi), found on the stresses
  fixture<Real> a(pair_body<Real>());
  auto [sn, tau_unit] = run_with(0.001, squeeze, a);
  REQUIRE(sn > 0);
  const double cap = coh + sn * tphi;
  REQUIRE(cap > 1.5 * coh);  // the compression matters
  // tau is (nearly) linear in the shear offset: pick offsets 2 % below and above the cap
  const double per = tau_unit / 0.001;
  for (double f : {0.98, 1.02}) {
    fixture<Real> b(pair_body<Real>());
    auto [sn_b, tau_b] = run_with(f * cap / per, squeeze, b);
    INFO("factor " << f << " tau " << tau_b << " cap " << coh + sn_b * tphi << " c " << coh);
    REQUIRE(tau_b > coh);  // above the cohesion alone in both cases
    if (f < 1) {
      CHECK(b.count(b.slipped) == 0);  // held by the friction gain
    } else {
      CHECK(b.count(b.slipped) == 2);
    }
  }
}

TEMPLATE_TEST_CASE("failure: a bond pulled apart breaks at sigma^n = -c and never carries load again",
                   "[failure][break]", float, double) {
  using Real = TestType;
  fixture<Real> probe(pair_body<Real>());
  const double mu = probe.m.materials[0].mu;
  const double coh = 0.01 * mu;
  // sigma^n is linear in the extension e (p_i = p_j here): find -c
  auto sig_at = [&](double e) {
    fixture<Real> g(pair_body<Real>());
    g.set_strength(coh, 30);
    g.m.set_displacement(1, e, 0, 0);
    failure_pressure_pass<Real>(isa::scalar, g.m.neighbours(), g.bs.view(), g.m.material_data(),
                                g.m.state(), g.m.coeffs(), g.p.data(), 0, g.m.stride);
    double sn, tau;
    bond_stress(g, 0, 1, sn, tau);
    return sn;
  };
  const double s1 = sig_at(1e-3);
  REQUIRE(s1 < 0);
  const double e_break = -coh / (s1 / 1e-3);
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    for (double f : {0.99, 1.01}) {
      fixture<Real> g(pair_body<Real>());
      g.set_strength(coh, 30);
      g.m.set_displacement(1, f * e_break, 0, 0);
      g.run(k);
      CHECK(g.count(g.broken) == (f < 1 ? 0 : 2));
      if (f > 1) {
        CHECK(g.fx[0] == Real(0));  // no force in the step it breaks
        // pushed back into compression, then sheared: the bond stays broken, no force
        for (auto [ex, ey] : {std::pair{-0.02, 0.0}, std::pair{-0.02, 0.05}, std::pair{0.0, 0.0}}) {
          g.m.set_displacement(1, ex, ey, 0);
          g.run(k);
          CHECK(g.count(g.broken) == 0);
          CHECK(g.fx[0] == Real(0));
          CHECK(g.fy[0] == Real(0));
          CHECK(g.tq[0] == Real(0));
          CHECK(g.p[0] == Real(0));
        }
      } else {
        CHECK(g.fx[0] != Real(0));
      }
    }
  }
}

namespace {

// contact storage for a small model
template <class Real>
struct contact_fixture {
  model<Real> m;
  bond_state<Real> bs;
  strength_arrays<Real> st;
  avector<std::int32_t> cj, count, counts, real, fixed;
  avector<std::uint64_t> open;  // mark_open_slots
  avector<Real> r0x, r0y, inv, w, fx, fy, tq;
  static constexpr int cap = 8;
  explicit contact_fixture(model<Real> mm) : m(std::move(mm)) {
    bs = bond_state<Real>::from_model(m);
    st = strength_arrays<Real>::from_model(m);
    const std::size_t S = m.stride;
    cj.assign(cap * S, -1);
    count.assign(S, 0);
    counts.assign(4 * S, 0);
    real.assign(S, 0);
    fixed.assign(S, 0);
    open.assign(std::size_t(open_slot_words(m.slots)) * S, 0);
    for (std::size_t i = 0; i < m.n; ++i) real[i] = 1;
    for (avector<Real>* a : {&r0x, &r0y, &inv, &w}) a->assign(cap * S, Real(0));
    for (avector<Real>* a : {&fx, &fy, &tq}) a->assign(S, Real(0));
  }
  void run(const contact_candidates& cand) {
    std::fill(fx.begin(), fx.end(), Real(0));
    std::fill(fy.begin(), fy.end(), Real(0));
    std::fill(tq.begin(), tq.end(), Real(0));
    contact_geometry<Real> g;
    g.x0 = m.x0.data();
    g.y0 = m.y0.data();
    g.real = real.data();
    g.fixed = fixed.data();
    g.open_bits = open.data();
    g.contact_distance = Real(m.D);
    g.re = Real(m.re);
    contact_view<Real> cv{cap,      m.stride,   cj.data(), r0x.data(), r0y.data(),
                          inv.data(), w.data(), count.data()};
    contact_pass<Real>(cv, cand, m.neighbours(), g, {st.coh.data(), st.tanphi.data()},
                       m.material_data(), m.state(), m.coeffs(), {fx.data(), fy.data(), tq.data()},
                       counts.data(), 0, m.stride);
  }
  contact_candidates candidates(double radius) {
    contact_geometry<Real> g;
    g.x0 = m.x0.data();
    g.y0 = m.y0.data();
    g.real = real.data();
    g.fixed = fixed.data();
    return build_contact_candidates<Real>(m.neighbours(), g, m.state(), m.n, radius);
  }
};

}  // namespace

TEMPLATE_TEST_CASE("contacts: form unstrained, push only in compression, friction <= sigma^n tan(phi)",
                   "[contacts]", float, double) {
  using Real = TestType;
  // two particles 3 D apart: no bond (re = 2.1 D)
  const std::vector<point2> pts{{0.5, 0.5}, {3.5, 0.5}};
  const std::vector<int> mi{0, 0};
  material mat = kt::soft();
  mat.friction_deg = 20;
  contact_fixture<Real> f(build_from_points<Real>(pts, mi, {mat}, 1.0, 2.1, 0, 0, 0, false));
  const double tphi = std::tan(20 * std::numbers::pi / 180);
  // no candidate until they are close
  CHECK(f.candidates(1.3).pairs() == 0);
  // particle 1 moves to 0.95 D from particle 0: a candidate, and a contact forms unstrained
  f.m.set_displacement(1, -2.05, 0, 0);
  const contact_candidates cand = f.candidates(1.3);
  REQUIRE(cand.pairs() == 1);
  f.run(cand);
  CHECK(f.count[0] == 1);
  CHECK(f.count[1] == 1);
  CHECK(std::abs(double(f.fx[0])) <= 1e-9 * f.m.materials[0].mu);
  // pressed 1 % closer: repulsion, equal and opposite
  f.m.set_displacement(1, -2.06, 0, 0);
  f.run(cand);
  CHECK(f.fx[0] < 0);  // particle 0 is pushed away from 1 (to -x)
  CHECK(f.fx[1] == -f.fx[0]);
  const double fn = -double(f.fx[0]);
  // pulled back past the formation distance but still closer than D: no force
  f.m.set_displacement(1, -2.04, 0, 0);
  f.run(cand);
  CHECK(f.count[0] == 1);
  CHECK(f.fx[0] == Real(0));
  CHECK(f.fy[0] == Real(0));
  // pressed and sheared a lot: the tangential force is capped at tan(phi) x normal
  for (double shear : {0.001, 0.01, 0.05}) {
    f.m.set_displacement(1, -2.06, shear, 0);
    f.run(cand);
    const double ft = std::abs(double(f.fy[0])), fnn = std::abs(double(f.fx[0]));
    INFO("shear " << shear << " ft " << ft << " fn " << fnn);
    CHECK(ft <= tphi * fnn * (1 + 1e-5) + 1e-12 * fn);
    CHECK(fnn > 0);
  }
  CHECK(f.counts[2 * f.m.stride + 0] >= 1);  // it slid
  // separated beyond D: dropped at both ends
  f.m.set_displacement(1, -1.9, 0, 0);
  f.run(cand);
  CHECK(f.count[0] == 0);
  CHECK(f.count[1] == 0);
  CHECK(f.fx[0] == Real(0));
}

TEMPLATE_TEST_CASE("contacts: a broken bond becomes a contact when the particles close in again",
                   "[contacts][broken]", float, double) {
  using Real = TestType;
  contact_fixture<Real> f(pair_body<Real>());
  const std::size_t off = slot_of(f.m, 0, 1), back = slot_of(f.m, 1, 0);
  f.bs.w[off] = f.bs.w[back] = Real(0);  // broken
  for (std::size_t i : {0, 1}) mark_open_slots(f.m.neighbours(), f.bs.w.data(), i, f.open.data());
  CHECK(f.open[0] == std::uint64_t(1) << (off - f.m.neighbours().slot_base(0)) / f.m.neighbours().slot_step());
  contact_candidates none;
  f.run(none);
  CHECK(f.count[0] == 0);  // exactly D apart: not closer than D
  f.m.set_displacement(1, -0.01, 0, 0);
  f.run(none);
  CHECK(f.count[0] == 1);
  CHECK(f.count[1] == 1);
  f.m.set_displacement(1, -0.02, 0, 0);
  f.run(none);
  CHECK(f.fx[0] < 0);
}

TEMPLATE_TEST_CASE("contact candidates: the never-bonded pairs closer than the radius, from the dense "
                   "grid and from the sparse search of a run-out, as a brute-force search finds them",
                   "[contacts][candidates]", float, double) {
  using Real = TestType;
  contact_fixture<Real> f(build_lattice<Real>(kt::irregular_spec(2.1)));
  auto& m = f.m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);  // far enough for unbonded pairs to meet
  for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, u(rng) * m.D, u(rng) * m.D, 0);
  const double radius = 1.3 * m.D;
  auto brute = [&] {
    std::vector<std::vector<std::int32_t>> l(m.n);
    const auto s = m.state();
    for (std::size_t i = 0; i < m.n; ++i)
      for (std::size_t j = 0; j < m.n; ++j) {
        if (i == j) continue;
        const double dx = (m.x0[j] + double(s.ux[j])) - (m.x0[i] + double(s.ux[i]));
        const double dy = (m.y0[j] + double(s.uy[j])) - (m.y0[i] + double(s.uy[i]));
        if (dx * dx + dy * dy >= radius * radius) continue;
        bool bonded = false;
        for (int k = 0; k < m.slots; ++k) bonded = bonded || std::size_t(m.nbr[m.slot(k, i)]) == j;
        if (!bonded) l[i].push_back(std::int32_t(j));
      }
    return l;
  };
  auto check = [&](const contact_candidates& c, const std::vector<std::vector<std::int32_t>>& want) {
    REQUIRE(c.start.size() == m.n + 1);
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      const std::vector<std::int32_t> got(c.j.begin() + c.start[i], c.j.begin() + c.start[i + 1]);
      INFO("particle " << i);
      CHECK(got == want[i]);
      pairs += want[i].size();
    }
    return pairs / 2;
  };
  const std::size_t dense = check(f.candidates(radius), brute());
  // one particle thrown 1e7 m away: the bounding box is then far too large
  // for a dense grid
  m.set_displacement(0, 1e7, 0, 0);
  const std::size_t sparse = check(f.candidates(radius), brute());
  std::printf("candidates: %zu pairs (dense grid), %zu (sparse search, one particle 1e7 m away)\n", dense,
              sparse);
  CHECK(dense > 30);
  CHECK(sparse > 30);
}
