// mpsquake/scenes.hpp: the geometry and materials of the shared reference
// scenes (../shared/cases), as lattice specifications.
#pragma once
#include "mpsquake/model.hpp"

namespace mpsquake {

/// `wave-slope` (shared/cases/wave-slope.md): x in [0, 1600] m, crest y = 261
/// for x <= 600, 1:1 face to the toe (761, 100), plain y = 100; layers rock
/// (y < 40), ground (40 <= y < 100), soft ground (y >= 100), seed Table 1.
/// Materials: 0 soft ground, 1 ground, 2 rock. Stored tiled (tiles of
/// default_tile_w x default_tile_h sites), the fastest storage measured for
/// this scene (bench/results/summary_*.md); set tile_w = tile_h = 0 for the
/// plain Morton-ordered storage without holes.
lattice_spec wave_slope_spec(double D = 2, double re_over_D = 2.1);

/// Tile shape of the lattice scenes, chosen by benchmark on the wave-slope
/// lattice (64 x 4: 7 % holes, 82 % of the neighbour loads contiguous).
inline constexpr int default_tile_w = 64;
inline constexpr int default_tile_h = 4;

}  // namespace mpsquake
