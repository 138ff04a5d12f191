// The cantilever of test_cantilever.cpp at H = 40 D (16 000 particles, about
// two minutes on 2 cores: label long only, not in the verification set).
#include <catch2/catch.hpp>
#include <cmath>

#include "cantilever_common.hpp"

TEST_CASE("cantilever at H = 40 D, re = 2.1 D", "[long][cantilever]") {
  const double e20 = vt::cantilever(0.25, 20, 2.1).error;
  const double e40 = vt::cantilever(0.25, 40, 2.1).error;
  CHECK(std::abs(e40) < 0.03);
  CHECK(std::abs(e40) <= 0.6 * std::abs(e20));
  CHECK(std::abs(2 * e40 - e20) < 0.01);
}
