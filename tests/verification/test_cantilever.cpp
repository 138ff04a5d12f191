// Cantilever L = 10 H clamped by fixed lattice columns in x in [-3D, 0),
// first bending frequency from the tip deflection against the plane-strain
// Timoshenko beam (see cantilever_common.hpp). At re = 2.1 D (the default):
// within 3 % at H = 20 D, |error(20 D)| <= 0.6 |error(10 D)| (the free
// surfaces of MPS miss neighbours, a first-order error in D / H), and the
// Richardson limit 2 e(20 D) - e(10 D) within 1 % of the beam theory.
#include <catch2/catch.hpp>
#include <cmath>

#include "cantilever_common.hpp"

TEST_CASE("cantilever first bending frequency converges to Timoshenko, re = 2.1 D",
          "[verification][cantilever]") {
  const double nu = GENERATE(0.25, 0.40);
  vt::cantilever(nu, 5, 2.1);  // reported only
  const double e10 = vt::cantilever(nu, 10, 2.1).error;
  const double e20 = vt::cantilever(nu, 20, 2.1).error;
  INFO("nu " << nu << ": error 10 D " << 100 * e10 << " %, 20 D " << 100 * e20 << " %");
  CHECK(std::abs(e20) < 0.03);
  CHECK(std::abs(e20) <= 0.6 * std::abs(e10));
  CHECK(std::abs(2 * e20 - e10) < 0.01);
}
