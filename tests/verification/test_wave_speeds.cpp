// P- and S-wave speeds of the lattice against sqrt((lambda + 2 mu)/rho) and
// sqrt(mu/rho) (method.md: the pair and pressure terms give Navier's equation
// in the long-wave limit, for any re).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "mpsquake/verification.hpp"

using namespace mpsquake;

namespace {
material ground(double nu) { return material::from_engineering("ground", 20, 720, nu); }
const char* name(wave_kind k) { return k == wave_kind::p ? "P" : "S"; }
}  // namespace

TEST_CASE("plane waves travel at Vp and Vs within 1 % at 40 and 80 particles per wavelength",
          "[verification][waves]") {
  const double re = GENERATE(2.1, 3.1);
  const double nu = GENERATE(0.25, 0.40, 0.49);
  const wave_kind kind = GENERATE(wave_kind::p, wave_kind::s);
  tbb_executor ex(2);
  const material mat = ground(nu);
  wave_options o;
  o.D = 2;
  o.re_over_D = re;
  const wave_measurement r40 = measure_plane_wave<double>(mat, kind, 40, o, ex);
  const wave_measurement r80 = measure_plane_wave<double>(mat, kind, 80, o, ex);
  std::printf("waves re %.1f D nu %.2f %s: 40 ppw %+.4f %%, 80 ppw %+.4f %% (theory %.3f m/s)\n", re,
              nu, name(kind), 100 * r40.rel_error, 100 * r80.rel_error, r40.theory);
  INFO("re " << re << " D, nu " << nu << ", " << name(kind) << " wave");
  const double expected = kind == wave_kind::p ? std::sqrt((mat.lambda + 2 * mat.mu) / mat.rho)
                                               : std::sqrt(mat.mu / mat.rho);
  CHECK(r40.theory == Approx(expected).epsilon(1e-12));
  CHECK(std::abs(r40.speed / expected - 1) < 0.01);
  CHECK(std::abs(r80.speed / expected - 1) < 0.01);
  // the lattice is second-order accurate: doubling ppw cuts the error ~4x
  CHECK(std::abs(r80.rel_error) < 0.35 * std::abs(r40.rel_error));
}

TEST_CASE("float state gives the same wave speeds", "[verification][waves][float]") {
  const wave_kind kind = GENERATE(wave_kind::p, wave_kind::s);
  tbb_executor ex(2);
  const material mat = ground(0.40);
  wave_options o;
  o.D = 2;
  o.re_over_D = 2.1;
  const wave_measurement f = measure_plane_wave<float>(mat, kind, 40, o, ex);
  const wave_measurement d = measure_plane_wave<double>(mat, kind, 40, o, ex);
  std::printf("waves float re 2.1 D nu 0.40 %s: 40 ppw %+.4f %% (double %+.4f %%)\n", name(kind),
              100 * f.rel_error, 100 * d.rel_error);
  INFO(name(kind) << " wave, float");
  CHECK(std::abs(f.rel_error) < 0.01);
  CHECK(std::abs(f.speed / d.speed - 1) < 1e-4);
}
