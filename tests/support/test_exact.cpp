// Unit tests for tests/support/exact.{hpp,cpp} (Catch2 v2; main provided
// elsewhere).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "exact.hpp"

namespace ex = mpsquake::exact;
using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

// ============================================================================
// 1. wave speeds
// ============================================================================
TEST_CASE("exact: body-wave speeds", "[exact]") {
  const double E = 2.0e8, nu = 0.25, rho = 1800.0;
  const double lam = ex::lame_lambda(E, nu), mu = ex::shear_modulus(E, nu);
  CHECK(lam == Approx(mu).epsilon(1e-14));  // nu = 1/4 <=> lambda = mu
  const double vp = ex::plane_strain_vp(lam, mu, rho), vs = ex::vs(mu, rho);
  CHECK(vp == Approx(std::sqrt(3.0 * mu / rho)).epsilon(1e-14));
  CHECK(vs == Approx(std::sqrt(mu / rho)).epsilon(1e-14));
  for (double n : {0.0, 0.2, 0.3, 0.45, 0.49}) {
    const double l = ex::lame_lambda(E, n), m = ex::shear_modulus(E, n);
    CHECK(ex::plane_strain_vp(l, m, rho) / ex::vs(m, rho) ==
          Approx(std::sqrt((2.0 - 2.0 * n) / (1.0 - 2.0 * n))).epsilon(1e-13));
  }
}

// ============================================================================
// 2. Rayleigh waves
// ============================================================================
TEST_CASE("exact: Rayleigh speed ratio", "[exact][rayleigh]") {
  // nu = 1/4: closed form xi^2 = 2 - 2/sqrt(3)
  CHECK(std::abs(ex::rayleigh_speed_ratio(0.25) -
                 std::sqrt(2.0 - 2.0 / std::sqrt(3.0))) < 1e-14);
  CHECK(ex::rayleigh_speed_ratio(0.25) == Approx(0.919402).margin(5e-7));
  CHECK(ex::rayleigh_speed_ratio(0.40) == Approx(0.9422).margin(1e-4));
  CHECK(ex::rayleigh_speed_ratio(0.49) == Approx(0.9532).margin(1e-3));
  CHECK(ex::rayleigh_speed_ratio(0.0) == Approx(0.874032).margin(1e-6));
  CHECK(ex::rayleigh_speed_ratio(0.5) == Approx(0.955313).margin(1e-6));

  // Residual of the rationalised Rayleigh cubic
  //   x^3 - 8x^2 + (24 - 16 kk2) x - 16 (1 - kk2) = 0,  x = xi^2,
  // an independent form of the equation.
  double prev = 0.0;
  for (int i = 0; i <= 29; ++i) {
    const double nu = (i - 19) / 20.0;  // -0.95 ... 0.50 exactly
    const double xi = ex::rayleigh_speed_ratio(nu);
    const double kk2 = (1.0 - 2.0 * nu) / (2.0 - 2.0 * nu);
    const double x = xi * xi;
    const double cubic = ((x - 8.0) * x + (24.0 - 16.0 * kk2)) * x -
                         16.0 * (1.0 - kk2);
    CHECK(std::abs(cubic) < 1e-13);
    CHECK(xi > 0.0);
    CHECK(xi < 1.0);
    CHECK(xi > prev);  // monotone in nu
    prev = xi;
  }
  CHECK_THROWS_AS(ex::rayleigh_speed_ratio(0.6), std::invalid_argument);
  CHECK_THROWS_AS(ex::rayleigh_speed_ratio(-1.0), std::invalid_argument);
}

namespace {

// 4th-order central first derivative.
template <class F>
double d1(F&& f, double x, double h) {
  return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) /
         (12 * h);
}
// 4th-order central second derivative.
template <class F>
double d2(F&& f, double x, double h) {
  return (-f(x + 2 * h) + 16 * f(x + h) - 30 * f(x) + 16 * f(x - h) -
          f(x - 2 * h)) /
         (12 * h * h);
}

struct stresses { double sxx, syy, sxy; };

