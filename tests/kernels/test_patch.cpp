// Patch test: a homogeneous deformation u = G (X - Xc), theta = the rotation
// part of G, on a 60 x 60 lattice (D = 2 m), re = 2.1 D and 3.1 D, for
// uniaxial x, uniaxial y, pure shear and a general non-symmetric gradient.
//
// Interior particles are those whose own neighbourhood and every neighbour's
// neighbourhood are complete (about 2 re from the boundary): the net force
// needs p_j of full-neighbourhood neighbours, so "farther than re" is not
// enough (p_j of a neighbour near the surface is lower).
//
//  * net force of interior particles: zero to round-off at |G| = 1e-3 (an
//    affine field makes opposite bonds cancel exactly, also nonlinearly);
//    the torque is zero to round-off for symmetric G;
//  * virial stress of interior particles = plane-strain Hooke stress
//    lambda tr(eps) I + 2 mu eps, to 1e-10 relative (double), in the linear
//    regime (|G| = 1e-11; at |G| = 1e-3 the geometric nonlinearity of the
//    current bond direction gives O(|G|) deviations, reported and bounded).
#include <catch2/catch.hpp>

#include "kt_common.hpp"

using namespace kt;

namespace {

struct gradient {
  const char* name;
  double g[2][2];  // per unit magnitude
};

const gradient cases[] = {
    {"uniaxial x", {{1, 0}, {0, 0}}},
    {"uniaxial y", {{0, 0}, {0, 1}}},
    {"pure shear", {{0, 1}, {1, 0}}},
    {"general", {{0.7, -0.4}, {1.1, -0.3}}},
};

template <class Real>
std::vector<char> interior_of(const model<Real>& m) {
  const int full = lattice_neighbours(m.re / m.D);
  std::vector<char> f1(m.n), f2(m.n, 0);
  for (std::size_t i = 0; i < m.n; ++i) f1[i] = real_slots(m, i) == full;
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!f1[i]) continue;
    bool ok = true;
    for (int k = 0; k < m.slots; ++k) {
      const std::size_t j = std::size_t(m.nbr[m.slot(k, i)]);
      if (j != i && !f1[j]) ok = false;
    }
    f2[i] = ok;
  }
  return f2;
}

template <class Real>
void apply(model<Real>& m, const gradient& c, double mag) {
  double G[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) G[a][b] = mag * c.g[a][b];
  const double w = 0.5 * (G[1][0] - G[0][1]);
  const double xc = 30 * m.D, yc = 30 * m.D;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double x = m.x0[i] - xc, y = m.y0[i] - yc;
    m.set_displacement(i, G[0][0] * x + G[0][1] * y, G[1][0] * x + G[1][1] * y, w);
  }
}

template <class Real>
void force_case(double re) {
  lattice_spec s = rectangle_spec(60, 60, re, 2.0);
  model<Real> m = build_lattice<Real>(s);
  REQUIRE(m.n == 3600);
  const auto inner = interior_of(m);
  std::size_t ninner = 0;
  for (char c : inner) ninner += std::size_t(c);
  REQUIRE(ninner > 2000);
  const double mag = 1e-3;
  const double KeD = force_unit(m) * mag;  // K |eps| D
  for (const gradient& c : cases) {
    apply(m, c, mag);
    forces_full(m, best_isa());
    const bool sym = c.g[0][1] == c.g[1][0];
    double fmax = 0, tmax = 0, fbound = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      if (!inner[i]) continue;
      const scales sc = scales_at(m, i, m.p.data(), true);
      const double b = (m.slots + 8) * eps<Real>();
      fmax = std::max({fmax, std::abs(double(m.fx[i])), std::abs(double(m.fy[i]))});
      tmax = std::max(tmax, std::abs(double(m.tq[i])));
      fbound = std::max(fbound, b * sc.f);
      INFO(c.name << " particle " << i << " at (" << m.x0[i] << ", " << m.y0[i] << "): f = ("
                  << m.fx[i] << ", " << m.fy[i] << "), t = " << m.tq[i] << ", K|eps|D = " << KeD);
      REQUIRE(std::abs(double(m.fx[i])) <= b * sc.f);
      REQUIRE(std::abs(double(m.fy[i])) <= b * sc.f);
      if (sym) REQUIRE(std::abs(double(m.tq[i])) <= b * sc.t);
    }
    // the general gradient with theta = w: torque is zero to first order in |G|
    if (!sym) CHECK(tmax <= 10 * mag * KeD * m.D);
    std::printf("  %s re=%.1f %-10s |G|=1e-3: interior max |f| = %.2e K|eps|D (round-off bound %.2e), max |t| = %.2e K|eps|D^2\n",
                sizeof(Real) == 8 ? "double" : "float ", re, c.name, fmax / KeD, fbound / KeD,
                tmax / (KeD * m.D));
  }
}

void stress_case(double re) {
  lattice_spec s = rectangle_spec(60, 60, re, 2.0);
  model<double> m = build_lattice<double>(s);
  const auto inner = interior_of(m);
  const material& mt = m.materials[0];
  std::vector<double> sxx(m.n), syy(m.n), sxy(m.n);
  for (double mag : {1e-11, 1e-3}) {
    for (const gradient& c : cases) {
      apply(m, c, mag);
      pressure_full(m, best_isa());
      virial_stress(m, sxx.data(), syy.data(), sxy.data());
      const double exx = mag * c.g[0][0], eyy = mag * c.g[1][1];
      const double exy = 0.5 * mag * (c.g[0][1] + c.g[1][0]);
      const double tr = exx + eyy;
      const double hxx = mt.lambda * tr + 2 * mt.mu * exx, hyy = mt.lambda * tr + 2 * mt.mu * eyy;
      const double hxy = 2 * mt.mu * exy;
      const double hn = std::max({std::abs(hxx), std::abs(hyy), std::abs(hxy)});
      double err = 0;
      for (std::size_t i = 0; i < m.n; ++i) {
        if (!inner[i]) continue;
        err = std::max({err, std::abs(sxx[i] - hxx), std::abs(syy[i] - hyy), std::abs(sxy[i] - hxy)});
      }
      const double rel = err / hn;
      std::printf("  double re=%.1f %-10s |G|=%.0e: virial vs Hooke, max rel. error %.2e (Hooke: sxx %.4g syy %.4g sxy %.4g Pa)\n",
                  re, c.name, mag, rel, hxx, hyy, hxy);
      INFO(c.name << " |G| = " << mag);
      if (mag < 1e-6)
        CHECK(rel <= 1e-10);
      else
        CHECK(rel <= 10 * mag);  // geometric nonlinearity: first order in the strain
    }
  }
}

}  // namespace

TEMPLATE_TEST_CASE("patch test: homogeneous strain gives no interior force", "[patch]", float,
                   double) {
  SECTION("re = 2.1 D") { force_case<TestType>(2.1); }
  SECTION("re = 3.1 D") { force_case<TestType>(3.1); }
}

TEST_CASE("patch test: interior virial stress is the plane-strain Hooke stress", "[patch][stress]") {
  SECTION("re = 2.1 D") { stress_case(2.1); }
  SECTION("re = 3.1 D") { stress_case(3.1); }
}
