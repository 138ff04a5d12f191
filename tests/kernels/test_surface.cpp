// The surface correction (lattice.surface_correction = "volume" or "moment",
// model::set_surface_correction): the per-slot factors, what they do to the
// pressure of a homogeneous strain near the surface, and what the failure
// kernels do with them (they scale the stiffness of an intact bond: a broken
// bond, w = 0, carries nothing whatever its factor, a slipped one keeps its
// factors; the criterion compares stresses, not forces, with the strength).
#include <catch2/catch.hpp>

#include <cmath>

#include "kt_common.hpp"
#include "mpsquake/failure.hpp"

using namespace kt;

namespace {

template <class Real>
model<Real> block(double re, surface_correction sc) {
  lattice_spec s = rectangle_spec(24, 18, re);
  s.surface = sc;
  return build_lattice<Real>(s);
}

// n_i = sum of the weights of i's bonds (reference configuration)
template <class Real>
double number_density(const model<Real>& m, std::size_t i) {
  double n = 0;
  for (int k = 0; k < m.slots; ++k) {
    const std::size_t off = m.slot(k, i);
    if (std::size_t(m.nbr[off]) == i) continue;
    n += std::max(m.re * double(m.inv_r0[off]) - 1, 0.0);
  }
  return n;
}

template <class Real>
bool all_same(const avector<Real>& a, const avector<Real>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

// Homogeneous isotropic strain u = eps X about the block's centre.
template <class Real>
void dilate(model<Real>& m, double eps) {
  for (std::size_t i = 0; i < m.n; ++i)
    m.set_displacement(i, eps * (m.x0[i] - 12), eps * (m.y0[i] - 9), 0);
}

}  // namespace

TEMPLATE_TEST_CASE("surface factors: 1 in the bulk, 2 n0 / (n_i + n_j) on the skin, symmetric",
                   "[surface]", float, double) {
  using Real = TestType;
  for (double re : {2.1, 3.1}) {
    INFO("re " << re);
    const model<Real> m = block<Real>(re, surface_correction::volume);
    REQUIRE(m.bond_factor.size() == m.nbr.size());
    std::size_t skin = 0, bulk = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      const double ni = number_density(m, i);
      for (int k = 0; k < m.slots; ++k) {
        const std::size_t off = m.slot(k, i);
        const std::size_t j = std::size_t(m.nbr[off]);
        const Real f = m.bond_factor[off];
        if (j == i) {
          CHECK(f == Real(1));
          continue;
        }
        const double nj = number_density(m, j);
        const bool full = std::abs(ni - m.n0) < 1e-4 && std::abs(nj - m.n0) < 1e-4;
        if (full) {
          CHECK(f == Real(1));  // exactly: the bulk keeps its bits
          ++bulk;
        } else {
          CHECK(double(f) == Approx(2 * m.n0 / (ni + nj)).epsilon(1e-6));
          CHECK(f > Real(1));
          ++skin;
        }
        // the mirrored slot of j holds the same factor bit for bit
        bool found = false;
        for (int q = 0; q < m.slots; ++q)
          if (std::size_t(m.nbr[m.slot(q, j)]) == i) {
            CHECK(same_bits(m.bond_factor[m.slot(q, j)], f));
            found = true;
          }
        CHECK(found);
      }
    }
    CHECK(skin > 200);
    CHECK(bulk > 100);
    // "none" has no factors at all: the kernels run without them
    CHECK(block<Real>(re, surface_correction::none).bond_factor.empty());
  }
}

TEMPLATE_TEST_CASE("moment factors: 1 in the bulk, f_ij = f_ji and a_ij seen alike from both ends",
                   "[surface]", float, double) {
  using Real = TestType;
  for (double re : {2.1, 3.1}) {
    INFO("re " << re);
    const model<Real> m = block<Real>(re, surface_correction::moment);
    std::size_t skin = 0;
    Real fmin = 10, fmax = 0;
    for (std::size_t i = 0; i < m.n; ++i)
      for (int k = 0; k < m.slots; ++k) {
        const std::size_t off = m.slot(k, i);
        const std::size_t j = std::size_t(m.nbr[off]);
        if (j == i) continue;
        const bool full = std::abs(number_density(m, i) - m.n0) < 1e-4 &&
                          std::abs(number_density(m, j) - m.n0) < 1e-4;
        if (full) {
          CHECK(m.bond_factor[off] == Real(1));
          CHECK(m.press_factor[off] == Real(1));
          CHECK(m.press_factor_j[off] == Real(1));
          continue;
        }
        ++skin;
        fmin = std::min(fmin, m.bond_factor[off]);
        fmax = std::max(fmax, m.bond_factor[off]);
        for (int q = 0; q < m.slots; ++q)
          if (std::size_t(m.nbr[m.slot(q, j)]) == i) {
            const std::size_t o2 = m.slot(q, j);
            CHECK(same_bits(m.bond_factor[o2], m.bond_factor[off]));
            CHECK(same_bits(m.press_factor[o2], m.press_factor_j[off]));
            CHECK(same_bits(m.press_factor_j[o2], m.press_factor[off]));
          }
      }
    std::printf("moment factors re %.1f: %zu skin slots, f in [%.4f, %.4f]\n", re, skin, double(fmin),
                double(fmax));
    CHECK(skin > 200);
    CHECK(fmin > Real(0.2));
    CHECK(fmax < Real(5));
  }
}

