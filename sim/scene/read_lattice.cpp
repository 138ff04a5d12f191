// sim/scene/read_lattice.cpp: the [lattice] table (docs/scene-files.md,
// "[lattice]"): spacing D, shift, influence radius, precision, order,
// surface correction.
#include <cmath>

#include "sections.hpp"

namespace mpsquake::scene_io {

table_in read_lattice(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  lattice_spec& s = sc.lattice;
  table_in lat(c, root.table("lattice", "a [lattice] table"), "lattice", "[lattice]",
               {"D", "re_over_D", "precision", "offset_m", "order", "surface_correction"});
  s.D = lat.number("D", "a lattice spacing (number, m)");
  if (!(s.D > 0)) lat.bad("D", "a lattice spacing D > 0 m", num(s.D));
  if (const toml::node* on = lat.find("offset_m")) {
    const point2 o = read_point(c, *on, lat.key("offset_m"));
    if (!(std::abs(o.x) < s.D && std::abs(o.y) < s.D))
      lat.bad("offset_m", "a lattice shift [dx, dy] with |dx|, |dy| < D = " + num(s.D) + " m",
              "[" + num(o.x) + ", " + num(o.y) + "]");
    s.offset_x = o.x;
    s.offset_y = o.y;
  }
  s.re_over_D = lat.number("re_over_D", "an influence radius in units of D (number)");
  if (!(s.re_over_D > 1 && s.re_over_D < 8)) {
    const std::string hint =
        s.re_over_D >= 8 ? " (if that is re in m, re_over_D = " + approx(s.re_over_D / s.D) + ")"
                         : "";
    lat.bad("re_over_D", "an influence radius 1 < re/D < 8", num(s.re_over_D) + hint);
  }
  sc.precision = lat.opt_string("precision", "\"double\" or \"float\"").value_or("double");
  if (sc.precision != "double" && sc.precision != "float")
    lat.bad("precision", "\"double\" or \"float\"",
            in_quotes(sc.precision) + suggestion(sc.precision, {"double", "float"}));
  const std::string order = lat.opt_string("order", "\"rows\" or \"morton\"").value_or("rows");
  if (order != "rows" && order != "morton")
    lat.bad("order", "\"rows\" or \"morton\"",
            in_quotes(order) + suggestion(order, {"rows", "morton"}));
  s.order = order == "rows" ? particle_order::rows : particle_order::morton;
  const std::string sc_name =
      lat.opt_string("surface_correction", "\"none\", \"volume\" or \"moment\" (string)")
          .value_or("none");
  if (sc_name == "none")
    s.surface = surface_correction::none;
  else if (sc_name == "volume")
    s.surface = surface_correction::volume;
  else if (sc_name == "moment")
    s.surface = surface_correction::moment;
  else
    lat.bad("surface_correction",
            "\"none\" (the seed's free surface), \"volume\" (factor 2 n0 / (n_i + n_j)) or "
            "\"moment\" (factors fitted to the bulk moment of the neighbourhood)",
            in_quotes(sc_name) + suggestion(sc_name, {"none", "volume", "moment"}));
  return lat;
}

}  // namespace mpsquake::scene_io
