// The standing-wave measurement measures the intended mode, down to 5
// particles per wavelength (where the box repeats the wavelength to reach the
// 3 re period): its speed equals the eigenfrequency of the linearised
// discrete lattice on the same box (computed independently from the kernels'
// restoring force on the Fourier mode, with the leapfrog correction), and the
// error against theory shrinks monotonically with ppw.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "mpsquake/verification.hpp"

using namespace mpsquake;

TEST_CASE("plane-wave measurement follows the lattice eigenmode at 5 to 80 ppw",
          "[verification][dispersion]") {
  const double re = GENERATE(2.1, 3.1);
  const double nu = GENERATE(0.25, 0.49);
  const wave_kind kind = GENERATE(wave_kind::p, wave_kind::s);
  tbb_executor ex(2);
  const material mat = material::from_engineering("ground", 20, 720, nu);
  wave_options o;
  o.D = 2;
  o.re_over_D = re;
  double prev = -1;
  for (int ppw : {80, 40, 20, 10, 8, 6, 5}) {
    const wave_measurement r = measure_plane_wave<double>(mat, kind, ppw, o, ex);
    const double lat = lattice_plane_wave_speed<double>(mat, kind, ppw, o, r.dt);
    std::printf("dispersion re %.1f D nu %.2f %s ppw %2d: error %+8.4f %%, lattice eigenmode %+8.4f %%, "
                "measured/lattice - 1 = %+.2e\n",
                re, nu, kind == wave_kind::p ? "P" : "S", ppw, 100 * r.rel_error,
                100 * (lat / r.theory - 1), r.speed / lat - 1);
    INFO("re " << re << " nu " << nu << (kind == wave_kind::p ? " P" : " S") << " ppw " << ppw);
    CHECK(std::abs(r.speed / lat - 1) < 2e-3);
    CHECK(r.rel_error < 0);  // the lattice is slow (waves lag), never fast
    CHECK(std::abs(r.rel_error) > prev);
    prev = std::abs(r.rel_error);
  }
}
