// The xsimd kernels (every available instruction set; pressure_pass,
// force_pass, integrate_pass, and the solver's split bond_pass +
// pressure_force_integrate_pass) against the scalar reference twin, on an
// irregular two-material body with random displacements,
// rotations (some up to +-3 rad) and velocities; and partial ranges against
// the full range.
//
// By construction (same operation order, fp-contract off, IEEE sqrt and
// division, the shared lane-independent sin/cos of kernels/sincos.hpp) every
// kernel is bitwise equal to the scalar twin. Each comparison is checked
// against eps * (sum of |terms|) and bitwise equality is reported and
// required.
#include <catch2/catch.hpp>

#include "kt_common.hpp"

using namespace kt;

namespace {

template <class Real>
struct buffers {
  std::size_t S;
  avector<Real> p, fx, fy, tq, vx, vy, om, ux, uy, th, qs, qc;
  explicit buffers(std::size_t stride, Real fill = std::numeric_limits<Real>::quiet_NaN()) : S(stride) {
    for (auto* a : {&p, &fx, &fy, &tq, &vx, &vy, &om, &ux, &uy, &th, &qs, &qc}) a->assign(S, fill);
  }
  force_view<Real> f() { return {fx.data(), fy.data(), tq.data()}; }
  velocity_view<Real> v() { return {vx.data(), vy.data(), om.data()}; }
  state_out<Real> out() { return {ux.data(), uy.data(), th.data(), qs.data(), qc.data()}; }
  void set_v(const model<Real>& m) {
    vx.assign(m.vx.begin(), m.vx.end());
    vy.assign(m.vy.begin(), m.vy.end());
    om.assign(m.om.begin(), m.om.end());
  }
};

struct cmp_stats {
  std::size_t n = 0, bitwise = 0;
  std::int64_t max_ulp = 0;
  double max_rel = 0;  // |diff| / tolerance scale, in units of eps
  void add(bool same, std::int64_t u, double rel) {
    ++n;
    bitwise += same ? 1 : 0;
    max_ulp = std::max(max_ulp, u);
    max_rel = std::max(max_rel, rel);
  }
  bool all_bitwise() const { return bitwise == n; }
};

// Compares a against b entry by entry over [0, S): |a - b| <= tol_units * eps * scale[i].
template <class Real>
cmp_stats compare(const avector<Real>& a, const avector<Real>& b, const std::vector<double>& scale,
                  double tol_units, const char* what, std::string_view isa_nm) {
  cmp_stats st;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(double(a[i]) - double(b[i]));
    const double sc = std::max(scale[i], std::numeric_limits<double>::min());
    const double rel = d / (eps<Real>() * sc);
    st.add(same_bits(a[i], b[i]), ulp_diff(a[i], b[i]), rel);
    if (!(d <= tol_units * eps<Real>() * sc)) {
      INFO(what << " isa " << isa_nm << " particle " << i << ": " << double(a[i]) << " vs "
                << double(b[i]) << " (diff " << d << ", scale " << sc << ")");
      CHECK(d <= tol_units * eps<Real>() * sc);
    }
  }
  return st;
}

template <class Real>
void report(const char* kernel, const char* field, std::string_view nm, double re,
            const cmp_stats& s) {
  std::printf("  %-6s re=%.1f %-14s %-3s: %4zu/%4zu bitwise, max %3lld ulp, max |diff| = %.3g eps*scale\n",
              std::string(nm).c_str(), re, kernel, field, s.bitwise, s.n, (long long)s.max_ulp,
              s.max_rel);
}

// With sc = volume the model carries surface factors (neighbour_view::factor,
// != 1 on the skin) and every kernel multiplies its weights by them.
template <class Real>
std::size_t corrected_slots(const model<Real>& m) {
  std::size_t c = 0;
  for (Real f : m.bond_factor) c += f != Real(1);
  return c;
}

