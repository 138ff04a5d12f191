// The shipped scene files against the C++ scenes the verification tests use
// (sim/scenes.cpp): cases/wave-slope.toml is wave_slope_scene(2), the
// uniform-5 % file is wave_slope_scene(2, 0.05), and column-1d.toml has the
// layers, damping, base and input of column_1d_scene (its width may differ:
// a periodic 1-D column's answer does not depend on it). The centrifuge
// collapse case: the 1/50 model at 50 g is the prototype by the centrifuge
// scaling laws, quantity by quantity.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/scenes.hpp"

using namespace mpsquake;

namespace {
const std::string root = MPSQUAKE_SOURCE_DIR;

void same_physics(const scene& a, const scene& b, bool same_geometry) {
  CHECK(a.lattice.D == b.lattice.D);
  CHECK(a.lattice.re_over_D == b.lattice.re_over_D);
  REQUIRE(a.lattice.materials.size() == b.lattice.materials.size());
  for (std::size_t k = 0; k < a.lattice.materials.size(); ++k) {
    const material &x = a.lattice.materials[k], &y = b.lattice.materials[k];
    INFO("material " << k << " " << x.name);
    CHECK(x.rho == Approx(y.rho).epsilon(1e-14));
    CHECK(x.mu == Approx(y.mu).epsilon(1e-14));
    CHECK(x.lambda == Approx(y.lambda).epsilon(1e-14));
    CHECK(x.damping == Approx(y.damping).epsilon(1e-14));
  }
  CHECK(a.f1_hz == b.f1_hz);
  CHECK(a.f2_hz == b.f2_hz);
  CHECK(a.base == b.base);
  CHECK(a.base_medium == b.base_medium);
  REQUIRE(a.input_x);
  REQUIRE(a.input_y);
  for (double t : {0.0, 0.3, 0.5, 0.61, 1.0, 2.9}) {
    CHECK(a.input_x->velocity(t) == Approx(b.input_x->velocity(t)).margin(1e-15));
    CHECK(a.input_y->acceleration(t) == Approx(b.input_y->acceleration(t)).margin(1e-15));
  }
  CHECK(a.duration == b.duration);
  CHECK(a.sample_dt == b.sample_dt);
  CHECK(a.dt_factor == b.dt_factor);
  if (same_geometry) {
    REQUIRE(a.receivers.size() == b.receivers.size());
    for (std::size_t k = 0; k < a.receivers.size(); ++k) {
      CHECK(a.receivers[k].name == b.receivers[k].name);
      CHECK(a.receivers[k].x == b.receivers[k].x);
      CHECK(a.receivers[k].y == b.receivers[k].y);
    }
    const auto ma = build_lattice<float>(a.lattice), mb = build_lattice<float>(b.lattice);
    CHECK(ma.n == mb.n);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ma.n; ++i)
      differ += (ma.x0[i] != mb.x0[i] || ma.y0[i] != mb.y0[i] || ma.mat[i] != mb.mat[i]) ? 1 : 0;
    CHECK(differ == 0);
  }
}
}  // namespace

TEST_CASE("cases/wave-slope.toml is the C++ wave-slope scene", "[cases]") {
  same_physics(load_scene(root + "/cases/wave-slope.toml"), wave_slope_scene(2), true);
}

TEST_CASE("cases/wave-slope-uniform5.toml is the 5 % variant", "[cases]") {
  same_physics(load_scene(root + "/cases/wave-slope-uniform5.toml"), wave_slope_scene(2, 0.05), true);
}

TEST_CASE("cases/column-1d.toml has the column's layers, damping, base and input", "[cases]") {
  const scene a = load_scene(root + "/cases/column-1d.toml");
  const scene b = column_1d_scene(2);
  same_physics(a, b, false);
  CHECK(a.lattice.period_x > 0);
  // the same rows and materials up the column
  const auto ma = build_lattice<double>(a.lattice), mb = build_lattice<double>(b.lattice);
  auto column = [](const model<double>& m) {
    std::vector<std::pair<double, int>> c;
    for (std::size_t i = 0; i < m.n; ++i)
      if (m.x0[i] < m.D) c.push_back({m.y0[i], m.mat[i]});
    std::sort(c.begin(), c.end());
    return c;
  };
  CHECK(column(ma) == column(mb));
}

// ------------------------------------------------------------ centrifuge case

namespace {

/// a == b to `rel` relative (both 0 counts as equal).
bool close(double a, double b, double rel = 1e-12) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

}  // namespace