stresses fd_stress(const ex::rayleigh_mode& m, double x, double y, double h) {
  auto ux = [&](double xx, double yy) { return m.displacement(xx, yy)[0]; };
  auto uy = [&](double xx, double yy) { return m.displacement(xx, yy)[1]; };
  const double uxx = d1([&](double t) { return ux(t, y); }, x, h);
  const double uxy = d1([&](double t) { return ux(x, t); }, y, h);
  const double uyx = d1([&](double t) { return uy(t, y); }, x, h);
  const double uyy = d1([&](double t) { return uy(x, t); }, y, h);
  const double div = uxx + uyy;
  return {m.lambda * div + 2 * m.mu * uxx, m.lambda * div + 2 * m.mu * uyy,
          m.mu * (uxy + uyx)};
}

}  // namespace

TEST_CASE("exact: Rayleigh eigenfunction", "[exact][rayleigh]") {
  const double rho = 2000.0, E = 1.0e8;
  for (double nu : {0.25, 0.40, 0.49}) {
    const double lam = ex::lame_lambda(E, nu), mu = ex::shear_modulus(E, nu);
    const double wavelength = 3.0;
    const double k = 2 * pi / wavelength;
    const auto m = ex::rayleigh_mode::make(lam, mu, rho, k);
    CAPTURE(nu);
    CHECK(m.xi == ex::rayleigh_speed_ratio(nu));
    CHECK(m.omega == Approx(m.xi * m.vs * k).epsilon(1e-15));
    CHECK(m.at_depth(0.0).W == Approx(1.0).epsilon(1e-14));
    CHECK(m.s() > 0.0);
    CHECK(m.q() > m.s());

    // traction-free surface, by finite differences of the eigenfunction
    const double scale = mu * k;  // stress scale for unit surface amplitude
    const double hfd = 1e-3 / k;
    for (double x : {0.1, 0.37, 1.3, 2.2}) {
      const stresses s = fd_stress(m, x, 0.0, hfd);
      CAPTURE(x, s.syy, s.sxy, s.sxx);
      CHECK(std::abs(s.syy) / scale < 1e-8);
      CHECK(std::abs(s.sxy) / scale < 1e-8);
    }
    // sigma_xx is not zero at the surface (sanity: the check above is not
    // vacuous).
    CHECK(std::abs(fd_stress(m, 0.37, 0.0, hfd).sxx) / scale > 0.1);

    // Equations of motion in the interior:
    // (lambda + mu) grad div u + mu lap u + rho omega^2 u = 0.
    {
      const double h2 = 1e-2 / k;
      for (double y : {-0.1 * wavelength, -0.4 * wavelength, -wavelength}) {
        const double x = 0.41;
        auto ux = [&](double xx, double yy) { return m.displacement(xx, yy)[0]; };
        auto uy = [&](double xx, double yy) { return m.displacement(xx, yy)[1]; };
        const double ux_xx = d2([&](double t) { return ux(t, y); }, x, h2);
        const double ux_yy = d2([&](double t) { return ux(x, t); }, y, h2);
        const double uy_xx = d2([&](double t) { return uy(t, y); }, x, h2);
        const double uy_yy = d2([&](double t) { return uy(x, t); }, y, h2);
        const double ux_xy = d1(
            [&](double t) { return d1([&](double r) { return ux(r, t); }, x, h2); },
            y, h2);
        const double uy_xy = d1(
            [&](double t) { return d1([&](double r) { return uy(r, t); }, x, h2); },
            y, h2);
        const auto u = m.displacement(x, y);
        const double rw2 = rho * m.omega * m.omega;
        const double rx = (lam + mu) * (ux_xx + uy_xy) + mu * (ux_xx + ux_yy) +
                          rw2 * u[0];
        const double ry = (lam + mu) * (ux_xy + uy_yy) + mu * (uy_xx + uy_yy) +
                          rw2 * u[1];
        const double amp = std::hypot(m.at_depth(-y).U, m.at_depth(-y).W);
        CAPTURE(y, rx, ry, amp);
        CHECK(std::abs(rx) / (rw2 * amp) < 1e-7);
        CHECK(std::abs(ry) / (rw2 * amp) < 1e-7);
      }
    }

    // Decay with depth: W > 0 everywhere, U changes sign exactly once, both
    // decay, and the far-field decay rate is e^{-s z}.
    int sign_changes = 0;
    double z_change = 0.0;
    double prevU = m.at_depth(0.0).U;
    CHECK(prevU > 0.0);
    for (int i = 1; i <= 4000; ++i) {
      const double z = i * 5.0 * wavelength / 4000.0;
      const auto a = m.at_depth(z);
      CHECK(a.W > 0.0);
      if ((a.U < 0.0) != (prevU < 0.0)) {
        ++sign_changes;
        z_change = z;
      }
      prevU = a.U;
      if (z > 0.3 * wavelength) {
        const auto b = m.at_depth(z + 0.01 * wavelength);
        CHECK(std::abs(b.W) < std::abs(a.W));
      }
    }
    CHECK(sign_changes == 1);
    CHECK(z_change > 0.1 * wavelength);
    CHECK(z_change < 0.3 * wavelength);
    const auto far1 = m.at_depth(5.0 * wavelength);
    const auto far2 = m.at_depth(6.0 * wavelength);
    CHECK(far2.W / far1.W == Approx(std::exp(-m.s() * wavelength)).epsilon(1e-4));
    CHECK(std::abs(m.at_depth(3.0 * wavelength).W) < 0.05);
    CHECK(std::abs(m.at_depth(3.0 * wavelength).U) < 0.05);
  }

  // nu = 1/4: classic H/V ratio 0.681 at the surface, U sign change at
  // z = ln((2 - xi^2)/(2 q s/k^2)) / (q - s) = 0.1925 wavelength.
  {
    const double k = 1.0;
    const auto m = ex::rayleigh_mode::make(1.0, 1.0, 1.0, k);  // lambda = mu
    CHECK(m.at_depth(0.0).U == Approx(0.6812).margin(2e-4));
    const double x2 = m.xi * m.xi;
    const double z0 =
        std::log((2.0 - x2) / (2.0 * m.q() * m.s())) / (m.q() - m.s());
    CHECK(std::abs(m.at_depth(z0).U) < 1e-14);
    CHECK(z0 * k / (2 * pi) == Approx(0.1925).margin(2e-4));
  }

  // The traction check can fail: a slightly wrong speed leaves sigma_yy != 0.
  {
    auto m = ex::rayleigh_mode::make(1.0, 1.0, 1.0, 1.0);
    m.xi *= 1.001;
    m.omega = m.xi * m.vs * m.k;
    const stresses s = fd_stress(m, 0.37, 0.0, 1e-3);
    CHECK(std::abs(s.syy) > 1e-4);
  }
}

