// sim/scene/read_biaxial.cpp: the [biaxial] section (docs/scene-files.md,
// "The biaxial test"): the specimen's width (its domain, in place of
// [geometry]), the confining pressure, the axial strain rate and the strain
// at which the test ends; the scene's duration follows from them.
#include <cmath>

#include "geometry_checks.hpp"
#include "sections.hpp"

namespace mpsquake::scene_io {

bool has_biaxial(const table_in& root) { return root.has("biaxial"); }

void read_biaxial(const table_in& root, const table_in& lat, scene& sc) {
  const ctx& c = root.context();
  const table_in b(c, root.table("biaxial", "a [biaxial] table"), "biaxial", "[biaxial]",
                   {"width_m", "confining_kPa", "strain_rate_per_s", "axial_strain_end",
                    "confine_s", "ramp_s", "peak_drop"});
  // the sections a biaxial scene builds itself or has no use for
  for (const char* k : {"geometry", "layers", "regions", "container", "gravity", "base", "input",
                        "collapse"})
    if (root.has(k))
      root.bad(k,
               std::string("no [") + k +
                   "] in a biaxial scene (the specimen, its platens and its loading come from "
                   "[biaxial]; no gravity)",
               "a [" + std::string(k) + "] section");
  lattice_spec& s = sc.lattice;
  if (s.materials.size() != 1)
    root.bad("materials", "exactly one [[materials]] entry in a biaxial scene (the specimen's)",
             std::to_string(s.materials.size()) + " materials");
  biaxial_spec& bx = sc.biaxial;
  bx.enabled = true;
  bx.width = b.number("width_m", "the specimen's width (number, m)");
  const double cols = bx.width / s.D;
  if (!(bx.width > 0) || std::abs(cols - std::round(cols)) > 1e-9 * cols || std::round(cols) < 4)
    b.bad("width_m",
          "a width that is a whole number >= 4 of lattice spacings (lattice.D = " + num(s.D) +
              " m)",
          num(bx.width) + " m (" + approx(cols) + " D)");
  if (s.offset_x != 0 || s.offset_y != 0)
    lat.bad("offset_m", "no lattice offset in a biaxial scene (the specimen fills whole cells)",
            num(s.offset_x) + ", " + num(s.offset_y));
  bx.confining = 1e3 * b.number("confining_kPa", "a confining pressure sigma3 (number, kPa)");
  if (!(bx.confining >= 0 && bx.confining <= 1e9))
    b.bad("confining_kPa", "a confining pressure 0 <= sigma3 <= 1e6 kPa",
          num(bx.confining / 1e3));
  bx.strain_rate = b.number("strain_rate_per_s", "an axial strain rate (number, 1/s)");
  if (!(bx.strain_rate > 0 && bx.strain_rate <= 10))
    b.bad("strain_rate_per_s", "an axial strain rate 0 < rate <= 10 /s", num(bx.strain_rate));
  bx.axial_strain_end =
      b.opt_number("axial_strain_end", "the axial strain that ends the test (number)").value_or(0.05);
  if (!(bx.axial_strain_end > 0 && bx.axial_strain_end <= 0.5))
    b.bad("axial_strain_end", "an axial strain 0 < strain <= 0.5", num(bx.axial_strain_end));
  // the times default to 20 (confining) and 10 (ramp) shear-wave transits of the height
  const double transit = 2 * bx.width / s.materials.front().vs();
  bx.confine_s = b.opt_number("confine_s", "a time (number, s)").value_or(20 * transit);
  if (!(bx.confine_s > 0))
    b.bad("confine_s", "a time > 0 s to bring the confining pressure up and hold it",
          num(bx.confine_s));
  bx.ramp_s = b.opt_number("ramp_s", "a time (number, s)").value_or(10 * transit);
  if (!(bx.ramp_s > 0)) b.bad("ramp_s", "a time > 0 s to ramp the platen's speed up", num(bx.ramp_s));
  if (bx.ramp_s * bx.strain_rate / 2 >= bx.axial_strain_end)
    b.bad("ramp_s",
          "a velocity ramp that ends before axial_strain_end (ramp_s x strain_rate_per_s / 2 < " +
              num(bx.axial_strain_end) + ")",
          num(bx.ramp_s) + " s");
  bx.peak_drop = b.opt_number("peak_drop", "a fraction of the peak deviator (number)").value_or(0.2);
  if (!(bx.peak_drop >= 0 && bx.peak_drop < 1))
    b.bad("peak_drop",
          "a fraction 0 <= drop < 1 (the test ends when q falls below (1 - drop) q_peak; 0: never)",
          num(bx.peak_drop));
  s.domain = polygon::rectangle(0, 0, bx.width, 2 * bx.width);
  s.default_material = 0;
  sc.duration = bx.confine_s + bx.ramp_s / 2 + bx.axial_strain_end / bx.strain_rate;
}

}  // namespace mpsquake::scene_io