TEST_CASE("cases/centrifuge-collapse.toml is the shared case at prototype scale", "[cases]") {
  const scene p = load_scene(root + "/cases/centrifuge-collapse.toml");
  CHECK(p.name == "centrifuge-collapse");
  CHECK(p.lattice.D == 0.5);
  CHECK(p.lattice.re_over_D == 2.1);
  const std::vector<point2> domain = {{0, 0}, {80, 0}, {80, 5}, {50, 5}, {25, 30}, {0, 30}};
  REQUIRE(p.lattice.domain.vertices.size() == domain.size());
  for (std::size_t k = 0; k < domain.size(); ++k) {
    CHECK(p.lattice.domain.vertices[k].x == domain[k].x);
    CHECK(p.lattice.domain.vertices[k].y == domain[k].y);
  }
  REQUIRE(p.lattice.materials.size() == 1);
  const material& m = p.lattice.materials[0];
  const material ref = material::from_engineering("soil", 16, 60, 0.30);
  CHECK(m.rho == ref.rho);
  CHECK(m.mu == ref.mu);
  CHECK(m.lambda == ref.lambda);
  CHECK(m.mu == 60e6);
  CHECK(m.damping == 0.05);
  CHECK(m.cohesion == 361.73272228692639e3);  // the calibrated micro strength of the case file (issue 17)
  CHECK(m.friction_deg == 30);
  CHECK(p.f1_hz == 1);
  CHECK(p.f2_hz == 5);
  CHECK(p.failure.enabled);
  CHECK(p.gravity.g == 9.81);
  CHECK(p.container.enabled);
  CHECK(p.base == base_kind::fixed);
  CHECK(!p.input_x);
  CHECK(!p.input_y);
  REQUIRE(p.container.table_x);
  const motion& tx = *p.container.table_x;
  // 2 Hz at 100 gal on stage 1's plateau (2.25 cycles in), 700 gal in stage 7
  CHECK(tx.acceleration(2.25 / 2) == Approx(1.0).epsilon(1e-12));
  CHECK(tx.acceleration(42 + 2.25 / 2) == Approx(7.0).epsilon(1e-12));
  REQUIRE(p.receivers.size() == 4);
  CHECK(p.receivers[0].name == "slope-top");
  CHECK(p.receivers[0].x == 25);
  CHECK(p.receivers[0].y == 30);
  CHECK(p.receivers[3].name == "table-side");
  CHECK(p.collapse.receiver == "slope-top");
  CHECK(p.collapse.threshold_m == 1.0);
  // each stage: 10 cycles (5 s) of shaking and 4 cycles (2 s) of rest; the
  // stage k ends at 7 k s, at rest
  REQUIRE(p.collapse.stage_end_s.size() == 7);
  REQUIRE(p.collapse.stage_amplitude.size() == 7);
  for (int k = 1; k <= 7; ++k) {
    INFO("stage " << k);
    CHECK(p.collapse.stage_end_s[k - 1] == 7.0 * k);
    CHECK(p.collapse.stage_amplitude[k - 1] == k * 1.0);  // k x 100 gal
    const double end = 7.0 * k;
    CHECK(tx.velocity(end) == 0.0);
    CHECK(tx.displacement(end) == 0.0);
    CHECK(std::abs(tx.displacement(end - 2.0)) < 1e-12);  // the shaking is over 2 s before
    CHECK(tx.acceleration(end - 1.0) == 0.0);               // resting
  }
  CHECK(p.duration == 49.0);
  CHECK(p.duration == p.collapse.stage_end_s.back());
  CHECK(p.dt_factor == 0.5);
  CHECK(p.sample_dt == 0.01);
  CHECK(p.snapshot_dt == 1.0);
  // about 5,300 particles, as the case says
  const auto mp = build_lattice<double>(p.lattice);
  CHECK(mp.n > 5000);
  CHECK(mp.n < 5600);
}