template <class Real>
void twins_for(double re, layout lay, surface_correction sc = surface_correction::none) {
  lattice_spec spec = irregular_spec(re);
  spec.surface = sc;
  model<Real> m = build_lattice<Real>(spec);
  if (sc != surface_correction::none) REQUIRE(corrected_slots(m) > m.n / 2);
  REQUIRE(m.n % max_lanes != 0);  // padding particles are exercised
  REQUIRE(m.materials.size() == 2);
  std::mt19937_64 rng(2024 + unsigned(re * 10));
  state_opts o;
  o.du = 0.05;
  o.dth = 0.2;
  o.large_fraction = 0.3;
  o.th_large = 3.0;
  o.v = 0.5;
  o.om = 5.0;
  randomize(m, rng, o);
  // make sure the extremes are present
  m.set_displacement(0, 0.01, -0.02, 3.0);
  m.set_displacement(1, -0.03, 0.01, -3.0);

  const std::size_t S = m.stride;
  const auto nv = view_of(m, lay);
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  const Real dt = Real(1e-4);
  const step_params<Real> sp{dt};

  // scalar references
  buffers<Real> ref(S);
  pressure_pass<Real>(isa::scalar, nv, mv, sv, pc, ref.p.data(), 0, S);
  force_pass<Real>(isa::scalar, nv, mv, sv, pc, ref.p.data(), ref.f(), 0, S);
  buffers<Real> ref_int(S);
  ref_int.set_v(m);
  integrate_pass<Real>(isa::scalar, mv, sv, ref.f(), ref_int.v(), ref_int.out(), sp, 0, S);

  // the solver's two-sweep split: bond_pass (p and the elastic part of f),
  // then pressure_force_integrate_pass (adds the pressure force, integrates)
  buffers<Real> ref_b(S), ref_pi(S);
  bond_pass<Real>(isa::scalar, nv, mv, sv, pc, ref_b.p.data(), ref_b.f(), 0, S);
  ref_pi.set_v(m);
  pressure_force_integrate_pass<Real>(isa::scalar, nv, mv, sv, pc, ref.p.data(), ref_b.f(),
                                      ref_pi.v(), ref_pi.out(), sp, ref_pi.f(), 0, S);
  // same pressure as the pressure pass (same sum), bitwise
  for (std::size_t i = 0; i < S; ++i) REQUIRE(same_bits(ref_b.p[i], ref.p[i]));

  // round-off scales
  std::vector<double> sp_(S, 0), sf(S, 0), st(S, 0), sv_(S, 0), svo(S, 0), su(S, 0), sth(S, 0),
      sq(S, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    const scales s = scales_at(m, i, ref.p.data());
    sp_[i] = s.p;
    sf[i] = s.f;
    st[i] = s.t;
  }
  for (std::size_t i = 0; i < S; ++i) {
    auto a = [](Real x) { return std::abs(double(x)); };
    const double dvx = a(dt) * a(ref.fx[i]) * a(m.inv_m[i]), dvy = a(dt) * a(ref.fy[i]) * a(m.inv_m[i]);
    sv_[i] = a(m.vx[i]) + dvx + a(m.vy[i]) + dvy;
    svo[i] = a(m.om[i]) + a(dt) * a(ref.tq[i]) * a(m.inv_i[i]);
    su[i] = a(sv.ux[i]) + a(sv.uy[i]) + a(dt) * sv_[i];
    sth[i] = a(sv.th[i]) + a(dt) * svo[i];
  }
  // a sum of `slots` terms: rounding of each partial sum, plus a margin
  const double tol_sum = double(m.slots) + 8;

  std::printf("%s, %zu particles (stride %zu), %d slots, re = %.1f D, %s layout (lattice layout %s)\n",
              sizeof(Real) == 8 ? "double" : "float", m.n, S, m.slots, re, layout_name(lay),
              nv.lattice_r0x ? "on" : "off");
  for (isa k : available_isas()) {
    const std::string_view nm = isa_name(k);
    // --- pressure
    buffers<Real> b(S);
    pressure_pass<Real>(k, nv, mv, sv, pc, b.p.data(), 0, S);
    const cmp_stats cp = compare(b.p, ref.p, sp_, tol_sum, "pressure", nm);
    report<Real>("pressure_pass", "p", nm, re, cp);
    // Bitwise on the real particles; the padding particles (lambda = 0) have
    // p = 0, whose sign is checked in the separate lambda = 0 test below.
    std::size_t real_bitwise = 0, pad_signed_zero = 0;
    for (std::size_t i = 0; i < S; ++i) {
      if (i < m.n) {
        real_bitwise += same_bits(b.p[i], ref.p[i]) ? 1 : 0;
      } else {
        REQUIRE(b.p[i] == Real(0));
        REQUIRE(ref.p[i] == Real(0));
        pad_signed_zero += same_bits(b.p[i], ref.p[i]) ? 0 : 1;
      }
    }
    if (pad_signed_zero)
      std::printf("  %-6s re=%.1f pressure_pass: %zu padding entries differ only in the sign of zero\n",
                  std::string(nm).c_str(), re, pad_signed_zero);
    CHECK(real_bitwise == m.n);

    // --- force (from the reference pressure: isolates the force kernel)
    force_pass<Real>(k, nv, mv, sv, pc, ref.p.data(), b.f(), 0, S);
    const cmp_stats cfx = compare(b.fx, ref.fx, sf, tol_sum, "fx", nm);
    const cmp_stats cfy = compare(b.fy, ref.fy, sf, tol_sum, "fy", nm);
    const cmp_stats ctq = compare(b.tq, ref.tq, st, tol_sum, "tq", nm);
    report<Real>("force_pass", "fx", nm, re, cfx);
    report<Real>("force_pass", "fy", nm, re, cfy);
    report<Real>("force_pass", "tq", nm, re, ctq);
    CHECK(cfx.all_bitwise());
    CHECK(cfy.all_bitwise());
    CHECK(ctq.all_bitwise());

    // --- integrate (from the reference force)
    auto check_state = [&](buffers<Real>& x, const buffers<Real>& r, const char* kname) {
      const cmp_stats a1 = compare(x.vx, r.vx, sv_, 2, "vx", nm);
      const cmp_stats a2 = compare(x.vy, r.vy, sv_, 2, "vy", nm);
      const cmp_stats a3 = compare(x.om, r.om, svo, 2, "om", nm);
      const cmp_stats a4 = compare(x.ux, r.ux, su, 2, "ux", nm);
      const cmp_stats a5 = compare(x.uy, r.uy, su, 2, "uy", nm);
      const cmp_stats a6 = compare(x.th, r.th, sth, 2, "th", nm);
      // |sin|, |cos| <= 1: an absolute tolerance of a few eps
      const cmp_stats a7 = compare(x.qs, r.qs, sq, 4, "qs", nm);
      const cmp_stats a8 = compare(x.qc, r.qc, sq, 4, "qc", nm);
      report<Real>(kname, "v", nm, re, a1);
      report<Real>(kname, "om", nm, re, a3);
      report<Real>(kname, "u", nm, re, a4);
      report<Real>(kname, "th", nm, re, a6);
      report<Real>(kname, "qs", nm, re, a7);
      report<Real>(kname, "qc", nm, re, a8);
      // pure + and * in the same order: bitwise
      CHECK(a1.all_bitwise());
      CHECK(a2.all_bitwise());
      CHECK(a3.all_bitwise());
      CHECK(a4.all_bitwise());
      CHECK(a5.all_bitwise());
      CHECK(a6.all_bitwise());
      // the lane-independent sin/cos of kernels/sincos.hpp: bitwise as well
      CHECK(a7.all_bitwise());
      CHECK(a8.all_bitwise());
    };
    buffers<Real> bi(S);
    bi.set_v(m);
    integrate_pass<Real>(k, mv, sv, ref.f(), bi.v(), bi.out(), sp, 0, S);
    check_state(bi, ref_int, "integrate_pass");

    // --- bond_pass (p, elastic force and torque) and pressure_force_integrate_pass
    {
      buffers<Real> bb(S);
      bond_pass<Real>(k, nv, mv, sv, pc, bb.p.data(), bb.f(), 0, S);
      const cmp_stats b1 = compare(bb.p, ref_b.p, sp_, tol_sum, "bond_pass p", nm);
      const cmp_stats b2 = compare(bb.fx, ref_b.fx, sf, tol_sum, "bond_pass fx", nm);
      const cmp_stats b3 = compare(bb.fy, ref_b.fy, sf, tol_sum, "bond_pass fy", nm);
      const cmp_stats b4 = compare(bb.tq, ref_b.tq, st, tol_sum, "bond_pass tq", nm);
      report<Real>("bond_pass", "p", nm, re, b1);
      report<Real>("bond_pass", "f", nm, re, b2);
      report<Real>("bond_pass", "tq", nm, re, b4);
      CHECK(b1.all_bitwise());
      CHECK(b2.all_bitwise());
      CHECK(b3.all_bitwise());
      CHECK(b4.all_bitwise());
      buffers<Real> bp(S);
      bp.set_v(m);
      pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, ref.p.data(), ref_b.f(), bp.v(),
                                          bp.out(), sp, bp.f(), 0, S);
      check_state(bp, ref_pi, "pforce_integr.");
      const cmp_stats b5 = compare(bp.fx, ref_pi.fx, sf, tol_sum, "pforce stored fx", nm);
      const cmp_stats b6 = compare(bp.fy, ref_pi.fy, sf, tol_sum, "pforce stored fy", nm);
      const cmp_stats b7 = compare(bp.tq, ref_pi.tq, st, tol_sum, "pforce stored tq", nm);
      report<Real>("pforce_integr.", "f", nm, re, b5);
      CHECK(b5.all_bitwise());
      CHECK(b6.all_bitwise());
      CHECK(b7.all_bitwise());
      // the split against force_pass: the same force to round-off (other sum order)
      const cmp_stats b8 = compare(bp.fx, ref.fx, sf, 2 * tol_sum, "split vs force_pass fx", nm);
      const cmp_stats b9 = compare(bp.fy, ref.fy, sf, 2 * tol_sum, "split vs force_pass fy", nm);
      const cmp_stats b10 = compare(bp.tq, ref.tq, st, 2 * tol_sum, "split vs force_pass tq", nm);
      if (k == isa::scalar)
        std::printf("  split (bond + pressure-force) vs force_pass: max |diff| = %.3g eps*scale (fx), %.3g (fy), %.3g (tq); %zu/%zu fx bitwise\n",
                    b8.max_rel, b9.max_rel, b10.max_rel, b8.bitwise, b8.n);
      // in-place, as the solver calls it (f and store the same arrays)
      buffers<Real> bq(S);
      bq.set_v(m);
      bq.fx = ref_b.fx;
      bq.fy = ref_b.fy;
      bq.tq = ref_b.tq;
      pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, ref.p.data(), bq.f(), bq.v(),
                                          bq.out(), sp, bq.f(), 0, S);
      for (std::size_t i = 0; i < S; ++i) {
        REQUIRE(same_bits(bq.fx[i], bp.fx[i]));
        REQUIRE(same_bits(bq.vx[i], bp.vx[i]));
        REQUIRE(same_bits(bq.qs[i], bp.qs[i]));
      }
    }
  }
}

