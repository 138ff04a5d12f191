// The two forms of the stiffness-proportional Rayleigh damping on layered
// columns against the exact solution (Haskell-Thomson, complex modulus
// M (1 + i w a2 h) per layer: element-wise damping, continuous in total
// stress at an interface). rayleigh.form = "particle" (the paper's H K)
// keeps the elastic stress continuous at a jump of h; "bond" (C_K = a2
// K[h mu, h lambda], model.hpp rayleigh_form) is the discrete analogue of
// the reference's element-wise damping.
//   case      the column of the cases: 161 / 60 / 40 m, h 7 / 3 / 3 %, on
//             its rock half-space;
//   contrast  the same layers with h 10 / 1 / 5 % over an elastic bedrock
//             half-space of another material.
// Each is compared with two references: the stated column (nominal) and the
// column between the particle centres (the dashpot row at D/2 to the top
// row's centres), which takes the free-surface offset (issue 15, item 3)
// out of the comparison. The test runs D = 4 and 2 m; MPSQUAKE_COLUMN_SWEEP
// = "4,2,1,0.5" runs those (bench/results/.../bond-damping).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "column_exact.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scenes.hpp"

using namespace mpsquake;

namespace {

struct errors {
  double x_nominal, y_nominal, x_centres, y_centres;
};

errors run_column(double D, bool contrast, rayleigh_form form) {
  scene sc = column_1d_scene(D);
  sc.damping_form = form;
  auto& mats = sc.lattice.materials;  // 0 soft, 1 ground, 2 rock
  material below = mats[2];
  if (contrast) {
    mats[0].damping = 0.10;
    mats[1].damping = 0.01;
    mats[2].damping = 0.05;
    below = colx::bedrock();
    mats.push_back(below);
    sc.base_medium = int(mats.size() - 1);
  } else {
    below = mats[2];
  }
  run_options o;
  o.threads = 2;
  const run_result r = run_scene(sc, o);
  const std::size_t S = r.receivers.t.size();
  const auto [ax, ay] = colx::record_of(r.receivers);
  const double a1 = colx::column_a1, a2 = colx::column_a2;
  const double soft_rows = std::floor((261 - 100 - D / 2) / D + 1e-9) + 1;
  errors e{};
  for (int nominal = 0; nominal < 2; ++nominal) {
    const double hs = nominal ? 161.0 : soft_rows * D - D / 2;
    const double hr = nominal ? 40.0 : 40.0 - D / 2;
    const std::vector<colx::layer_def> L{{hs, mats[0]}, {60, mats[1]}, {hr, mats[2]}};
    const auto ex = colx::surface_acceleration(L, below, a1, a2, false, 1, 4, 0.5, 0.005, S);
    const auto ey = colx::surface_acceleration(L, below, a1, a2, true, 1, 4, 0.5, 0.005, S);
    (nominal ? e.x_nominal : e.x_centres) = colx::nrmse(ax, ex);
    (nominal ? e.y_nominal : e.y_centres) = colx::nrmse(ay, ey);
  }
  std::printf("  %-8s D = %.1f m %-8s: NRMSE nominal x %6.3f %% y %6.3f %% | centres x %6.3f %% y %6.3f %%"
              " (%zu particles, %.2f s)\n",
              contrast ? "contrast" : "case", D, form == rayleigh_form::bond ? "bond" : "particle",
              100 * e.x_nominal, 100 * e.y_nominal, 100 * e.x_centres, 100 * e.y_centres, r.particles,
              r.stats.wall_seconds);
  return e;
}

}  // namespace

TEST_CASE("layered columns: the bond form against the particle form", "[column][bond]") {
  // D = 1 m by default (4 runs, about a minute on 2 cores); the record's
  // sweep: MPSQUAKE_COLUMN_SWEEP=4,2,1,0.5
  std::vector<double> Ds{1};
  if (const char* s = std::getenv("MPSQUAKE_COLUMN_SWEEP")) {
    Ds.clear();
    for (const char* c = s; *c;) {
      char* end = nullptr;
      Ds.push_back(std::strtod(c, &end));
      c = *end ? end + 1 : end;
    }
  }
  for (bool contrast : {false, true}) {
    for (double D : Ds) {
      const errors p = run_column(D, contrast, rayleigh_form::particle);
      const errors b = run_column(D, contrast, rayleigh_form::bond);
      if (D == 1) {
        // measured (2026-12-22): case bond 1.36 / 0.45 %, particle 2.69 / 1.87 %;
        // contrast bond 1.42 / 0.50 %, particle 3.58 / 2.82 % (nominal x / y).
        // The particle form's error stays at D = 0.5 m (2.0 / 1.7 %, 3.0 / 2.7 %),
        // the bond form's halves (0.67 / 0.23 %, 0.70 / 0.25 %).
        CHECK(b.x_nominal < 0.02);
        CHECK(b.y_nominal < 0.02);
        CHECK(b.x_nominal < 0.6 * p.x_nominal);
        CHECK(b.y_nominal < 0.4 * p.y_nominal);
      }
    }
  }
}
