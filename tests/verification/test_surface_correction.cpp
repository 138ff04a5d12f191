// The surface correction (lattice.surface_correction = "volume") against the
// exact answers it is meant to improve: the standing Rayleigh wave of
// test_rayleigh.cpp and the cantilever of test_cantilever.cpp, each run with
// and without the per-bond factors on the same lattice. The tolerances are
// the measured errors with a margin (bench/results/epyc-2c-avx512/
// 2026-12-22-surface-correction/README.md); each fails without the
// correction, whose errors are printed beside.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cantilever_common.hpp"
#include "exact.hpp"
#include "mpsquake/verification.hpp"

using namespace mpsquake;

namespace {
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

double rayleigh_error(double nu, int ppw, surface_correction sc) {
  tbb_executor ex(2);
  const material mat = material::from_engineering("ground", 20, 720, nu);
  rayleigh_options o;
  o.D = 1;
  o.re_over_D = 2.1;
  o.depth_wavelengths = 3;
  o.surface = sc;
  const double k = 2 * std::numbers::pi / (ppw * o.D);
  const auto md = exact::rayleigh_mode::make(mat.lambda, mat.mu, mat.rho, k);
  const rayleigh_measurement r = measure_rayleigh_wave<double>(mat, ppw, rayleigh_field(md), o, ex);
  REQUIRE(r.crossings >= 6);
  std::printf("rayleigh re 2.1 D nu %.2f ppw %d surface %s: error %+.3f %%\n", nu, ppw,
              to_string(sc), 100 * (r.speed / md.c - 1));
  return r.speed / md.c - 1;
}
}  // namespace

// Measured (re 2.1 D, 20 ppw): none -1.24 % (nu 0.25), +1.30 % (0.49);
// moment -0.54 %, -0.17 %.
TEST_CASE("surface correction: Rayleigh wave speed at 20 ppw", "[verification][surface]") {
  const double nu = GENERATE(0.25, 0.49);
  const double e0 = rayleigh_error(nu, 20, surface_correction::none);
  const double e1 = rayleigh_error(nu, 20, surface_correction::moment);
  rayleigh_error(nu, 20, surface_correction::volume);  // reported only
  INFO("nu " << nu << ": none " << 100 * e0 << " %, moment " << 100 * e1 << " %");
  CHECK(std::abs(e1) < 0.007);
  CHECK(std::abs(e1) < 0.6 * std::abs(e0));
}

// Measured (re 2.1 D, H = 10 D): none -5.40 % (nu 0.25), +12.66 % (0.49);
// moment -2.32 %, +0.06 %.
TEST_CASE("surface correction: cantilever at H = 10 D", "[verification][surface]") {
  const double nu = GENERATE(0.25, 0.49);
  const double e0 = vt::cantilever(nu, 10, 2.1, surface_correction::none).error;
  const double e1 = vt::cantilever(nu, 10, 2.1, surface_correction::moment).error;
  INFO("nu " << nu << ": none " << 100 * e0 << " %, moment " << 100 * e1 << " %");
  CHECK(std::abs(e1) < 0.03);
  CHECK(std::abs(e1) < 0.5 * std::abs(e0));
}

// The sweep of the results README (hidden: run it by its tag,
//   build/release/tests/verification/verification_surface_correction "[measure]"
// about 20 min on 2 cores).
TEST_CASE("surface correction: measurement sweep", "[.][measure]") {
  for (int ppw : {20, 40})
    for (double nu : {0.25, 0.40, 0.49})
      for (surface_correction sc : {surface_correction::none, surface_correction::volume, surface_correction::moment})
        rayleigh_error(nu, ppw, sc);
  for (int H : {10, 20, 40})
    for (double nu : {0.25, 0.40, 0.49})
      for (surface_correction sc : {surface_correction::none, surface_correction::moment}) {
        if (H == 40 && nu == 0.40) continue;  // the ends suffice at 40 D (2 min each)
        vt::cantilever(nu, H, 2.1, sc);
      }
}
