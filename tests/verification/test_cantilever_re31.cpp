// The cantilever of test_cantilever.cpp at re = 3.1 D (label long). The wider
// neighbourhood makes the surface layer of missing neighbours about three
// particles thick: a larger first-order error (at nu = 0.25, H = 20 D it is
// about -4 %, beyond the 3 % that holds at re = 2.1 D), which must still
// halve with D / H and extrapolate to the beam theory.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "cantilever_common.hpp"

TEST_CASE("cantilever at re = 3.1 D converges to Timoshenko", "[verification][cantilever][long]") {
  const double nu = GENERATE(0.25, 0.40);
  const double e10 = vt::cantilever(nu, 10, 3.1).error;
  const double e20 = vt::cantilever(nu, 20, 3.1).error;
  std::printf("cantilever re 3.1 D nu %.2f: Richardson limit %+.3f %%; H = 20 D %s 3 %%\n", nu,
              100 * (2 * e20 - e10), std::abs(e20) < 0.03 ? "within" : "NOT within");
  INFO("nu " << nu << ": error 10 D " << 100 * e10 << " %, 20 D " << 100 * e20 << " %");
  CHECK(std::abs(e20) <= 0.6 * std::abs(e10));
  CHECK(std::abs(2 * e20 - e10) < 0.01);
}