// ============================================================================
// 3. cantilever beams
// ============================================================================
namespace {

// Independent reference: Timoshenko beam FEM (2-node elements, linear w and
// theta, one-point shear integration, consistent mass), clamped at x = 0.
// The n-th eigenvalue of K x = w^2 M x is located by bisection on the Sturm
// count (number of negative pivots of K - sigma M, banded LDL^T).
struct fem_beam {
  int ne;
  double L, EI, kGA, rhoA, rhoI;
  static constexpr int bw = 3;  // half bandwidth with DOF order (w, theta)
  std::vector<std::array<double, bw + 1>> K, M;  // K[i][d] = K(i, i + d)

  fem_beam(int ne_, double L_, double EI_, double kGA_, double rhoA_,
           double rhoI_)
      : ne(ne_), L(L_), EI(EI_), kGA(kGA_), rhoA(rhoA_), rhoI(rhoI_) {
    const int n = 2 * ne;
    K.assign(n, {});
    M.assign(n, {});
    const double le = L / ne;
    const double B[4] = {-1.0 / le, -0.5, 1.0 / le, -0.5};
    for (int e = 0; e < ne; ++e) {
      double ke[4][4] = {}, me[4][4] = {};
      ke[1][1] += EI / le; ke[3][3] += EI / le;
      ke[1][3] -= EI / le; ke[3][1] -= EI / le;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) ke[i][j] += kGA * le * B[i] * B[j];
      const double mw = rhoA * le / 6.0, mt = rhoI * le / 6.0;
      me[0][0] = me[2][2] = 2 * mw; me[0][2] = me[2][0] = mw;
      me[1][1] = me[3][3] = 2 * mt; me[1][3] = me[3][1] = mt;
      // global DOF of local dof: node e -> 2(e-1)+{0,1}; node 0 is clamped
      int g[4] = {2 * (e - 1), 2 * (e - 1) + 1, 2 * e, 2 * e + 1};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          if (g[i] < 0 || g[j] < 0 || g[j] < g[i]) continue;
          K[g[i]][g[j] - g[i]] += ke[i][j];
          M[g[i]][g[j] - g[i]] += me[i][j];
        }
    }
  }

  // number of eigenvalues w^2 < sigma
  int count_below(double sigma) const {
    const int n = 2 * ne;
    // A = K - sigma M, lower band stored as Lw[i][d] = L(i, i - d)
    std::vector<std::array<double, bw + 1>> Lw(n);
    std::vector<double> D(n);
    int neg = 0;
    for (int i = 0; i < n; ++i) {
      for (int d = bw; d >= 1; --d) {
        const int j = i - d;
        if (j < 0) { Lw[i][d] = 0.0; continue; }
        double a = K[j][d] - sigma * M[j][d];  // A(i, j) = A(j, i)
        for (int k = std::max(0, i - bw); k < j; ++k)
          a -= Lw[i][i - k] * Lw[j][j - k] * D[k];
        Lw[i][d] = a / D[j];
      }
      double a = K[i][0] - sigma * M[i][0];
      for (int k = std::max(0, i - bw); k < i; ++k)
        a -= Lw[i][i - k] * Lw[i][i - k] * D[k];
      D[i] = a;
      if (a < 0.0) ++neg;
    }
    return neg;
  }

  double omega(int mode, double guess) const {
    double lo = 0.0, hi = guess * guess;
    while (count_below(hi) < mode) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      if (count_below(mid) >= mode) hi = mid; else lo = mid;
    }
    return std::sqrt(0.5 * (lo + hi));
  }
};