TEMPLATE_TEST_CASE("surface factors follow a re-sort (by identity)", "[surface]", float, double) {
  using Real = TestType;
  model<Real> m = block<Real>(2.1, surface_correction::volume);
  const model<Real> ref = m;
  m.morton_sort(2.1);
  auto factor_of = [](const model<Real>& a, std::int32_t idi, std::int32_t idj) {
    const std::size_t i = std::size_t(a.index_of_id[std::size_t(idi)]);
    for (int k = 0; k < a.slots; ++k) {
      const std::size_t off = a.slot(k, i);
      if (a.id[std::size_t(a.nbr[off])] == idj && std::size_t(a.nbr[off]) != i) return a.bond_factor[off];
    }
    return Real(-1);
  };
  std::size_t checked = 0;
  for (std::size_t i = 0; i < ref.n; i += 7)
    for (int k = 0; k < ref.slots; ++k) {
      const std::size_t off = ref.slot(k, i);
      const std::size_t j = std::size_t(ref.nbr[off]);
      if (j == i) continue;
      CHECK(same_bits(factor_of(m, ref.id[i], ref.id[j]), ref.bond_factor[off]));
      ++checked;
    }
  CHECK(checked > 300);
}

// A homogeneous dilatation eps: the bulk pressure is -lambda 2 eps. Without
// the correction the skin's p falls to n_i / n0 of it (a corner to ~40 %);
// with it the skin is within a few percent. The failure criterion's
// sigma^n = p_ij - 2 mu c / |r0| then sees (nearly) the bulk stress on the
// skin: under tension the uncorrected skin looks stronger than the bulk, the
// corrected one does not.
TEMPLATE_TEST_CASE("surface correction: the pressure of a homogeneous dilatation near the surface",
                   "[surface][failure]", float, double) {
  using Real = TestType;
  const double eps = 1e-4;
  double worst[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const surface_correction sc =
        c == 0 ? surface_correction::none : c == 1 ? surface_correction::volume : surface_correction::moment;
    model<Real> m = block<Real>(2.1, sc);
    dilate(m, eps);
    bond_state<Real> bs = bond_state<Real>::from_model(m);
    const auto nv = bs.neighbours(m);
    avector<Real> p(m.stride);
    failure_pressure_pass<Real>(isa::scalar, nv, bs.view(), m.material_data(), m.state(), m.coeffs(),
                                p.data(), 0, m.stride);
    const double p_bulk = -double(m.lam[0]) * 2 * eps;
    for (std::size_t i = 0; i < m.n; ++i) worst[c] = std::max(worst[c], std::abs(double(p[i]) / p_bulk - 1));
    // the elastic kernels give the same p (the factor in w either way)
    avector<Real> pe(m.stride);
    pressure_pass<Real>(isa::scalar, m.neighbours(), m.material_data(), m.state(), m.coeffs(),
                        pe.data(), 0, m.stride);
    CHECK(all_same(p, pe));
  }
  std::printf("homogeneous dilatation, re 2.1 D: worst |p / p_bulk - 1| none %.3f, volume %.3f, "
              "moment %.2e\n", worst[0], worst[1], worst[2]);
  CHECK(worst[0] > 0.4);
  CHECK(worst[1] < 0.5 * worst[0]);
  // the moment fit gives the bulk pressure of any homogeneous strain at every
  // particle, corners included, to the rounding of the state
  CHECK(worst[2] < (sizeof(Real) == 8 ? 1e-9 : 2e-3));
}