// Runs every kernel over a random partition of [0, S) (chunks in shuffled
// order, boundaries multiples of 16) and compares bitwise with one full-range
// call; also checks that a sub-range writes nothing outside itself.
template <class Real>
void ranges_for(double re, layout lay, surface_correction sc = surface_correction::none) {
  lattice_spec spec = irregular_spec(re);
  spec.surface = sc;
  model<Real> m = build_lattice<Real>(spec);
  if (sc != surface_correction::none) REQUIRE(corrected_slots(m) > m.n / 2);
  std::mt19937_64 rng(77 + unsigned(re * 10));
  state_opts o;
  o.large_fraction = 0.3;
  o.v = 0.5;
  o.om = 5;
  randomize(m, rng, o);
  const std::size_t S = m.stride, B = S / max_lanes;
  REQUIRE(B >= 4);
  const auto nv = view_of(m, lay);
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  const step_params<Real> sp{Real(1e-4)};

  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    buffers<Real> full(S);
    pressure_pass<Real>(k, nv, mv, sv, pc, full.p.data(), 0, S);
    force_pass<Real>(k, nv, mv, sv, pc, full.p.data(), full.f(), 0, S);
    buffers<Real> full_i(S);
    full_i.set_v(m);
    integrate_pass<Real>(k, mv, sv, full.f(), full_i.v(), full_i.out(), sp, 0, S);
    buffers<Real> full_b(S), full_pi(S);
    bond_pass<Real>(k, nv, mv, sv, pc, full_b.p.data(), full_b.f(), 0, S);
    full_pi.set_v(m);
    pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, full.p.data(), full_b.f(), full_pi.v(),
                                        full_pi.out(), sp, full_pi.f(), 0, S);

    for (int trial = 0; trial < 5; ++trial) {
      // random cut points
      std::vector<std::size_t> cuts{0, S};
      std::uniform_int_distribution<std::size_t> C(1, B - 1);
      for (int c = 0; c < 3 + trial; ++c) cuts.push_back(C(rng) * max_lanes);
      std::sort(cuts.begin(), cuts.end());
      cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
      std::vector<std::pair<std::size_t, std::size_t>> chunks;
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) chunks.push_back({cuts[c], cuts[c + 1]});
      std::shuffle(chunks.begin(), chunks.end(), rng);

      buffers<Real> part(S), part_i(S);
      part_i.set_v(m);
      for (auto [b, e] : chunks) pressure_pass<Real>(k, nv, mv, sv, pc, part.p.data(), b, e);
      for (auto [b, e] : chunks) force_pass<Real>(k, nv, mv, sv, pc, full.p.data(), part.f(), b, e);
      for (auto [b, e] : chunks)
        integrate_pass<Real>(k, mv, sv, full.f(), part_i.v(), part_i.out(), sp, b, e);
      buffers<Real> part_b(S), part_pi(S);
      part_pi.set_v(m);
      for (auto [b, e] : chunks) bond_pass<Real>(k, nv, mv, sv, pc, part_b.p.data(), part_b.f(), b, e);
      for (auto [b, e] : chunks)
        pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, full.p.data(), full_b.f(),
                                            part_pi.v(), part_pi.out(), sp, part_pi.f(), b, e);
      for (std::size_t i = 0; i < S; ++i) {
        INFO("particle " << i);
        REQUIRE(same_bits(part.p[i], full.p[i]));
        REQUIRE(same_bits(part.fx[i], full.fx[i]));
        REQUIRE(same_bits(part.fy[i], full.fy[i]));
        REQUIRE(same_bits(part.tq[i], full.tq[i]));
        REQUIRE(same_bits(part_i.vx[i], full_i.vx[i]));
        REQUIRE(same_bits(part_i.vy[i], full_i.vy[i]));
        REQUIRE(same_bits(part_i.om[i], full_i.om[i]));
        REQUIRE(same_bits(part_i.ux[i], full_i.ux[i]));
        REQUIRE(same_bits(part_i.uy[i], full_i.uy[i]));
        REQUIRE(same_bits(part_i.th[i], full_i.th[i]));
        REQUIRE(same_bits(part_i.qs[i], full_i.qs[i]));
        REQUIRE(same_bits(part_i.qc[i], full_i.qc[i]));
        REQUIRE(same_bits(part_b.p[i], full_b.p[i]));
        REQUIRE(same_bits(part_b.fx[i], full_b.fx[i]));
        REQUIRE(same_bits(part_b.fy[i], full_b.fy[i]));
        REQUIRE(same_bits(part_b.tq[i], full_b.tq[i]));
        REQUIRE(same_bits(part_pi.fx[i], full_pi.fx[i]));
        REQUIRE(same_bits(part_pi.tq[i], full_pi.tq[i]));
        REQUIRE(same_bits(part_pi.vx[i], full_pi.vx[i]));
        REQUIRE(same_bits(part_pi.om[i], full_pi.om[i]));
        REQUIRE(same_bits(part_pi.ux[i], full_pi.ux[i]));
        REQUIRE(same_bits(part_pi.th[i], full_pi.th[i]));
        REQUIRE(same_bits(part_pi.qs[i], full_pi.qs[i]));
      }
    }

    // a sub-range writes only inside itself
    const std::size_t b = max_lanes, e = 3 * max_lanes;
    buffers<Real> sub(S);
    sub.set_v(m);
    const avector<Real> vx0 = sub.vx;
    pressure_pass<Real>(k, nv, mv, sv, pc, sub.p.data(), b, e);
    force_pass<Real>(k, nv, mv, sv, pc, full.p.data(), sub.f(), b, e);
    integrate_pass<Real>(k, mv, sv, full.f(), sub.v(), sub.out(), sp, b, e);
    buffers<Real> sub2(S);
    sub2.set_v(m);
    bond_pass<Real>(k, nv, mv, sv, pc, sub2.p.data(), sub2.f(), b, e);
    buffers<Real> sub3(S);
    sub3.set_v(m);
    pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, full.p.data(), full_b.f(), sub3.v(),
                                        sub3.out(), sp, sub3.f(), b, e);
    for (std::size_t i = 0; i < S; ++i) {
      const bool in = i >= b && i < e;
      INFO("particle " << i);
      REQUIRE(std::isnan(sub.p[i]) == !in);
      REQUIRE(std::isnan(sub.fx[i]) == !in);
      REQUIRE(std::isnan(sub.tq[i]) == !in);
      REQUIRE(std::isnan(sub.ux[i]) == !in);
      REQUIRE(std::isnan(sub.qc[i]) == !in);
      if (!in) REQUIRE(same_bits(sub.vx[i], vx0[i]));
      REQUIRE(std::isnan(sub2.p[i]) == !in);
      REQUIRE(std::isnan(sub2.fx[i]) == !in);
      REQUIRE(std::isnan(sub2.tq[i]) == !in);
      REQUIRE(std::isnan(sub3.fx[i]) == !in);
      REQUIRE(std::isnan(sub3.ux[i]) == !in);
      REQUIRE(std::isnan(sub3.qc[i]) == !in);
      if (!in) REQUIRE(same_bits(sub3.vx[i], vx0[i]));
    }
  }
}

}  // namespace