// Two Richardson steps (h^2, h^4) on meshes ne, 2ne, 4ne.
double fem_reference(int mode, double L, double h, double E, double G,
                     double rho, double kappa, int ne) {
  const double A = h, I = h * h * h / 12.0;
  const double guess = 2.0 * ex::euler_bernoulli_cantilever_omega(mode, L, h, E, rho);
  double w[3];
  for (int i = 0; i < 3; ++i)
    w[i] = fem_beam(ne << i, L, E * I, kappa * G * A, rho * A, rho * I)
               .omega(mode, guess);
  const double r1 = (4 * w[1] - w[0]) / 3, r2 = (4 * w[2] - w[1]) / 3;
  return (16 * r2 - r1) / 15;
}

}  // namespace

TEST_CASE("exact: Euler-Bernoulli cantilever", "[exact][beam]") {
  const double table[] = {1.8751040687, 4.6940911330, 7.8547574382,
                          10.9955407349, 14.1371683910};
  for (int n = 1; n <= 5; ++n) {
    const double bl = ex::euler_bernoulli_cantilever_betaL(n);
    CHECK(bl == Approx(table[n - 1]).margin(1e-10));
    CHECK(std::abs(1.0 + std::cos(bl) * std::cosh(bl)) <
          1e-15 * std::cosh(bl) * 8);
  }
  // high modes -> (2n - 1) pi / 2
  CHECK(ex::euler_bernoulli_cantilever_betaL(20) ==
        Approx(39 * pi / 2).epsilon(1e-15));
  // omega = (beta L)^2 / L^2 sqrt(E I / (rho A))
  const double L = 2.0, h = 0.1, E = 7e10, rho = 2700;
  CHECK(ex::euler_bernoulli_cantilever_omega(1, L, h, E, rho) ==
        Approx(table[0] * table[0] / (L * L) *
               std::sqrt(E * (h * h * h / 12) / (rho * h)))
            .epsilon(2e-10));  // table rounded to 1e-10
  CHECK_THROWS_AS(ex::euler_bernoulli_cantilever_betaL(0), std::invalid_argument);
}

