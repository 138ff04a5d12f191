// Rayleigh surface wave: a half-space block periodic in x, free top surface
// (the surface particles simply miss their outer neighbours, as in the
// paper), bottom rows fixed, started in the exact standing Rayleigh mode.
// The speed lambda / T must be within 2 % of the exact root of the Rayleigh
// equation at 20 and 40 particles per wavelength.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "exact.hpp"
#include "mpsquake/verification.hpp"

using namespace mpsquake;

namespace {
// The exact standing mode, u_x = U(z) sin kx, u_y = W(z) cos kx (W(0) = 1),
// with the continuum rotation theta = 1/2 curl u = 1/2 (U'(z) - k W(z)) sin kx
// (y up, z = -y depth; U' by a central difference of the analytic U).
mode_field rayleigh_field(const exact::rayleigh_mode& md) {
  return [md](double x, double z) {
    const double k = md.k;
    const auto a = md.at_depth(z);
    const double h = 1e-4 / k;
    const double dU = (md.at_depth(z + h).U - md.at_depth(z - h).U) / (2 * h);
    return std::array<double, 3>{a.U * std::sin(k * x), a.W * std::cos(k * x),
                                 0.5 * (dU - k * a.W) * std::sin(k * x)};
  };
}

template <class Real>
rayleigh_measurement run(double nu, int ppw, double re, double& c_exact) {
  tbb_executor ex(2);
  const material mat = material::from_engineering("ground", 20, 720, nu);
  rayleigh_options o;
  o.D = 1;
  o.re_over_D = re;
  o.depth_wavelengths = 3;
  const double k = 2 * std::numbers::pi / (ppw * o.D);
  const auto md = exact::rayleigh_mode::make(mat.lambda, mat.mu, mat.rho, k);
  c_exact = md.c;
  // the exact root itself, independently: nu = 1/4 has the closed form
  // (c / Vs)^2 = 2 - 2 / sqrt(3)
  if (nu == 0.25) REQUIRE(md.c / mat.vs() == Approx(std::sqrt(2 - 2 / std::sqrt(3.0))).epsilon(1e-9));
  return measure_rayleigh_wave<Real>(mat, ppw, rayleigh_field(md), o, ex);
}

// Largest |amplitude| over the last full period: the energy stays in the mode.
double last_peak(const rayleigh_measurement& r) {
  const auto per = std::size_t(r.period / r.dt);
  const auto& a = r.surface_amplitude;
  double m = 0;
  for (std::size_t i = a.size() > per ? a.size() - per : 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i]));
  return m;
}
}  // namespace

TEST_CASE("Rayleigh wave speed within 2 % of the exact root at 20 and 40 ppw",
          "[verification][rayleigh]") {
  const double re = GENERATE(2.1, 3.1);
  const double nu = GENERATE(0.25, 0.40);
  double err[2];
  int idx = 0;
  for (int ppw : {20, 40}) {
    double c = 0;
    const rayleigh_measurement r = run<double>(nu, ppw, re, c);
    err[idx++] = r.speed / c - 1;
    std::printf("rayleigh re %.1f D nu %.2f ppw %d: c_R exact %.4f m/s, measured %.4f m/s, "
                "error %+.3f %% (whole-field projection %+.3f %%), %zu crossings, last peak %.3f\n",
                re, nu, ppw, c, r.speed, 100 * (r.speed / c - 1), 100 * (r.speed_full / c - 1),
                r.crossings, last_peak(r));
    INFO("re " << re << " D, nu " << nu << ", ppw " << ppw);
    CHECK(r.crossings >= 6);
    CHECK(std::abs(r.speed / c - 1) < 0.02);
    CHECK(last_peak(r) == Approx(1).margin(0.1));
  }
  CHECK(std::abs(err[1]) < std::abs(err[0]));  // converges with resolution
}

TEST_CASE("Rayleigh wave in float", "[verification][rayleigh][float]") {
  double c = 0, cd = 0;
  const rayleigh_measurement f = run<float>(0.25, 20, 2.1, c);
  const rayleigh_measurement d = run<double>(0.25, 20, 2.1, cd);
  std::printf("rayleigh float re 2.1 D nu 0.25 ppw 20: error %+.3f %% (double %+.3f %%)\n",
              100 * (f.speed / c - 1), 100 * (d.speed / cd - 1));
  CHECK(std::abs(f.speed / c - 1) < 0.02);
  CHECK(std::abs(f.speed / d.speed - 1) < 1e-3);
}
