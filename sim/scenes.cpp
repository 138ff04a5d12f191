// sim/scenes.cpp: the shared reference scenes.
#include "mpsquake/scenes.hpp"

namespace mpsquake {

lattice_spec wave_slope_spec(double D, double re_over_D) {
  lattice_spec s;
  s.D = D;
  s.re_over_D = re_over_D;
  s.domain.vertices = {{0, 0}, {1600, 0}, {1600, 100}, {761, 100}, {600, 261}, {0, 261}};
  s.materials = {material::from_engineering("soft ground", 20, 720, 0.40),
                 material::from_engineering("ground", 25, 4200, 0.37),
                 material::from_engineering("rock", 26, 11000, 0.35)};
  s.default_material = 0;  // y >= 100
  s.regions = {{polygon::rectangle(-1, -1, 1601, 100), 1}, {polygon::rectangle(-1, -1, 1601, 40), 2}};
  s.tile_w = default_tile_w;
  s.tile_h = default_tile_h;
  return s;
}

}  // namespace mpsquake