TEST_CASE("exact: shear coefficient and cut-off", "[exact][beam]") {
  CHECK(ex::shear_coefficient_rectangle(0.0) == Approx(10.0 / 12.0).epsilon(1e-15));
  CHECK(ex::shear_coefficient_rectangle(0.3) == Approx(13.0 / 15.3).epsilon(1e-15));
  CHECK(ex::shear_coefficient_rectangle(0.25) == Approx(12.5 / 14.75).epsilon(1e-15));
  const double h = 0.2, G = 1e9, rho = 2000, kap = 5.0 / 6.0;
  CHECK(ex::timoshenko_cutoff_omega(h, G, rho, kap) ==
        Approx(std::sqrt(kap * G * h / (rho * h * h * h / 12))).epsilon(1e-14));
}

TEST_CASE("exact: Timoshenko cantilever, slender limit", "[exact][beam]") {
  const double nu = 0.25, E = 1e9, G = E / (2 * (1 + nu)), rho = 2000;
  const double Ep = E / (1 - nu * nu);  // plane strain
  const double kap = ex::shear_coefficient_rectangle(nu);
  for (int n = 1; n <= 3; ++n) {
    const double h = 0.01, L = 1000 * h;
    const double wt = ex::timoshenko_cantilever_omega(n, L, h, Ep, G, rho, kap);
    const double we = ex::euler_bernoulli_cantilever_omega(n, L, h, Ep, rho);
    CAPTURE(n, wt / we);
    CHECK(std::abs(wt / we - 1.0) < 1e-5 * n * n);
    CHECK(wt < we);  // shear and rotary inertia always lower the frequency
  }
  // nearly rigid in shear, negligible rotary inertia -> EB to high accuracy
  {
    const double h = 1e-4, L = 1.0;
    const double wt = ex::timoshenko_cantilever_omega(1, L, h, E, 1e6 * E, rho, 1.0);
    const double we = ex::euler_bernoulli_cantilever_omega(1, L, h, E, rho);
    CHECK(wt / we == Approx(1.0).epsilon(1e-8));
  }
}

TEST_CASE("exact: Timoshenko cantilever vs independent FEM", "[exact][beam]") {
  const double nu = 0.3, E = 2.1e11, G = E / (2 * (1 + nu)), rho = 7850;
  const double kap = ex::shear_coefficient_rectangle(nu);

  // L/h = 10, first mode: literature / reference value.  For a cantilever the
  // Timoshenko correction is ~0.8 % (much smaller than the ~1.7 % of the
  // simply-supported beam because (beta_1 L)^2 = 3.52 << pi^2).
  {
    const double h = 0.1, L = 1.0;
    const double wt = ex::timoshenko_cantilever_omega(1, L, h, E, G, rho, kap);
    const double we = ex::euler_bernoulli_cantilever_omega(1, L, h, E, rho);
    const double wf = fem_reference(1, L, h, E, G, rho, kap, 100);
    CAPTURE(wt / we, wf / we);
    CHECK(wt / wf == Approx(1.0).epsilon(1e-8));
    CHECK(wt / we == Approx(0.99225).margin(5e-5));
    // plane strain E' = E/(1 - nu^2) with the same G
    const double Ep = E / (1 - nu * nu);
    const double wtp = ex::timoshenko_cantilever_omega(1, L, h, Ep, G, rho, kap);
    const double wep = ex::euler_bernoulli_cantilever_omega(1, L, h, Ep, rho);
    const double wfp = fem_reference(1, L, h, Ep, G, rho, kap, 100);
    CHECK(wtp / wfp == Approx(1.0).epsilon(1e-8));
    CHECK(wtp / wep < wt / we);  // E'/G larger -> larger shear effect
  }

  // Several modes and slenderness ratios, including frequencies above the
  // cut-off sqrt(kappa G A / (rho I)) (second spectrum) for the thick beams.
  int above_cutoff = 0;
  for (double LH : {20.0, 5.0, 2.0}) {
    const double h = 0.1, L = LH * h;
    const double wc = ex::timoshenko_cutoff_omega(h, G, rho, kap);
    double prev = 0.0;
    for (int n = 1; n <= 6; ++n) {
      const double wt = ex::timoshenko_cantilever_omega(n, L, h, E, G, rho, kap);
      const double wf = fem_reference(n, L, h, E, G, rho, kap, 200);
      CAPTURE(LH, n, wt, wf, wc);
      CHECK(wt / wf == Approx(1.0).epsilon(1e-7));
      CHECK(wt > prev);
      prev = wt;
      if (wt > wc) ++above_cutoff;
    }
  }
  CHECK(above_cutoff >= 2);
  CHECK_THROWS_AS(ex::timoshenko_cantilever_omega(0, 1, 0.1, E, G, rho, kap),
                  std::invalid_argument);
}

