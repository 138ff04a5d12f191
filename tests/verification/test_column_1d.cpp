// 1-D layered column (periodic sides; rock 40 m, ground 60 m, soft ground
// over 100 m; Rayleigh damping 3 / 3 / 7 % with f1 = 2 Hz, f2 = 8 Hz; viscous
// rock base with 2E Ricker input in x and y): surface acceleration against
// the exact frequency-domain solution (Haskell-Thomson transfer matrices,
// complex modulus M (1 + i w a2 h), complex density rho (1 - i a1 h / w)).
// Requirement: NRMSE below 3 % for both components at D = 2 m.
//
// The test holds the stated column (161 / 60 / 40 m). A diagnostic is
// printed too ("as the lattice": the column between the dashpot row and the
// top edge of the particles); it fits worse. What fits best (measured with
// bench/speed_error at D = 1, 2, 4 m) is the free surface at the centres of
// the top row: at D = 2 m they lie on y = 261 m, the stated surface, hence
// the small error here; at D = 1 m (top centres at 260.5 m) the stated
// column gives 2.7 % but a 160.5 m soft layer 0.5 %, and at D = 4 m (258 m)
// 11 % against 1.9 % for 159 m.

#include <catch2/catch.hpp>

#include <cstdio>

#include "column_exact.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scenes.hpp"

using namespace mpsquake;

namespace {
struct column_result {
  double nrmse_x, nrmse_y, nrmse_x_nominal, nrmse_y_nominal, peak_x, peak_y;
  double wall;
  std::size_t particles, steps;
};

column_result run_column(double D, const std::string& precision) {
  scene sc = column_1d_scene(D);
  sc.precision = precision;
  run_options o;
  o.threads = 2;
  const run_result r = run_scene(sc, o);
  const std::size_t S = r.receivers.t.size();
  REQUIRE(S == 601);
  std::vector<double> ax(S), ay(S);
  for (std::size_t s = 0; s < S; ++s) {
    ax[s] = r.receivers.ax(s, 0);
    ay[s] = r.receivers.ay(s, 0);
  }
  const auto& mats = sc.lattice.materials;  // 0 soft, 1 ground, 2 rock
  // rows of the lattice in each layer: rock [0, 40), ground [40, 100), soft [100, 261]
  const double soft_rows = std::floor((261 - 100 - D / 2) / D + 1e-9) + 1;
  const double soft_lattice = soft_rows * D;
  column_result c{};
  const double a1 = 2 * (2 * std::numbers::pi * 2) * (2 * std::numbers::pi * 8) /
                    (2 * std::numbers::pi * 10);
  const double a2 = 2 / (2 * std::numbers::pi * 10);
  for (int nominal = 0; nominal < 2; ++nominal) {
    const double hs = nominal ? 161.0 : soft_lattice;
    // the lattice column runs from the dashpot row (y = D/2) to the top edge
    const double hr = nominal ? 40.0 : 40.0 - D / 2;
    const std::vector<colx::layer_def> L{{hs, mats[0]}, {60, mats[1]}, {hr, mats[2]}};
    const auto ex = colx::surface_acceleration(L, mats[2], a1, a2, false, 1, 4, 0.5, 0.005, S);
    const auto ey = colx::surface_acceleration(L, mats[2], a1, a2, true, 1, 4, 0.5, 0.005, S);
    (nominal ? c.nrmse_x_nominal : c.nrmse_x) = colx::nrmse(ax, ex);
    (nominal ? c.nrmse_y_nominal : c.nrmse_y) = colx::nrmse(ay, ey);
    if (!nominal) {
      double px = 0, py = 0, qx = 0, qy = 0;
      for (std::size_t s = 0; s < S; ++s) {
        px = std::max(px, std::abs(ax[s]));
        qx = std::max(qx, std::abs(ex[s]));
        py = std::max(py, std::abs(ay[s]));
        qy = std::max(qy, std::abs(ey[s]));
      }
      c.peak_x = px / qx;
      c.peak_y = py / qy;
    }
  }
  c.wall = r.stats.wall_seconds;
  c.particles = r.particles;
  c.steps = r.stats.steps;
  std::printf("  D = %.1f m %-6s: %zu particles, %zu steps, %.2f s | NRMSE x %.3f %%, y %.3f %% "
              "(as the lattice: soft %.0f m, rock 40 - D/2); nominal 161 m: x %.3f %%, y %.3f %%; peak ratio "
              "x %.4f y %.4f\n",
              D, precision.c_str(), c.particles, c.steps, c.wall, 100 * c.nrmse_x, 100 * c.nrmse_y,
              soft_lattice, 100 * c.nrmse_x_nominal, 100 * c.nrmse_y_nominal, c.peak_x, c.peak_y);
  return c;
}
}  // namespace

