// tests/sim/test_biaxial_fit.cpp: the Mohr-Coulomb envelope of biaxial tests
// (mpsquake/sim/biaxial.hpp) against exact data sets, and the [biaxial]
// section's messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/sim/biaxial.hpp"
#include "mpsquake/sim/scene.hpp"

using namespace mpsquake;

TEST_CASE("fit_mohr_coulomb returns c and phi of an exact Mohr-Coulomb data set", "[biaxial]") {
  for (double c : {0.0, 25e3, 150e3, 2e6})
    for (double phi : {0.0, 12.5, 30.0, 44.0}) {
      std::vector<double> s3 = {50e3, 100e3, 200e3, 400e3}, q;
      for (double s : s3) q.push_back(mohr_coulomb_q_peak(c, phi, s));
      const mohr_coulomb_fit f = fit_mohr_coulomb(s3, q);
      CHECK(std::abs(f.cohesion - c) <= 1e-9 * std::max(1.0, c) + 1e-9 * 400e3);
      CHECK(std::abs(f.friction_deg - phi) <= 1e-9);
      CHECK(f.residual <= 1e-9 * 400e3);
    }
  // the closed form checked independently: sigma1 of the Mohr circle
  // touching tau = c + sigma tan(phi), sigma1 = sigma3 N + 2 c sqrt(N), N = tan^2(45 + phi/2)
  const double phi = 30 * std::acos(-1.0) / 180, N = std::pow(std::tan(std::acos(-1.0) / 4 + phi / 2), 2);
  CHECK(mohr_coulomb_q_peak(100e3, 30, 200e3) ==
        Approx(200e3 * N + 2 * 100e3 * std::sqrt(N) - 200e3).epsilon(1e-12));
}

TEST_CASE("fit_mohr_coulomb: the residual of scattered data, and its refusals", "[biaxial]") {
  std::vector<double> s3 = {50e3, 100e3, 200e3, 400e3}, q;
  for (double s : s3) q.push_back(mohr_coulomb_q_peak(100e3, 30, s));
  q[1] += 2e3;  // t = q / 2 off the line by 1 kPa at one point
  const mohr_coulomb_fit f = fit_mohr_coulomb(s3, q);
  CHECK(f.residual > 100);
  CHECK(f.residual < 1e3);
  CHECK_THROWS_AS(fit_mohr_coulomb(std::vector<double>{1e5}, std::vector<double>{1e5}),
                  std::invalid_argument);
  CHECK_THROWS_AS(fit_mohr_coulomb(std::vector<double>{1e5, 1e5}, std::vector<double>{1e5, 2e5}),
                  std::invalid_argument);
  CHECK_THROWS_AS(fit_mohr_coulomb(std::vector<double>{1e5, 2e5}, std::vector<double>{1e5}),
                  std::invalid_argument);
  // q falling with sigma3: no friction angle
  CHECK_THROWS_AS(fit_mohr_coulomb(std::vector<double>{1e5, 2e5}, std::vector<double>{3e5, 1e5}),
                  std::invalid_argument);
}

namespace {
const char* const biaxial_scene = R"(name = "b"
[lattice]
D = 0.1
re_over_D = 2.1
[[materials]]
name = "soil"
unit_weight_kN_m3 = 16
shear_modulus_MPa = 60
poisson = 0.3
damping_percent = 0
cohesion_kPa = 100
friction_deg = 30
[failure]
enabled = true
[biaxial]
width_m = 2.0
confining_kPa = 100
strain_rate_per_s = 0.01
[output]
sample_dt_s = 0.001
)";

std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
  try {
    parse_scene(text, "b.toml", sets);
  } catch (const scene_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("[biaxial] in a scene file: values and messages", "[biaxial]") {
  const std::string base = std::string(biaxial_scene) + "[run]\n";
  const scene sc = parse_scene(base, "b.toml");
  CHECK(sc.biaxial.enabled);
  CHECK(sc.biaxial.confining == 100e3);
  CHECK(sc.biaxial.width == 2.0);
  CHECK(sc.lattice.domain.area() == Approx(8.0));
  // the duration follows: confine_s + ramp_s / 2 + axial_strain_end / rate
  CHECK(sc.duration == Approx(sc.biaxial.confine_s + sc.biaxial.ramp_s / 2 + 0.05 / 0.01));
  CHECK(error_of(base, {"biaxial.width_m=2.05"}) ==
        "b.toml: biaxial.width_m: expected a width that is a whole number >= 4 of lattice "
        "spacings (lattice.D = 0.1 m), got 2.05 m (20.5 D) (from --set biaxial.width_m=2.05)");
  CHECK(error_of(base, {"biaxial.confining_kPa=-1"}).find("biaxial.confining_kPa: expected a confining pressure") !=
        std::string::npos);
  CHECK(error_of(base, {"biaxial.strain_rat=1"}).find("biaxial.strain_rat") != std::string::npos);
  CHECK(error_of(base + "duration_s = 3\n").find("run.duration_s: expected no duration_s in a biaxial scene") !=
        std::string::npos);
  CHECK(error_of(base + "[gravity]\ng_m_s2 = 9.81\n").find("gravity: expected no [gravity] in a biaxial scene") !=
        std::string::npos);
  const std::string msg = error_of(base, {"biaxial.ramp_s=20"});
  CHECK(msg.find("b.toml: biaxial.ramp_s: expected a velocity ramp that ends before axial_strain_end") == 0);
  // the line of the value in the file
  const std::string two = std::string(biaxial_scene) + "[run]\n";
  std::string bad = two;
  bad.replace(bad.find("confining_kPa = 100"), 19, "confining_kPa = \"x\"");
  CHECK(error_of(bad).find("b.toml:17:17: biaxial.confining_kPa: expected a confining pressure") == 0);
}
