// mpsquake/scenes.hpp: the geometry and materials of the shared reference
// scenes (../shared/cases), as lattice specifications.
#pragma once
#include "mpsquake/model.hpp"

namespace mpsquake {

/// `wave-slope` (shared/cases/wave-slope.md): x in [0, 1600] m, crest y = 261
/// for x <= 600, 1:1 face to the toe (761, 100), plain y = 100; layers rock
/// (y < 40), ground (40 <= y < 100), soft ground (y >= 100), seed Table 1.
/// Materials: 0 soft ground, 1 ground, 2 rock.
lattice_spec wave_slope_spec(double D = 2, double re_over_D = 2.1);

}  // namespace mpsquake