TEST_CASE("cases/centrifuge-collapse-model.toml is the prototype at 1/50 scale and 50 g",
          "[cases]") {
  const scene p = load_scene(root + "/cases/centrifuge-collapse.toml");
  const scene m = load_scene(root + "/cases/centrifuge-collapse-model.toml");
  const double N = 50;  // lengths and times x 1/N, accelerations and frequencies x N
  // lattice and geometry: lengths
  CHECK(close(m.lattice.D * N, p.lattice.D));
  CHECK(m.lattice.re_over_D == p.lattice.re_over_D);
  CHECK(m.precision == p.precision);
  REQUIRE(m.lattice.domain.vertices.size() == p.lattice.domain.vertices.size());
  for (std::size_t k = 0; k < p.lattice.domain.vertices.size(); ++k) {
    INFO("vertex " << k);
    CHECK(close(m.lattice.domain.vertices[k].x * N, p.lattice.domain.vertices[k].x));
    CHECK(close(m.lattice.domain.vertices[k].y * N, p.lattice.domain.vertices[k].y));
  }
  CHECK(m.lattice.regions.size() == p.lattice.regions.size());
  CHECK(m.lattice.default_material == p.lattice.default_material);
  CHECK(m.lattice.period_x == p.lattice.period_x);
  // materials: density, moduli, stresses and angles unchanged
  REQUIRE(m.lattice.materials.size() == p.lattice.materials.size());
  for (std::size_t k = 0; k < p.lattice.materials.size(); ++k) {
    const material &a = m.lattice.materials[k], &b = p.lattice.materials[k];
    INFO("material " << k);
    CHECK(a.name == b.name);
    CHECK(close(a.rho, b.rho));
    CHECK(close(a.mu, b.mu));
    CHECK(close(a.lambda, b.lambda));
    CHECK(close(a.damping, b.damping));
    CHECK(close(a.cohesion, b.cohesion));
    CHECK(close(a.friction_deg, b.friction_deg));
  }
  // Rayleigh reference frequencies x N (the same damping ratio at the scaled frequency)
  CHECK(close(m.f1_hz, N * p.f1_hz));
  CHECK(close(m.f2_hz, N * p.f2_hz));
  // failure, gravity, container, base
  CHECK(m.failure.enabled == p.failure.enabled);
  CHECK(close(m.failure.skin_over_D, p.failure.skin_over_D));
  CHECK(close(m.gravity.g, N * p.gravity.g));
  CHECK(close(m.gravity.static_max_s * N, p.gravity.static_max_s));
  CHECK(close(m.gravity.static_tolerance, p.gravity.static_tolerance));
  CHECK(m.container.enabled == p.container.enabled);
  CHECK(m.base == p.base);
  CHECK(m.base_medium == p.base_medium);
  CHECK(!m.input_x);
  CHECK(!m.input_y);
  // the table motion: a x N, v x 1, d x 1/N at t / N
  REQUIRE(m.container.table_x);
  REQUIRE(p.container.table_x);
  const motion &tm = *m.container.table_x, &tp = *p.container.table_x;
  CHECK(close(tm.duration() * N, tp.duration()));
  const double a_scale = 7.0, v_scale = a_scale / (2 * 3.141592653589793 * 2), d_scale = v_scale / 12;
  int checked = 0;
  for (double t = 0.013; t < 50; t += 0.0917) {
    INFO("prototype t = " << t);
    // relative where the value is not near a zero crossing; absolute there
    CHECK(std::abs(tm.acceleration(t / N) - N * tp.acceleration(t)) <= 1e-12 * N * a_scale);
    CHECK(std::abs(tm.velocity(t / N) - tp.velocity(t)) <= 1e-12 * v_scale);
    CHECK(std::abs(tm.displacement(t / N) * N - tp.displacement(t)) <= 1e-12 * d_scale);
    if (std::abs(tp.displacement(t)) > 1e-3 * d_scale) {
      CHECK(close(tm.displacement(t / N) * N, tp.displacement(t), 1e-9));
      ++checked;
    }
  }
  CHECK(checked > 200);
  // receivers: lengths
  REQUIRE(m.receivers.size() == p.receivers.size());
  for (std::size_t k = 0; k < p.receivers.size(); ++k) {
    INFO("receiver " << p.receivers[k].name);
    CHECK(m.receivers[k].name == p.receivers[k].name);
    CHECK(close(m.receivers[k].x * N, p.receivers[k].x));
    CHECK(close(m.receivers[k].y * N, p.receivers[k].y));
  }
  // collapse: threshold (a length), stage ends (times), amplitudes (accelerations)
  CHECK(m.collapse.receiver == p.collapse.receiver);
  CHECK(close(m.collapse.threshold_m * N, p.collapse.threshold_m));
  REQUIRE(m.collapse.stage_end_s.size() == p.collapse.stage_end_s.size());
  REQUIRE(m.collapse.stage_amplitude.size() == p.collapse.stage_amplitude.size());
  for (std::size_t k = 0; k < p.collapse.stage_end_s.size(); ++k) {
    INFO("stage " << k + 1);
    CHECK(close(m.collapse.stage_end_s[k] * N, p.collapse.stage_end_s[k]));
    CHECK(close(m.collapse.stage_amplitude[k], N * p.collapse.stage_amplitude[k]));
  }
  // run and output: times; the step as the same fraction of the stable step
  CHECK(close(m.duration * N, p.duration));
  CHECK(m.dt_factor == p.dt_factor);
  CHECK(close(m.sample_dt * N, p.sample_dt));
  CHECK(close(m.snapshot_dt * N, p.snapshot_dt));
  // the same particles, scaled (the 1:1 face puts centres exactly on the
  // domain's edge: both scales must keep the same ones)
  const auto a = build_lattice<double>(m.lattice), b = build_lattice<double>(p.lattice);
  REQUIRE(a.n == b.n);
  std::vector<std::pair<double, double>> pa, pb;
  for (std::size_t i = 0; i < a.n; ++i) pa.push_back({a.x0[i] * N, a.y0[i] * N});
  for (std::size_t i = 0; i < b.n; ++i) pb.push_back({b.x0[i], b.y0[i]});
  std::sort(pa.begin(), pa.end());
  std::sort(pb.begin(), pb.end());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.n; ++i)
    differ += (std::abs(pa[i].first - pb[i].first) > 1e-12 * 80 ||
               std::abs(pa[i].second - pb[i].second) > 1e-12 * 80)
                  ? 1
                  : 0;
  CHECK(differ == 0);
}
