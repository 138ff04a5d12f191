// mpsquake -- exact / analytic reference solutions (see exact.hpp for the
// formulas and their sources).
#include "exact.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace mpsquake::exact {

namespace {

// Bisection on [lo, hi] with f(lo), f(hi) of opposite sign, down to adjacent
// doubles (or until f is exactly zero).
template <class F>
double bisect(F&& f, double lo, double hi) {
  double flo = f(lo);
  double fhi = f(hi);
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  if ((flo < 0.0) == (fhi < 0.0))
    throw std::logic_error("mpsquake::exact: root not bracketed");
  for (int it = 0; it < 2000; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double fm = f(mid);
    if (fm == 0.0) return mid;
    if ((fm < 0.0) == (flo < 0.0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

// ---- 1. wave speeds ---------------------------------------------------------

double plane_strain_vp(double lambda, double mu, double rho) {
  require(rho > 0.0 && lambda + 2.0 * mu > 0.0, "plane_strain_vp: bad input");
  return std::sqrt((lambda + 2.0 * mu) / rho);
}

double vs(double mu, double rho) {
  require(rho > 0.0 && mu >= 0.0, "vs: bad input");
  return std::sqrt(mu / rho);
}

double lame_lambda(double E, double nu) {
  require(nu > -1.0 && nu < 0.5, "lame_lambda: nu must be in (-1, 0.5)");
  return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
}

double shear_modulus(double E, double nu) {
  require(nu > -1.0, "shear_modulus: nu must be > -1");
  return E / (2.0 * (1.0 + nu));
}

// ---- 2. Rayleigh waves ------------------------------------------------------

double rayleigh_speed_ratio_from_kk2(double kk2) {
  require(kk2 >= 0.0 && kk2 < 0.75,
          "rayleigh_speed_ratio: (Vs/Vp)^2 must be in [0, 3/4)");
  auto f = [kk2](double xi) {
    const double x = xi * xi;
    const double a = 2.0 - x;
    return a * a - 4.0 * std::sqrt(1.0 - kk2 * x) * std::sqrt(1.0 - x);
  };
  // f < 0 just above the trivial root xi = 0 (f ~ -2 (1 - kk2) xi^2) and
  // f(1) = 1 > 0; the non-trivial root is unique in (0, 1).
  return bisect(f, 1e-3, 1.0);
}

double rayleigh_speed_ratio(double poisson) {
  require(poisson > -1.0 && poisson <= 0.5,
          "rayleigh_speed_ratio: nu must be in (-1, 0.5]");
  // (Vs/Vp)^2 = (1 - 2 nu) / (2 - 2 nu)
  const double kk2 = (1.0 - 2.0 * poisson) / (2.0 - 2.0 * poisson);
  return rayleigh_speed_ratio_from_kk2(kk2);
}

rayleigh_mode rayleigh_mode::make(double lambda, double mu, double rho,
                                  double k) {
  require(mu > 0.0 && rho > 0.0 && k > 0.0, "rayleigh_mode: bad input");
  rayleigh_mode m;
  m.lambda = lambda;
  m.mu = mu;
  m.rho = rho;
  m.k = k;
  m.vp = plane_strain_vp(lambda, mu, rho);
  m.vs = exact::vs(mu, rho);
  m.xi = rayleigh_speed_ratio_from_kk2(mu / (lambda + 2.0 * mu));
  m.c = m.xi * m.vs;
  m.omega = m.c * k;
  return m;
}

double rayleigh_mode::q() const {
  const double r = xi * vs / vp;
  return k * std::sqrt(1.0 - r * r);
}

double rayleigh_mode::s() const { return k * std::sqrt(1.0 - xi * xi); }

rayleigh_mode::amplitude rayleigh_mode::at_depth(double z) const {
  const double x2 = xi * xi;
  const double qq = q();
  const double ss = s();
  const double qh = qq / k;
  const double sh = ss / k;
  const double eq = std::exp(-qq * z);
  const double es = std::exp(-ss * z);
  amplitude a;
  a.W = (2.0 * es - (2.0 - x2) * eq) / x2;
  a.U = ((2.0 - x2) * eq - 2.0 * qh * sh * es) / (qh * x2);
  return a;
}

std::array<double, 2> rayleigh_mode::displacement(double x, double y,
                                                  double t) const {
  const amplitude a = at_depth(-y);
  const double ct = std::cos(omega * t);
  return {a.U * std::sin(k * x) * ct, a.W * std::cos(k * x) * ct};
}

// ---- 3. cantilever beams ----------------------------------------------------

double shear_coefficient_rectangle(double nu) {
  require(nu > -1.0 && nu <= 0.5, "shear_coefficient_rectangle: bad nu");
  return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
}

double euler_bernoulli_cantilever_betaL(int mode) {
  require(mode >= 1, "euler_bernoulli_cantilever_betaL: mode >= 1");
  // 1 + cos x cosh x = 0  <=>  cos x + 1/cosh x = 0 (no overflow);
  // exactly one root in ((n-1) pi, n pi).
  auto f = [](double x) { return std::cos(x) + 1.0 / std::cosh(x); };
  const double pi = std::numbers::pi;
  return bisect(f, (mode - 1) * pi, mode * pi);
}

double euler_bernoulli_cantilever_omega(int mode, double length, double depth,
                                        double E, double rho) {
  require(length > 0.0 && depth > 0.0 && E > 0.0 && rho > 0.0,
          "euler_bernoulli_cantilever_omega: bad input");
  const double bl = euler_bernoulli_cantilever_betaL(mode);
  // sqrt(E I / (rho A)) = sqrt(E h^2 / (12 rho)) for unit width.
  return bl * bl / (length * length) * std::sqrt(E * depth * depth / (12.0 * rho));
}

double timoshenko_cutoff_omega(double depth, double G, double rho,
                               double kappa) {
  require(depth > 0.0 && G > 0.0 && rho > 0.0 && kappa > 0.0,
          "timoshenko_cutoff_omega: bad input");
  return std::sqrt(12.0 * kappa * G / (rho * depth * depth));
}

namespace {

double det4(double m[4][4]) {
  // Gaussian elimination with partial pivoting.
  double det = 1.0;
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(m[r][c]) > std::abs(m[p][c])) p = r;
    if (m[p][c] == 0.0) return 0.0;
    if (p != c) {
      for (int j = 0; j < 4; ++j) std::swap(m[p][j], m[c][j]);
      det = -det;
    }
    det *= m[c][c];
    for (int r = c + 1; r < 4; ++r) {
      const double f = m[r][c] / m[c][c];
      for (int j = c; j < 4; ++j) m[r][j] -= f * m[c][j];
    }
  }
  return det;
}

}  // namespace

double timoshenko_cantilever_determinant(double b, double r2, double s2) {
  const double d = r2 - s2;
  const double root = std::sqrt(d * d + 4.0 / (b * b));
  const double alpha2 = 0.5 * (-(r2 + s2) + root);
  const double beta2 = 0.5 * ((r2 + s2) + root);
  const double beta = std::sqrt(beta2);
  // Ch = cosh(b alpha), Sa = sinh(b alpha)/alpha, Ta = alpha sinh(b alpha),
  // real for either sign of alpha^2.
  double Ch, Sa, Ta;
  if (alpha2 > 0.0) {
    const double a = std::sqrt(alpha2);
    Ch = std::cosh(b * a);
    Sa = std::sinh(b * a) / a;
    Ta = a * std::sinh(b * a);
  } else if (alpha2 < 0.0) {
    const double a = std::sqrt(-alpha2);
    Ch = std::cos(b * a);
    Sa = std::sin(b * a) / a;
    Ta = -a * std::sin(b * a);
  } else {
    Ch = 1.0;
    Sa = b;
    Ta = 0.0;
  }
  const double e = alpha2 + s2;
  const double p = b * (beta2 - s2) / beta;
  const double c = b * beta;
  const double cc = std::cos(c), sc = std::sin(c);
  double m[4][4] = {
      {1.0, 0.0, 1.0, 0.0},                              // W(0)
      {0.0, b * e, 0.0, p},                              // theta(0)
      {b * b * e * Ch, b * b * e * Ta, -p * c * cc, -p * c * sc},  // theta'(1)
      {-Sa, -Ch, -sc / beta, cc / beta}};  // (W'(1) - theta(1)) / (b s^2)
  return det4(m);
}

double timoshenko_cantilever_omega(int mode, double length, double depth,
                                   double E, double G, double rho,
                                   double kappa) {
  require(mode >= 1, "timoshenko_cantilever_omega: mode >= 1");
  require(length > 0.0 && depth > 0.0 && E > 0.0 && G > 0.0 && rho > 0.0 &&
              kappa > 0.0,
          "timoshenko_cantilever_omega: bad input");
  const double hl = depth / length;
  const double r2 = hl * hl / 12.0;
  const double s2 = E * hl * hl / (12.0 * kappa * G);
  auto f = [r2, s2](double b) {
    return timoshenko_cantilever_determinant(b, r2, s2);
  };
  // Scan b upward.  Step chosen so that the phases b*beta and b*|alpha|
  // advance by at most ~0.05 rad per step (roots are ~pi apart in phase).
  double b0 = 1e-6;
  double f0 = f(b0);
  int found = 0;
  for (long it = 0; it < 100000000L; ++it) {
    const double d = r2 - s2;
    const double root = std::sqrt(d * d + 4.0 / (b0 * b0));
    const double a = std::sqrt(std::abs(0.5 * (-(r2 + s2) + root)));
    const double be = std::sqrt(0.5 * ((r2 + s2) + root));
    const double db = 0.05 / (a + be);
    const double b1 = b0 + db;
    const double f1 = f(b1);
    if (f1 == 0.0 || (f0 < 0.0) != (f1 < 0.0)) {
      if (++found == mode) {
        const double b = (f1 == 0.0) ? b1 : bisect(f, b0, b1);
        return b / (length * length) *
               std::sqrt(E * depth * depth / (12.0 * rho));
      }
      if (f1 == 0.0) {  // step past an exact zero
        b0 = b1 * (1.0 + 1e-12);
        f0 = f(b0);
        continue;
      }
    }
    b0 = b1;
    f0 = f1;
  }
  throw std::runtime_error("timoshenko_cantilever_omega: root scan failed");
}

// ---- 4. layered soil transfer function --------------------------------------

std::complex<double> complex_modulus(double modulus, double h, double a2,
                                     double omega) {
  return {modulus, modulus * omega * a2 * h};
}

std::complex<double> complex_wavenumber(double rho, double modulus, double h,
                                        double a1, double a2, double omega) {
  // k*^2 = omega^2 rho* / M* = (rho omega^2 - i rho a1 h omega) / M*
  const std::complex<double> num(rho * omega * omega, -rho * a1 * h * omega);
  const std::complex<double> k2 = num / complex_modulus(modulus, h, a2, omega);
  std::complex<double> k = std::sqrt(k2);  // principal root: Re k >= 0
  if (k.real() < 0.0) k = -k;
  return k;
}

std::complex<double> layered_transfer(double omega,
                                      std::span<const layer> layers,
                                      const halfspace& base,
                                      base_reference ref) {
  if (omega == 0.0) return {1.0, 0.0};
  if (omega < 0.0) return std::conj(layered_transfer(-omega, layers, base, ref));
  require(base.rho > 0.0 && base.modulus > 0.0, "layered_transfer: bad base");
  using cd = std::complex<double>;
  const cd I(0.0, 1.0);
  cd E(1.0, 0.0), F(1.0, 0.0);  // free surface: E_1 = F_1, u_s = 2
  const std::size_t n = layers.size();
  for (std::size_t m = 0; m < n; ++m) {
    const layer& L = layers[m];
    require(L.thickness >= 0.0 && L.rho > 0.0 && L.modulus > 0.0,
            "layered_transfer: bad layer");
    const cd km = complex_wavenumber(L.rho, L.modulus, L.h, L.a1, L.a2, omega);
    const cd zm = km * complex_modulus(L.modulus, L.h, L.a2, omega);
    cd kn, zn;
    if (m + 1 < n) {
      const layer& N = layers[m + 1];
      kn = complex_wavenumber(N.rho, N.modulus, N.h, N.a1, N.a2, omega);
      zn = kn * complex_modulus(N.modulus, N.h, N.a2, omega);
    } else {
      kn = complex_wavenumber(base.rho, base.modulus, base.h, base.a1, base.a2,
                              omega);
      zn = kn * complex_modulus(base.modulus, base.h, base.a2, omega);
    }
    const cd a = zm / zn;
    const cd up = std::exp(I * km * L.thickness);
    const cd dn = std::exp(-I * km * L.thickness);
    const cd En = 0.5 * (E * (1.0 + a) * up + F * (1.0 - a) * dn);
    const cd Fn = 0.5 * (E * (1.0 - a) * up + F * (1.0 + a) * dn);
    E = En;
    F = Fn;
  }
  if (ref == base_reference::outcrop) return 2.0 / (2.0 * E);
  return 2.0 / (E + F);
}

}  // namespace mpsquake::exact