TEMPLATE_TEST_CASE("SIMD kernels equal the scalar twin", "[twins]", float, double) {
  REQUIRE(available_isas().front() == isa::scalar);
  std::printf("available isas:");
  for (isa k : available_isas()) std::printf(" %s", std::string(isa_name(k)).c_str());
  std::printf("; best %s\n", std::string(isa_name(best_isa())).c_str());
  for (layout l : {layout::model_default, layout::general}) {
    twins_for<TestType>(2.1, l);
    twins_for<TestType>(3.1, l);
  }
}

TEMPLATE_TEST_CASE("SIMD kernels equal the scalar twin with surface factors",
                   "[twins][surface]", float, double) {
  for (layout l : {layout::model_default, layout::general}) {
    twins_for<TestType>(2.1, l, surface_correction::moment);
    twins_for<TestType>(3.1, l, surface_correction::moment);
  }
}

TEMPLATE_TEST_CASE("partial ranges equal the full range", "[twins][ranges]", float, double) {
  for (layout l : {layout::model_default, layout::general}) {
    ranges_for<TestType>(2.1, l);
    ranges_for<TestType>(3.1, l);
    ranges_for<TestType>(2.1, l, surface_correction::moment);
  }
}

// The lattice layout (slot k = lattice direction k, reference vectors per
// slot) and the general layout (per-slot arrays, bonds in index order) of the
// same body give the same pressure and force to round-off (the slots are
// summed in a different order, so not bitwise), for every isa.
TEMPLATE_TEST_CASE("lattice and general neighbour layouts agree", "[twins][layout]",
                   float, double) {
  using Real = TestType;
  for (double re : {2.1, 3.1}) {
    model<Real> m = build_lattice<Real>(irregular_spec(re));
    REQUIRE(m.lattice_layout);  // a lattice body gets the lattice layout by default
    lattice_spec sg = irregular_spec(re);
    sg.lattice_layout = false;
    model<Real> g = build_lattice<Real>(sg);
    REQUIRE(!g.lattice_layout);
    REQUIRE(g.n == m.n);
    std::mt19937_64 rng(31);
    state_opts o;
    o.large_fraction = 0.3;
    randomize(m, rng, o);
    for (std::size_t i = 0; i < m.n; ++i) {  // the same state by identity
      const std::size_t a = std::size_t(g.index_of_id[std::size_t(m.id[i])]);
      REQUIRE(g.x0[a] == m.x0[i]);
      REQUIRE(g.y0[a] == m.y0[i]);
      g.set_displacement(a, double(m.state().ux[i]), double(m.state().uy[i]), double(m.state().th[i]));
    }
    for (isa k : available_isas()) {
      INFO("isa " << isa_name(k) << " re " << re);
      forces_full(m, k);
      forces_full(g, k);
      std::size_t bit = 0;
      for (std::size_t i = 0; i < m.n; ++i) {
        const std::size_t a = std::size_t(g.index_of_id[std::size_t(m.id[i])]);
        const scales sc = scales_at(m, i, m.p.data());
        const double b = 2 * (m.slots + 8) * eps<Real>();  // two independent roundings
        // the same bond set: as many real slots, same neighbours by identity
        REQUIRE(real_slots(m, i) == real_slots(g, a));
        REQUIRE(std::abs(double(m.p[i]) - double(g.p[a])) <= b * sc.p);
        REQUIRE(std::abs(double(m.fx[i]) - double(g.fx[a])) <= b * sc.f);
        REQUIRE(std::abs(double(m.fy[i]) - double(g.fy[a])) <= b * sc.f);
        REQUIRE(std::abs(double(m.tq[i]) - double(g.tq[a])) <= b * sc.t);
        bit += same_bits(m.fx[i], g.fx[a]) && same_bits(m.fy[i], g.fy[a]) &&
               same_bits(m.tq[i], g.tq[a]) && same_bits(m.p[i], g.p[a]);
      }
      if (k == isa::scalar)
        std::printf("  %s re=%.1f lattice vs general layout: %zu/%zu particles bitwise equal\n",
                    sizeof(Real) == 8 ? "double" : "float ", re, bit, m.n);
    }
  }
}

