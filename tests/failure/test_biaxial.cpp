// tests/failure/test_biaxial.cpp: the biaxial test (issue 17, cases/biaxial.toml)
// at reduced size: the initial slope against the plane-strain modulus of the
// input mu, lambda; the confining traction alone (the inner stress equals
// sigma3, the specimen at rest and in balance); a run with failure reaches a
// peak and stops after it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

using namespace mpsquake;

namespace {

std::filesystem::path case_file() {
  return std::filesystem::path(MPSQUAKE_SOURCE_DIR) / "cases" / "biaxial.toml";
}

run_result run_biaxial(std::vector<std::string> sets) {
  const scene sc = load_scene(case_file(), sets);
  run_options o;
  o.threads = 1;
  return run_scene(sc, o);
}

// The plane-strain modulus of the lattice's input constants. The method
// spec's constitutive relation (Navier: rho u'' = mu lap u + (lambda + mu)
// grad div u) is the 2-D isotropic body sigma = lambda tr(eps) I + 2 mu eps
// with the in-plane Lame constants. Lateral stress held (d sigma_xx = 0):
// eps_xx = -lambda / (lambda + 2 mu) eps_yy, and
//   d sigma_yy / d eps_yy = (lambda + 2 mu) - lambda^2 / (lambda + 2 mu)
//                         = 4 mu (lambda + mu) / (lambda + 2 mu),
// which is E / (1 - nu^2) with the 3-D Young's modulus E = mu (3 lambda +
// 2 mu) / (lambda + mu) and Poisson ratio nu = lambda / (2 (lambda + mu)) of
// the same mu, lambda (the plane-strain modulus; lambda = 2 G nu / (1 - 2 nu)
// from the scene's shear modulus and Poisson ratio). NOT E itself (171.4 vs
// 156 MPa for the case's G = 60 MPa, nu = 0.3: 9 % apart).
double plane_strain_modulus(const material& m) {
  return 4 * m.mu * (m.lambda + m.mu) / (m.lambda + 2 * m.mu);
}

// elastic (no failure), slow, to 0.6 % axial strain, not stopped at a peak
std::vector<std::string> elastic(const std::string& D) {
  return {"lattice.D=" + D, "failure.enabled=false", "biaxial.peak_drop=0",
          "biaxial.axial_strain_end=0.006", "biaxial.strain_rate_per_s=0.02",
          "output.snapshot_dt_s=0"};
}

}  // namespace

TEST_CASE("biaxial: initial slope = plane-strain modulus 4 mu (lambda + mu) / (lambda + 2 mu)",
          "[biaxial]") {
  const scene sc = load_scene(case_file(), elastic("0.1"));
  const material& m = sc.lattice.materials.front();
  const double E3 = m.mu * (3 * m.lambda + 2 * m.mu) / (m.lambda + m.mu);
  const double nu3 = m.lambda / (2 * (m.lambda + m.mu));
  const double Eps = plane_strain_modulus(m);
  REQUIRE(Eps == Approx(E3 / (1 - nu3 * nu3)).epsilon(1e-12));  // the same formula, two ways
  // 20 x 40 particles (D = 0.1 m): measured -1.9 %. 10 x 20 is 5.9 % low and
  // 40 x 80 +0.2 %: the softer surface layer of the lateral faces, a
  // discretisation effect that goes away with D (checked below).
  const run_result r = run_biaxial(elastic("0.1"));
  REQUIRE(r.biaxial.enabled);
  CHECK(r.biaxial.initial_modulus == Approx(Eps).epsilon(0.03));
  CHECK(r.biaxial.initial_modulus != Approx(E3).epsilon(0.03));
  // quasi-static: the kinetic energy stays below 1 % of the work done
  CHECK(r.biaxial.max_kinetic_over_work < 0.01);
  // convergence in D: the coarser specimen is further from the modulus
  const run_result c = run_biaxial(elastic("0.2"));
  CHECK(std::abs(c.biaxial.initial_modulus / Eps - 1) >
        std::abs(r.biaxial.initial_modulus / Eps - 1));
}

TEST_CASE("biaxial: the confining traction alone: inner stress sigma3, at rest, in balance",
          "[biaxial]") {
  // the confining stage only (0.8 s: sigma3 up in 0.4 s, held 0.4 s), then a
  // tiny axial stage
  const run_result r =
      run_biaxial({"lattice.D=0.1", "failure.enabled=false", "biaxial.peak_drop=0",
                   "biaxial.axial_strain_end=0.001", "biaxial.ramp_s=0.01",
                   "biaxial.confine_s=0.8", "biaxial.confining_kPa=200", "output.snapshot_dt_s=0"});
  const biaxial_result& b = r.biaxial;
  REQUIRE(b.sigma3 == 200e3);
  // the horizontal stress of the inner block (the middle half in x and y)
  // is the traction's (measured +0.9 %)
  CHECK(b.confined_inner_sxx == Approx(200e3).epsilon(0.02));
  // at rest: no kinetic energy left; in balance: the two platens carry the
  // same force (to 1e-4 of sigma3; measured 2e-5)
  CHECK(b.confined_kinetic_over_work < 1e-6);
  CHECK(std::abs(b.confined_sigma1 - b.confined_sigma1_bottom) < 1e-4 * 200e3);
  // compressed: the area shrank by about sigma3 / (lambda + mu) (measured 5 % less:
  // the surface layer)
  const scene sc = load_scene(case_file());
  const material& m = sc.lattice.materials.front();
  CHECK(b.confined_volumetric_strain == Approx(200e3 / (m.lambda + m.mu)).epsilon(0.1));
}

TEST_CASE("biaxial: with failure a peak, then the test stops after the deviator drops", "[biaxial]") {
  const run_result r = run_biaxial({"lattice.D=0.2", "biaxial.axial_strain_end=0.2",
                                    "output.snapshot_dt_s=0"});
  const biaxial_result& b = r.biaxial;
  REQUIRE(r.stats.completed);
  CHECK(b.q_peak > 0);
  CHECK(b.strain_at_peak > 0);
  CHECK(b.strain_at_peak < 0.2);  // stopped by peak_drop long before axial_strain_end
  CHECK(r.broken > 0);
}

TEST_CASE("biaxial: result() of the simulation object; save is refused, not silently partial",
          "[biaxial]") {
  simulation s(load_scene(case_file(), std::vector<std::string>{"lattice.D=0.2", "output.snapshot_dt_s=0"}));
  while (s.step(2000)) {
  }
  s.finish();
  CHECK(s.result().biaxial.enabled);
  CHECK(s.result().biaxial.q_peak > 0);
  const auto f = std::filesystem::temp_directory_path() / "mpsquake-biaxial-save.state";
  simulation t(load_scene(case_file(), std::vector<std::string>{"lattice.D=0.2"}));
  t.step(5);
  CHECK_THROWS_WITH(t.save(f), Catch::Contains("not implemented for a biaxial scene"));
  std::filesystem::remove(f);
}