// ============================================================================
// 4. layered soil
// ============================================================================
namespace {

// Independent reference: Thomson-Haskell propagator in (u, tau) form.
// Across a layer:  u_b = u_t cos kH + tau_t sin kH / (k M)
//                  tau_b = -k M u_t sin kH + tau_t cos kH.
// At the base, u = E + F and tau = i k M (E - F).
cd propagator_transfer(double omega, const std::vector<ex::layer>& ls,
                       const ex::halfspace& b, ex::base_reference ref) {
  cd u = 1.0, tau = 0.0;
  for (const auto& l : ls) {
    const cd k = ex::complex_wavenumber(l.rho, l.modulus, l.h, l.a1, l.a2, omega);
    const cd M = ex::complex_modulus(l.modulus, l.h, l.a2, omega);
    const cd c = std::cos(k * l.thickness), s = std::sin(k * l.thickness);
    const cd un = u * c + tau * s / (k * M);
    const cd tn = -k * M * u * s + tau * c;
    u = un;
    tau = tn;
  }
  const cd kb = ex::complex_wavenumber(b.rho, b.modulus, b.h, b.a1, b.a2, omega);
  const cd Mb = ex::complex_modulus(b.modulus, b.h, b.a2, omega);
  const cd E = 0.5 * (u + tau / (cd(0, 1) * kb * Mb));
  return ref == ex::base_reference::outcrop ? 1.0 / (2.0 * E) : 1.0 / u;
}

}  // namespace

TEST_CASE("exact: complex moduli and wavenumber", "[exact][layered]") {
  const double rho = 1800, G = 7.2e7, h = 0.05, a1 = 0.6, a2 = 0.002;
  for (double w : {0.5, 6.0, 60.0}) {
    const cd k = ex::complex_wavenumber(rho, G, h, a1, a2, w);
    const cd Ms = ex::complex_modulus(G, h, a2, w);
    const cd rs = rho * cd(1.0, -a1 * h / w);
    CHECK(std::abs(k * k * Ms - w * w * rs) < 1e-12 * std::abs(w * w * rs));
    CHECK(Ms == cd(G, G * w * a2 * h));
    CHECK(k.real() > 0.0);
    CHECK(k.imag() < 0.0);  // attenuation for e^{i w t}
  }
}

TEST_CASE("exact: layered transfer, uniform material", "[exact][layered]") {
  // Layers of the same material as the half-space: T = exp(-i w H / V),
  // |T| = 1, pure delay (outcrop "2E" convention).
  const double rho = 2000, G = 8e7, V = std::sqrt(G / rho);
  std::vector<ex::layer> ls = {{7.0, rho, G}, {13.0, rho, G}, {5.0, rho, G}};
  const ex::halfspace base{rho, G};
  const double H = 25.0;
  for (double f : {0.1, 1.0, 3.3, 10.0, 27.0}) {
    const double w = 2 * pi * f;
    const cd T = ex::layered_transfer(w, ls, base);
    CHECK(std::abs(T) == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(T - std::exp(cd(0, -w * H / V))) < 1e-11);
    // within convention, one homogeneous column: 1/cos(kH)
    const cd Tw = ex::layered_transfer(w, ls, base, ex::base_reference::within);
    if (std::abs(std::cos(w * H / V)) > 1e-3)
      CHECK(std::abs(Tw * std::cos(w * H / V) - 1.0) < 1e-10);
  }
  CHECK(ex::layered_transfer(0.0, ls, base) == cd(1.0, 0.0));
  const cd Tp = ex::layered_transfer(3.0, ls, base);
  CHECK(ex::layered_transfer(-3.0, ls, base) == std::conj(Tp));
}