// The SIMD pressure must be the scalar twin's bit for bit also when it is
// zero: a material with lambda = 0 (Poisson 0, allowed by from_engineering).
// The scalar twin computes p = -(lambda k) * acc = -0 * acc; a SIMD negation
// implemented as 0 - x gives +0 instead of -0 (xsimd 8.1's avx512f neg).
TEMPLATE_TEST_CASE("pressure of a lambda = 0 material: same sign of zero as the scalar twin",
                   "[twins][zero]", float, double) {
  using Real = TestType;
  lattice_spec s = rectangle_spec(7, 5, 2.1, 1.0, material::from_engineering("nu0", 20, 100, 0.0));
  model<Real> m = build_lattice<Real>(s);
  REQUIRE(m.materials[0].lambda == 0.0);
  std::mt19937_64 rng(5);
  randomize(m, rng, state_opts{});
  const std::size_t S = m.stride;
  avector<Real> pref(S), p(S);
  pressure_pass<Real>(isa::scalar, m.neighbours(), m.material_data(), m.state(), m.coeffs(),
                      pref.data(), 0, S);
  for (isa k : available_isas()) {
    pressure_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), p.data(), 0, S);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      REQUIRE(p[i] == Real(0));
      differ += same_bits(p[i], pref[i]) ? 0 : 1;
    }
    INFO("isa " << isa_name(k) << ": " << differ << " of " << m.n
                << " pressures are +0 where the scalar twin gives -0");
    CHECK(differ == 0);
  }
}

