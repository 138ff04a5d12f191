// tests/failure/test_centrifuge.cpp: the centrifuge-collapse case
// (cases/centrifuge-collapse*.toml, issue 4):
//  - model scale (0.5 m slope at 50 g) and prototype scale (25 m at 1 g) give
//    the same scaled response to 1e-9 while it is elastic, and the same
//    collapse stage and slope-top displacement within 2 % through the
//    collapse (at a coarse D, to fit CI);
//  - with the hand-chosen micro strength of the case file, the slope stands
//    under gravity and the early stages and collapses in a later one, with
//    broken bonds from behind the crest to the toe (at D = 1 m here; the
//    case's D = 0.5 m runs in the long test below).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"

using namespace mpsquake;

namespace {

std::filesystem::path case_file(const char* name) {
  return std::filesystem::path(MPSQUAKE_SOURCE_DIR) / "cases" / name;
}

run_result run_case(const char* file, std::vector<std::string> sets) {
  const scene sc = load_scene(case_file(file), sets);
  run_options o;
  o.threads = 2;
  return run_scene(sc, o);
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

void print_report(const char* what, const run_result& r) {
  const collapse_report& c = r.collapse;
  std::printf("%s: %zu particles, dt %.4g s, static stage %.3f s (%lld bonds broken)\n", what,
              r.particles, r.dt, r.static_time, (long long)r.static_broken);
  for (std::size_t k = 0; k < c.stage.size(); ++k)
    std::printf("  stage %d (%5.0f gal): slope top %+9.4f m, broken %6lld, contacts %5lld, %.3g "
                "particle-steps/s, contacts %.1f %%\n",
                c.stage[k], c.amplitude[k] * 100 / (r.limit.dt_limit > 0 ? 1 : 1), c.slope_top_ux[k],
                (long long)c.broken[k], (long long)c.contacts[k], c.particle_steps_per_second[k],
                100 * c.contact_share[k]);
  std::printf("  collapse stage %d\n", c.collapse_stage);
}

}  // namespace

TEST_CASE("centrifuge: model and prototype scale agree to 1e-9 while elastic", "[centrifuge][scaling]") {
  // two stages, bonds that never fail: the elastic response under gravity and shaking
  const run_result p = run_case("centrifuge-collapse.toml",
                                {"lattice.D=2", "run.duration_s=14", "output.snapshot_dt_s=0",
                                 "materials.soil.cohesion_kPa=1e6"});
  const run_result m = run_case("centrifuge-collapse-model.toml",
                                {"lattice.D=0.04", "run.duration_s=0.28", "output.snapshot_dt_s=0",
                                 "materials.soil.cohesion_kPa=1e6"});
  REQUIRE(p.particles == m.particles);
  REQUIRE(p.receivers.t.size() == m.receivers.t.size());
  CHECK(p.broken == 0);
  CHECK(m.broken == 0);
  CHECK(std::abs(m.dt * 50 / p.dt - 1) < 1e-12);
  CHECK(std::abs(m.static_time * 50 / p.static_time - 1) < 1e-12);
  // lengths x 1/50, accelerations x 50, velocities x 1, times x 1/50
  const double dmax = max_abs(p.receivers.disp), amax = max_abs(p.receivers.acc),
               vmax = max_abs(p.receivers.vel);
  double ed = 0, ea = 0, ev = 0;
  for (std::size_t k = 0; k < p.receivers.disp.size(); ++k) {
    ed = std::max(ed, std::abs(m.receivers.disp[k] * 50 - p.receivers.disp[k]));
    ea = std::max(ea, std::abs(m.receivers.acc[k] / 50 - p.receivers.acc[k]));
    ev = std::max(ev, std::abs(m.receivers.vel[k] - p.receivers.vel[k]));
  }
  std::printf("scaling, elastic (%zu particles, %zu samples): max |d_m x 50 - d_p| / max |d_p| = %.2e, "
              "acceleration %.2e, velocity %.2e; slope top moved %.3e m\n",
              p.particles, p.receivers.t.size(), ed / dmax, ea / amax, ev / vmax,
              p.collapse.slope_top_ux.back());
  CHECK(ed / dmax < 1e-9);
  CHECK(ea / amax < 1e-9);
  CHECK(ev / vmax < 1e-9);
}

TEST_CASE("centrifuge: model and prototype scale collapse alike", "[centrifuge][scaling]") {
  const run_result p =
      run_case("centrifuge-collapse.toml", {"lattice.D=2", "output.snapshot_dt_s=0"});
  const run_result m =
      run_case("centrifuge-collapse-model.toml", {"lattice.D=0.04", "output.snapshot_dt_s=0"});
  print_report("prototype, D = 2 m", p);
  print_report("model, D = 0.04 m", m);
  REQUIRE(p.collapse.collapse_stage > 0);
  CHECK(m.collapse.collapse_stage == p.collapse.collapse_stage);
  REQUIRE(m.collapse.stage.size() == p.collapse.stage.size());
  // the slope-top displacement at the end of every stage up to the collapse and the next one
  const std::size_t last = std::min<std::size_t>(p.collapse.stage.size(),
                                                 std::size_t(p.collapse.collapse_stage) + 1);
  for (std::size_t k = 0; k < last; ++k) {
    const double dp = p.collapse.slope_top_ux[k], dm = m.collapse.slope_top_ux[k] * 50;
    INFO("stage " << k + 1 << ": prototype " << dp << " m, model x 50 " << dm << " m");
    // 2 % of the value, or of the threshold for the small pre-collapse values
    CHECK(std::abs(dm - dp) <= 0.02 * std::max(std::abs(dp), p.collapse.threshold));
  }
}

namespace {

// the case as shipped stands under gravity and in its early stages,
// collapses in a later one, and breaks from behind the crest to the toe
void check_collapse(const run_result& r, double D) {
  const collapse_report& c = r.collapse;
  CHECK(r.static_broken == 0);  // it stands under gravity
  REQUIRE(c.collapse_stage >= 3);  // stands in stages 1 and 2 at least
  REQUIRE(c.collapse_stage <= 7);  // and collapses
  for (int k = 0; k + 1 < c.collapse_stage; ++k) CHECK(std::abs(c.slope_top_ux[std::size_t(k)]) < c.threshold);
  // the failure line: broken bonds behind the crest (the top, 5 to 20 m behind
  // the slope top) and in the toe region
  std::size_t behind = 0, toe = 0;
  for (const point2& q : r.broken_midpoints) {
    if (q.x > 5 && q.x < 22 && q.y > 30 - 4 * D) ++behind;
    if (q.x > 44 && q.x < 60 && q.y < 5 + 4 * D) ++toe;
  }
  INFO("broken at the collapse: " << r.broken_midpoints.size() << ", behind the crest " << behind
                                  << ", near the toe " << toe);
  CHECK(behind >= 3);
  CHECK(toe >= 3);
}

}  // namespace

TEST_CASE("centrifuge: the case's strength holds the early stages and collapses later (D = 1 m)",
          "[centrifuge][collapse]") {
  const run_result r =
      run_case("centrifuge-collapse.toml", {"lattice.D=1", "output.snapshot_dt_s=0"});
  print_report("centrifuge-collapse, D = 1 m", r);
  check_collapse(r, 1.0);
}

TEST_CASE("centrifuge: the case as shipped (D = 0.5 m)", "[.long][centrifuge][collapse]") {
  const run_result r = run_case("centrifuge-collapse.toml", {"output.snapshot_dt_s=0"});
  print_report("centrifuge-collapse, D = 0.5 m", r);
  check_collapse(r, 0.5);
}