TEST_CASE("exact: layered transfer, resonances of a layer", "[exact][layered]") {
  const double rho = 1800, Vs = 200, G = rho * Vs * Vs, H = 20;
  const double rhob = 2200, Vb = 800, Gb = rhob * Vb * Vb;
  const std::vector<ex::layer> ls = {{H, rho, G}};
  const ex::halfspace base{rhob, Gb};
  const double Zratio = (rhob * Vb) / (rho * Vs);  // 1/alpha
  auto absT = [&](double f) { return std::abs(ex::layered_transfer(2 * pi * f, ls, base)); };
  for (int n = 1; n <= 4; ++n) {
    const double fn = (2 * n - 1) * Vs / (4 * H);
    CAPTURE(n, fn);
    // peak value = impedance ratio, exactly at f_n
    CHECK(absT(fn) == Approx(Zratio).epsilon(1e-12));
    // f_n is a local maximum: golden-section search in [0.8 fn, 1.2 fn]
    double a = 0.8 * fn, b = 1.2 * fn;
    const double g = (std::sqrt(5.0) - 1) / 2;
    double c = b - g * (b - a), d = a + g * (b - a);
    for (int it = 0; it < 200 && b - a > 1e-12 * fn; ++it) {
      if (absT(c) > absT(d)) { b = d; } else { a = c; }
      c = b - g * (b - a);
      d = a + g * (b - a);
    }
    CHECK(0.5 * (a + b) == Approx(fn).epsilon(1e-6));
    // and the closed form |T| = 1/sqrt(cos^2 kH + alpha^2 sin^2 kH)
    for (double fr : {0.3, 0.77, 1.0}) {
      const double kH = 2 * pi * fr * fn * H / Vs;
      const double al = 1.0 / Zratio;
      CHECK(absT(fr * fn) ==
            Approx(1.0 / std::sqrt(std::pow(std::cos(kH), 2) +
                                   al * al * std::pow(std::sin(kH), 2)))
                .epsilon(1e-12));
    }
  }
  // Undamped layer on a (nearly) rigid base: T -> 1/cos(kH), sharp peaks.
  const ex::halfspace rigid{rhob * 1e6, Gb * 1e6};  // impedance x 1e6
  for (int n = 1; n <= 3; ++n) {
    const double fn = (2 * n - 1) * Vs / (4 * H);
    CHECK(std::abs(ex::layered_transfer(2 * pi * fn, ls, rigid)) > 1e6);
    CHECK(std::abs(ex::layered_transfer(2 * pi * 0.999 * fn, ls, rigid)) <
          std::abs(ex::layered_transfer(2 * pi * fn, ls, rigid)));
  }
  for (double f : {1.0, 4.0, 9.3}) {
    const double kH = 2 * pi * f * H / Vs;
    const cd T = ex::layered_transfer(2 * pi * f, ls, rigid);
    CHECK(std::abs(T * std::cos(kH) - 1.0) < 1e-5);
  }
  // P waves: same machinery with the constrained modulus; resonance Vp/(4H)
  const double nu = 1.0 / 3.0, M = G * (2 - 2 * nu) / (1 - 2 * nu);
  const double Vp = std::sqrt(M / rho);
  const std::vector<ex::layer> lp = {{H, rho, M}};
  const cd Tp = ex::layered_transfer(2 * pi * Vp / (4 * H), lp,
                                     ex::halfspace{rhob * 1e6, 1e6 * rhob * 4 * Vb * Vb});
  CHECK(std::abs(Tp) > 1e6);
}

