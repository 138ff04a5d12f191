// sim/scene/read_geometry.cpp: [geometry] (the domain, periodic x), the
// [[layers]] and [[regions]] that place the materials in it.
//
// Layers become regions exactly as sim/scenes.cpp writes the wave-slope
// scene: the top layer is the default material, and every lower layer, from
// the top down, a rectangle reaching 1 m beyond the domain from below up to
// the layer's top (the last region containing a point wins).
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry_checks.hpp"
#include "sections.hpp"

namespace mpsquake::scene_io {
namespace {

struct layer_in {
  std::size_t index;  ///< in the file
  int material;
  std::optional<double> y_min, y_max;
  const table_in* t;
};

/// Layers to regions, the way sim/scenes.cpp writes them (see the file's head).
void read_layers(const table_in& root, const std::vector<const toml::table*>& tables,
                 const material_names& mats, const polygon::box& box, lattice_spec& s) {
  const ctx& c = root.context();
  std::vector<table_in> ts;
  ts.reserve(tables.size());
  for (std::size_t i = 0; i < tables.size(); ++i)
    ts.emplace_back(c, *tables[i], elem("layers", i), "a layer",
                    std::vector<std::string>{"material", "y_min", "y_max"});
  std::vector<layer_in> ls;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const table_in& t = ts[i];
    layer_in l{i, mats.lookup(t, "material", t.string("material", "a material name (string)")),
               t.opt_number("y_min", "the layer's bottom (number, m)"),
               t.opt_number("y_max", "the layer's top (number, m)"), &t};
    if (l.y_min && l.y_max && !(*l.y_min < *l.y_max))
      t.bad("y_max", "a top above the layer's bottom y_min = " + num(*l.y_min) + " m",
            num(*l.y_max));
    ls.push_back(l);
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::stable_sort(ls.begin(), ls.end(), [&](const layer_in& a, const layer_in& b) {
    return a.y_min.value_or(-inf) < b.y_min.value_or(-inf);
  });
  for (std::size_t i = 0; i < ls.size(); ++i) {
    const layer_in& l = ls[i];
    if (!l.y_min && i > 0)
      l.t->missing("y_min", "a bottom y_min (m): only the lowest layer may leave it open");
    if (!l.y_max && i + 1 < ls.size())
      l.t->missing("y_max", "a top y_max (m): only the highest layer may leave it open");
    if (i > 0) {
      const layer_in& below = ls[i - 1];
      const double top = *below.y_max, bot = *l.y_min;
      if (std::abs(top - bot) > 1e-9 * (1 + std::abs(top)))
        l.t->bad("y_min",
                 "the top of the layer below (" + elem("layers", below.index) + ".y_max = " +
                     num(top) + " m): layers must tile the domain without gaps or overlaps",
                 num(bot));
    }
  }
  if (ls.front().y_min && *ls.front().y_min > box.ymin)
    ls.front().t->bad("y_min",
                      "a lowest layer reaching the bottom of the domain (y_min <= " +
                          num(box.ymin) + " m, or no y_min)",
                      num(*ls.front().y_min));
  if (ls.back().y_max && *ls.back().y_max < box.ymax)
    ls.back().t->bad("y_max",
                     "a highest layer reaching the top of the domain (y_max >= " + num(box.ymax) +
                         " m, or no y_max)",
                     num(*ls.back().y_max));
  s.default_material = ls.back().material;
  for (std::size_t i = ls.size() - 1; i-- > 0;)
    s.regions.push_back({polygon::rectangle(box.xmin - 1, box.ymin - 1, box.xmax + 1, *ls[i].y_max),
                         ls[i].material});
}

}  // namespace

table_in read_geometry(const table_in& root, const table_in& lat, scene& sc) {
  const ctx& c = root.context();
  lattice_spec& s = sc.lattice;
  table_in geo(c, root.table("geometry", "a [geometry] table"), "geometry", "[geometry]",
               {"domain", "periodic_x", "default_material"});
  s.domain = read_polygon(geo, "domain");
  const polygon::box box = s.domain.bounds();
  const double re = s.re_over_D * s.D;
  if (!(s.D < std::min(box.xmax - box.xmin, box.ymax - box.ymin)))
    lat.bad("D",
            "a spacing smaller than the domain (" + num(box.xmax - box.xmin) + " m x " +
                num(box.ymax - box.ymin) + " m)",
            num(s.D));
  if (s.domain.area() / (s.D * s.D) > 1e9)
    lat.bad(
        "D", "a spacing giving at most 1e9 particles (domain area / D^2)",
        num(s.D) + " (" + approx(s.domain.area() / (s.D * s.D)) + " particles; is D in m?)");
  if (geo.opt_bool("periodic_x", "true or false").value_or(false)) {
    const double P = box.xmax - box.xmin;
    if (!is_multiple(box.xmin, s.D) || !is_multiple(box.xmax, s.D))
      geo.bad("periodic_x",
              "a domain whose x extent ends on lattice cell boundaries (multiples of D = " +
                  num(s.D) + " m) to be periodic",
              "x from " + num(box.xmin) + " to " + num(box.xmax) + " m");
    if (P < 3 * re)
      geo.bad("periodic_x", "a period (the domain's x extent) >= 3 re = " + approx(3 * re) + " m",
              num(P) + " m");
    s.period_x = P;
  }
  return geo;
}

void read_layers_and_regions(const table_in& root, const table_in& geo,
                             const material_names& mats, scene& sc) {
  const ctx& c = root.context();
  lattice_spec& s = sc.lattice;
  const polygon::box box = s.domain.bounds();
  const auto layer_tables = root.opt_tables("layers", "an array of layer tables ([[layers]])");
  if (root.has("layers") && layer_tables.empty())
    root.bad("layers", "at least one layer (or no layers key)", "an empty array");
  if (!layer_tables.empty()) {
    if (geo.has("default_material"))
      geo.bad("default_material",
              "no default_material when there are layers (the highest layer is the default)",
              describe(*geo.find("default_material")));
    read_layers(root, layer_tables, mats, box, s);
  } else if (auto dm = geo.opt_string("default_material", "a material name (string)")) {
    s.default_material = mats.lookup(geo, "default_material", *dm);
  } else if (s.materials.size() == 1) {
    s.default_material = 0;
  } else {
    geo.missing("default_material",
                "the material outside the regions (needed without [[layers]] "
                "when there is more than one material)");
  }
  const auto region_tables = root.opt_tables("regions", "an array of region tables ([[regions]])");
  for (std::size_t i = 0; i < region_tables.size(); ++i) {
    const table_in r(c, *region_tables[i], elem("regions", i), "a region", {"material", "polygon"});
    const int m = mats.lookup(r, "material", r.string("material", "a material name (string)"));
    s.regions.push_back({read_polygon(r, "polygon"), m});
  }
}

}  // namespace mpsquake::scene_io
