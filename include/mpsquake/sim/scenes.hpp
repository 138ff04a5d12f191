// mpsquake/sim/scenes.hpp: the geometry and materials of the shared reference
// scenes (the shared case descriptions, not in this repository), as lattice
// specifications.
#pragma once
#include "mpsquake/model.hpp"
#include "mpsquake/sim/scene.hpp"

namespace mpsquake {

/// `wave-slope` (the shared case wave-slope.md): x in [0, 1600] m, crest y = 261
/// for x <= 600, 1:1 face to the toe (761, 100), plain y = 100; layers rock
/// (y < 40), ground (40 <= y < 100), soft ground (y >= 100), seed Table 1.
/// Materials: 0 soft ground, 1 ground, 2 rock. Stored in row order
/// (lattice_spec::order), the fastest storage measured for this scene
/// (BM_ElasticStepLayout, bench/results/epyc-2c-avx512/2026-12-17-row-order/row_order_2026-12-17.txt; the tiled
/// storage that lost to it: bench/README.md, "Variants that lost").
lattice_spec wave_slope_spec(double D = 2, double re_over_D = 2.1);

/// The whole wave-slope case as a scene: the lattice above with the damping
/// of Table 1 (7 / 3 / 3 %; `uniform_h` >= 0 puts that ratio in all three
/// layers, e.g. 0.05 for the FEM references of tests/data/refs), f1 = 2 Hz,
/// f2 = 8 Hz, viscous base over rock with 2E Ricker input (A = 1 m/s2,
/// fc = 4 Hz, t0 = 0.5 s) in x and y, the five receivers, 3.0 s sampled
/// every 0.005 s. The same as cases/wave-slope.toml.
scene wave_slope_scene(double D = 2, double uniform_h = -1, double re_over_D = 2.1);

/// The 1-D site-response column of the wave-slope layers: rock 0-40 m,
/// ground 40-100 m, soft ground 100-261 m, `width` sites wide and periodic
/// in x, the same damping, base and input as wave_slope_scene, one receiver
/// "surface" at the top. Note that the lattice rows (centres D/2 + j D
/// inside the domain) represent a column of rows x D: 262 m at D = 2 m.
scene column_1d_scene(double D = 2, int width = 8, double re_over_D = 2.1);

}  // namespace mpsquake