// The integrator's quarter-angle sin/cos (kernels/sincos.hpp, shared by the
// scalar twin and the SIMD kernels) over a wide range of accumulated
// rotations: (a) every isa equals the scalar twin bitwise, (b) the result of
// a lane does not depend on the other lanes of its batch (a shuffled copy
// gives the same value per particle), (c) it is accurate against libm in
// double: |error| <= 2 eps (|sin|, |cos| <= 1), for |theta| up to 2e3 rad in
// float and 1e5 rad in double (the documented range is 3e3 resp. 6e5 rad).
TEMPLATE_TEST_CASE("integrate_pass: quarter-angle sin/cos, lane independence and accuracy",
                   "[twins][sincos]", float, double) {
  using Real = TestType;
  const double th_max = sizeof(Real) == 8 ? 1e5 : 2e3;
  const std::size_t n = 64 * 64;
  const std::size_t S = n;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> U(-1, 1);
  avector<Real> th(S), zero(S, Real(0)), one(S, Real(1));
  for (std::size_t i = 0; i < n; ++i) {
    // a spread of magnitudes: small, moderate and large angles in every batch
    const int band = int(i % 4);
    const double a = band == 0 ? 1.0 : band == 1 ? 10.0 : band == 2 ? 300.0 : th_max;
    th[i] = Real(a * U(rng));
  }
  // special angles: multiples of pi/2 (quadrant boundaries) and their neighbours
  for (int k = -8; k <= 8; ++k) {
    const std::size_t i = std::size_t(k + 8) * 3;
    th[i] = Real(k * std::numbers::pi * 2);  // theta/4 = k pi/2
    th[i + 1] = std::nextafter(th[i], Real(1e9));
    th[i + 2] = std::nextafter(th[i], Real(-1e9));
  }
  const state_view<Real> sv{zero.data(), zero.data(), th.data(), zero.data(), one.data()};
  const material_view<Real> mv{zero.data(), zero.data(), zero.data(), zero.data()};
  const force_view<Real> f{zero.data(), zero.data(), zero.data()};
  const step_params<Real> sp{Real(1e-3)};
  auto run = [&](isa k, const state_view<Real>& s, avector<Real>& qs, avector<Real>& qc) {
    avector<Real> vx(S, 0), vy(S, 0), om(S, 0), ux(S), uy(S), tho(S);
    qs.assign(S, 0);
    qc.assign(S, 0);
    integrate_pass<Real>(k, mv, s, f, {vx.data(), vy.data(), om.data()},
                         {ux.data(), uy.data(), tho.data(), qs.data(), qc.data()}, sp, 0, S);
    for (std::size_t i = 0; i < S; ++i) REQUIRE(same_bits(tho[i], s.th[i]));  // om = 0
  };
  avector<Real> qs0, qc0;
  run(isa::scalar, sv, qs0, qc0);
  // (c) accuracy of the scalar twin against libm (double)
  double dmax = 0;
  std::int64_t umax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = double(th[i] * Real(0.25));
    const double es = std::sin(x), ec = std::cos(x);
    dmax = std::max({dmax, std::abs(double(qs0[i]) - es), std::abs(double(qc0[i]) - ec)});
    // ulp only where it means something (away from the zeros of sin, cos)
    if (std::abs(es) >= 0.1) umax = std::max(umax, ulp_diff(qs0[i], Real(es)));
    if (std::abs(ec) >= 0.1) umax = std::max(umax, ulp_diff(qc0[i], Real(ec)));
  }
  std::printf("  %s sincos.hpp vs libm, |theta| <= %.0e: max |error| %.2f eps, max %lld ulp from the rounded libm value where |value| >= 0.1\n",
              sizeof(Real) == 8 ? "double" : "float ", th_max, dmax / eps<Real>(), (long long)umax);
  CHECK(dmax <= 2 * eps<Real>());

  // lane-shuffled copy for (b)
  std::vector<std::size_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  avector<Real> th2(S);
  for (std::size_t i = 0; i < n; ++i) th2[i] = th[perm[i]];
  const state_view<Real> sv2{zero.data(), zero.data(), th2.data(), zero.data(), one.data()};
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    avector<Real> qs, qc, qs2, qc2;
    run(k, sv, qs, qc);
    run(k, sv2, qs2, qc2);
    std::size_t bit = 0, lane = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bit += (same_bits(qs[i], qs0[i]) && same_bits(qc[i], qc0[i])) ? 1 : 0;
      lane += (same_bits(qs2[i], qs[perm[i]]) && same_bits(qc2[i], qc[perm[i]])) ? 1 : 0;
    }
    std::printf("  %s %-6s sin/cos(theta/4): %zu/%zu bitwise with the scalar twin, %zu/%zu lane-independent\n",
                sizeof(Real) == 8 ? "double" : "float ", std::string(isa_name(k)).c_str(), bit, n,
                lane, n);
    CHECK(bit == n);
    CHECK(lane == n);
  }
}
