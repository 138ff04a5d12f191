// sim/scenes.cpp: the shared reference scenes.
#include "mpsquake/sim/scenes.hpp"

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
  return s;
}

namespace {
void table1_damping(lattice_spec& s, double uniform_h) {
  const double h[3] = {0.07, 0.03, 0.03};
  for (std::size_t k = 0; k < 3; ++k) s.materials[k].damping = uniform_h >= 0 ? uniform_h : h[k];
}
void ricker_base(scene& sc) {
  sc.f1_hz = 2;
  sc.f2_hz = 8;
  sc.base = base_kind::viscous;
  sc.base_medium = 2;  // rock
  std::shared_ptr<const motion> r = make_ricker(1.0, 4.0, 0.5);
  sc.input_x = r;
  sc.input_y = r;
  sc.duration = 3.0;
  sc.dt_factor = 0.9;
  sc.sample_dt = 0.005;
}
}  // namespace

scene wave_slope_scene(double D, double uniform_h, double re_over_D) {
  scene sc;
  sc.name = uniform_h >= 0 ? "wave-slope-uniform" : "wave-slope";
  sc.lattice = wave_slope_spec(D, re_over_D);
  table1_damping(sc.lattice, uniform_h);
  ricker_base(sc);
  sc.receivers = {{"slope-top", 600, 261}, {"crest", 200, 261}, {"mid-face", 680.5, 180.5},
                  {"toe", 761, 100}, {"plain", 1200, 100}};
  return sc;
}

scene column_1d_scene(double D, int width, double re_over_D) {
  scene sc;
  sc.name = "column-1d";
  lattice_spec& s = sc.lattice;
  s.D = D;
  s.re_over_D = re_over_D;
  s.domain = polygon::rectangle(0, 0, width * D, 261);
  s.period_x = width * D;
  s.materials = wave_slope_spec(D).materials;
  s.default_material = 0;
  s.regions = {{polygon::rectangle(-1, -1, width * D + 1, 100), 1},
               {polygon::rectangle(-1, -1, width * D + 1, 40), 2}};
  table1_damping(s, -1);
  ricker_base(sc);
  sc.receivers = {{"surface", (width / 2) * D + D / 2, 261}};
  return sc;
}

}  // namespace mpsquake