TEST_CASE("1-D layered column against Haskell-Thomson", "[column]") {
  // the stated column (161 / 60 / 40 m): NRMSE < 3 % at D = 2 m, both components
  const column_result c = run_column(2.0, "double");
  CHECK(c.nrmse_x_nominal < 0.03);
  CHECK(c.nrmse_y_nominal < 0.03);
  const column_result f = run_column(2.0, "float");
  CHECK(f.nrmse_x_nominal < 0.03);
  CHECK(f.nrmse_y_nominal < 0.03);
  // float costs nothing in accuracy here
  CHECK(std::abs(f.nrmse_x_nominal - c.nrmse_x_nominal) < 0.002);
  // convergence: D = 4 m to 2 m cuts the error at least in half
  const column_result c4 = run_column(4.0, "double");
  CHECK(c.nrmse_x_nominal < 0.5 * c4.nrmse_x_nominal);
  CHECK(c.nrmse_y_nominal < 0.5 * c4.nrmse_y_nominal);
}

// The viscous base stands for a half-space of its own material, which need
// not be that of the bottom layer (method spec, "Viscous boundary": the
// dashpot force is D rho V of the medium below). Here the column of the case
// sits on a denser, stiffer bedrock than its rock layer. The reference is
// the same Haskell-Thomson column over that half-space. Before the dashpot
// took the medium's density (it used V/D as an acceleration: rho_rock V D
// instead of rho_bedrock V D) this column was 15.3 % (x) and 15.3 % (y) off
// at D = 2 m; with it, 1.05 % and 1.38 %.
TEST_CASE("1-D column over a half-space of another material", "[column][halfspace]") {
  auto run = [](double D) {
    scene sc = column_1d_scene(D);
    sc.lattice.materials.push_back(colx::bedrock());
    sc.base_medium = int(sc.lattice.materials.size() - 1);
    run_options o;
    o.threads = 2;
    const run_result r = run_scene(sc, o);
    const std::size_t S = r.receivers.t.size();
    const auto [ax, ay] = colx::record_of(r.receivers);
    const auto& mats = sc.lattice.materials;  // 0 soft, 1 ground, 2 rock, 3 bedrock (below)
    const double a1 = colx::column_a1, a2 = colx::column_a2;
    const std::vector<colx::layer_def> L{{161, mats[0]}, {60, mats[1]}, {40, mats[2]}};
    const auto ex = colx::surface_acceleration(L, mats[3], a1, a2, false, 1, 4, 0.5, 0.005, S);
    const auto ey = colx::surface_acceleration(L, mats[3], a1, a2, true, 1, 4, 0.5, 0.005, S);
    const double nx = colx::nrmse(ax, ex), ny = colx::nrmse(ay, ey);
    std::printf("  half-space of bedrock (rho %.0f, Vs %.0f, Vp %.0f m/s) under rock (rho %.0f): "
                "D = %.0f m NRMSE x %.3f %%, y %.3f %%\n",
                mats[3].rho, mats[3].vs(), mats[3].vp(), mats[2].rho, D, 100 * nx, 100 * ny);
    return std::pair{nx, ny};
  };
  const auto [x2, y2] = run(2.0);
  CHECK(x2 < 0.03);
  CHECK(y2 < 0.03);
}