TEMPLATE_TEST_CASE("surface correction: failure kernels with unbounded strength are the elastic ones; "
                   "a broken bond loses its factor, a slipped one keeps it",
                   "[surface][failure]", float, double) {
  using Real = TestType;
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    model<Real> m = block<Real>(2.1, surface_correction::moment);
    std::mt19937_64 rng(5);
    state_opts o;
    o.du = 1e-3;
    randomize(m, rng, o);
    bond_state<Real> bs = bond_state<Real>::from_model(m);
    const auto nv = bs.neighbours(m);
    REQUIRE(nv.factor != nullptr);  // the failure kernels are given the factors
    strength_arrays<Real> st = strength_arrays<Real>::from_model(m);
    for (auto& c : st.coh) c = Real(1e30);
    avector<Real> p(m.stride), fx(m.stride), fy(m.stride), tq(m.stride);
    failure_pressure_pass<Real>(k, nv, bs.view(), m.material_data(), m.state(), m.coeffs(), p.data(), 0,
                                m.stride);
    failure_force_pass<Real>(k, nv, bs.view(), {st.coh.data(), st.tanphi.data()}, m.material_data(),
                             m.state(), m.coeffs(), p.data(), {}, {}, {}, {fx.data(), fy.data(), tq.data()},
                             0, m.stride);
    avector<Real> pe(m.stride), gx(m.stride), gy(m.stride), gt(m.stride);
    pressure_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), pe.data(), 0, m.stride);
    force_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), pe.data(),
                     {gx.data(), gy.data(), gt.data()}, 0, m.stride);
    CHECK(all_same(p, pe));
    CHECK(all_same(fx, gx));
    CHECK(all_same(fy, gy));
    CHECK(all_same(tq, gt));

    // weak strength, pulled apart: bonds break (w = 0: no force, whatever
    // the factor) or slip (w kept, the factors too)
    for (auto& c : st.coh) c = Real(1e3);
    dilate(m, 1e-2);
    failure_pressure_pass<Real>(k, nv, bs.view(), m.material_data(), m.state(), m.coeffs(), p.data(), 0,
                                m.stride);
    failure_force_pass<Real>(k, nv, bs.view(), {st.coh.data(), st.tanphi.data()}, m.material_data(),
                             m.state(), m.coeffs(), p.data(), {}, {}, {}, {fx.data(), fy.data(), tq.data()},
                             0, m.stride);
    std::size_t broken = 0;
    for (std::size_t i = 0; i < m.n; ++i)
      for (int q = 0; q < m.slots; ++q) {
        const std::size_t off = m.slot(q, i);
        if (std::size_t(m.nbr[off]) == i) continue;
        if (bs.w[off] == Real(0)) {
          ++broken;
          CHECK(bs.w_initial[off] > Real(0));
        } else {
          CHECK(same_bits(bs.w[off], bs.w_initial[off]));
        }
      }
    CHECK(broken > m.n);
  }
}

// The kernels skip the factors on groups whose factors are all 1
// (neighbour_view::skin): bitwise what the corrected body computes there.
TEMPLATE_TEST_CASE("surface correction: skipping the factors off the skin changes no bit",
                   "[surface][twins]", float, double) {
  using Real = TestType;
  lattice_spec s = rectangle_spec(40, 30, 2.1);
  s.surface = surface_correction::moment;
  model<Real> m = build_lattice<Real>(s);
  std::size_t skin = 0;
  for (std::uint8_t g : m.skin_groups) skin += g;
  REQUIRE(skin > 0);
  REQUIRE(skin < m.skin_groups.size());  // some groups are bulk
  std::mt19937_64 rng(11);
  state_opts o;
  o.du = 1e-3;
  randomize(m, rng, o);
  for (isa k : available_isas()) {
    INFO("isa " << isa_name(k));
    neighbour_view<Real> nv = m.neighbours(), all = nv;
    REQUIRE(nv.skin != nullptr);
    all.skin = nullptr;
    avector<Real> p1(m.stride), p2(m.stride), f1x(m.stride), f1y(m.stride), f1t(m.stride), f2x(m.stride),
        f2y(m.stride), f2t(m.stride);
    pressure_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), p1.data(), 0, m.stride);
    pressure_pass<Real>(k, all, m.material_data(), m.state(), m.coeffs(), p2.data(), 0, m.stride);
    force_pass<Real>(k, nv, m.material_data(), m.state(), m.coeffs(), p1.data(), {f1x.data(), f1y.data(), f1t.data()},
                     0, m.stride);
    force_pass<Real>(k, all, m.material_data(), m.state(), m.coeffs(), p1.data(), {f2x.data(), f2y.data(), f2t.data()},
                     0, m.stride);
    CHECK(all_same(p1, p2));
    CHECK(all_same(f1x, f2x));
    CHECK(all_same(f1y, f2y));
    CHECK(all_same(f1t, f2t));
  }
}