TEST_CASE("exact: damped layer on rigid base, 1/cos(k* H)", "[exact][layered]") {
  const double rho = 1900, Vs = 250, G = rho * Vs * Vs, H = 30;
  // Rayleigh damping h = 0.02 at f1 = 1 Hz and f2 = 10 Hz:
  // a1 = 2 w1 w2/(w1 + w2), a2 = 2/(w1 + w2) (per unit h).
  const double w1 = 2 * pi * 1.0, w2 = 2 * pi * 10.0, h = 0.02;
  const double a1 = 2 * w1 * w2 / (w1 + w2), a2 = 2 / (w1 + w2);
  const std::vector<ex::layer> ls = {{H, rho, G, h, a1, a2}};
  const ex::halfspace base{2300, 2300 * 900.0 * 900.0};
  const ex::halfspace rigid{2300 * 1e9, 2300 * 900.0 * 900.0 * 1e9};
  for (double f : {0.2, 1.0, Vs / (4 * H), 3.0, 3 * Vs / (4 * H), 7.7}) {
    const double w = 2 * pi * f;
    const cd k = ex::complex_wavenumber(rho, G, h, a1, a2, w);
    const cd ref = 1.0 / std::cos(k * H);
    CAPTURE(f);
    // within convention: exact for any half-space
    const cd Tw = ex::layered_transfer(w, ls, base, ex::base_reference::within);
    CHECK(std::abs(Tw - ref) < 1e-12 * std::abs(ref));
    // outcrop convention over a rigid base -> same
    const cd To = ex::layered_transfer(w, ls, rigid);
    CHECK(std::abs(To - ref) < 1e-6 * std::abs(ref));
  }
  // damping check: at f1 = Vs/(4H) (between the two anchor frequencies the
  // Rayleigh damping ratio is xi(w) = h (a1/(2w) + a2 w/2) <= h),
  // |T| ~ 2/(pi xi).
  const double f1 = Vs / (4 * H), wr = 2 * pi * f1;
  const double xi = h * (a1 / (2 * wr) + a2 * wr / 2);
  CHECK(xi < h);
  const double peak = std::abs(ex::layered_transfer(wr, ls, rigid));
  CHECK(peak == Approx(2.0 / (pi * xi)).epsilon(0.02));
}

TEST_CASE("exact: layered transfer vs independent propagator", "[exact][layered]") {
  // damped three-layer profile over a damped half-space
  const std::vector<ex::layer> ls = {
      {4.0, 1700, 1700 * 120.0 * 120.0, 0.05, 2.0, 0.003},
      {11.0, 1850, 1850 * 260.0 * 260.0, 0.03, 1.5, 0.002},
      {23.0, 2000, 2000 * 410.0 * 410.0, 0.02, 1.0, 0.001}};
  const ex::halfspace base{2300, 2300 * 1100.0 * 1100.0, 0.01, 0.5, 0.0005};
  for (double f : {0.05, 0.7, 1.9, 4.4, 12.0, 25.0}) {
    const double w = 2 * pi * f;
    for (auto ref : {ex::base_reference::outcrop, ex::base_reference::within}) {
      const cd T = ex::layered_transfer(w, ls, base, ref);
      const cd P = propagator_transfer(w, ls, base, ref);
      CAPTURE(f, T, P);
      CHECK(std::abs(T - P) < 1e-10 * std::abs(P));
    }
  }
  // splitting a layer into sub-layers changes nothing
  std::vector<ex::layer> split = {ls[0], ls[1], ls[2], ls[2]};
  split[2].thickness = 9.0;
  split[3].thickness = 14.0;
  for (double f : {0.7, 4.4, 12.0}) {
    const cd a = ex::layered_transfer(2 * pi * f, ls, base);
    const cd b = ex::layered_transfer(2 * pi * f, split, base);
    CHECK(std::abs(a - b) < 1e-11 * std::abs(a));
  }
}
