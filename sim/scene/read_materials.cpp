// sim/scene/read_materials.cpp: the [[materials]] tables (unit weight, shear
// modulus, Poisson's ratio, damping, strength; values in other units caught
// with a hint) and [rayleigh], the reference frequencies of their damping.
#include <algorithm>

#include "sections.hpp"

namespace mpsquake::scene_io {

int material_names::lookup(const table_in& t, std::string_view k, const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  t.bad(k, "the name of a material (" + list_quoted(names) + ")",
        in_quotes(name) + suggestion(name, names));
}

namespace {

material read_material(const table_in& m) {
  const std::string name = m.string("name", "a material name (string)");
  if (name.empty()) m.bad("name", "a non-empty material name", "\"\"");

  const double gamma = m.number("unit_weight_kN_m3", "a unit weight (number, kN/m3)");
  if (!(gamma > 0)) m.bad("unit_weight_kN_m3", "a unit weight > 0 kN/m3", num(gamma));
  if (gamma > 200) {
    const std::string hint = gamma >= 1e4
                                 ? " (looks like N/m3: that is " + approx(gamma / 1e3) + " kN/m3)"
                                 : " (looks like a mass density in kg/m3: that is " +
                                       approx(gamma * standard_gravity / 1e3) + " kN/m3)";
    m.bad("unit_weight_kN_m3", "a unit weight 0 < gamma <= 200 kN/m3", num(gamma) + hint);
  }

  const double G = m.number("shear_modulus_MPa", "a shear modulus (number, MPa)");
  if (!(G > 0)) m.bad("shear_modulus_MPa", "a shear modulus G > 0 MPa", num(G));
  if (G > 1e5) {
    const std::string hint = G >= 1e8 ? " (looks like Pa: that is " + approx(G / 1e6) + " MPa)"
                                      : " (looks like kPa: that is " + approx(G / 1e3) + " MPa)";
    m.bad("shear_modulus_MPa", "a shear modulus 0 < G <= 1e5 MPa (100 GPa)", num(G) + hint);
  }

  const double nu = m.number("poisson", "Poisson's ratio (number)");
  if (!(nu > -1 && nu < 0.5)) {
    const std::string hint =
        nu >= 1 && nu < 50 ? " (looks like a percentage: use " + approx(nu / 100) + ")" : "";
    m.bad("poisson", "Poisson's ratio -1 < nu < 0.5", num(nu) + hint);
  }

  const bool pct = m.has("damping_percent"), ratio = m.has("damping_ratio");
  if (pct && ratio) m.bad("damping_ratio", "one of damping_percent and damping_ratio", "both");
  double h = 0;
  if (pct) {
    const double v = m.number("damping_percent", "a damping ratio (number, %)");
    if (!(v >= 0 && v < 100)) m.bad("damping_percent", "a damping ratio 0 <= h < 100 %", num(v));
    h = v / 100;
  } else if (ratio) {
    h = m.number("damping_ratio", "a damping ratio (number, fraction of critical)");
    if (!(h >= 0 && h < 1)) {
      const std::string hint =
          h >= 1 && h < 100 ? " (looks like a percentage: use damping_percent = " + num(h) + ")"
                            : "";
      m.bad("damping_ratio", "a damping ratio 0 <= h < 1 (fraction of critical)", num(h) + hint);
    }
  } else {
    m.missing("damping_percent",
              "a damping ratio: damping_percent (%) or damping_ratio (fraction)");
  }

  // micro strength of the bonds (used by scenes with failure)
  const double c_kpa = m.opt_number("cohesion_kPa", "a cohesion (number, kPa)").value_or(0.0);
  if (!(c_kpa >= 0)) m.bad("cohesion_kPa", "a cohesion c >= 0 kPa", num(c_kpa));
  if (c_kpa > 1e6)
    m.bad("cohesion_kPa", "a cohesion 0 <= c <= 1e6 kPa (1 GPa)",
          num(c_kpa) + " (looks like Pa: that is " + approx(c_kpa / 1e3) + " kPa)");
  const double phi = m.opt_number("friction_deg", "a friction angle (number, degrees)").value_or(0.0);
  if (!(phi >= 0 && phi < 90))
    m.bad("friction_deg", "a friction angle 0 <= phi < 90 degrees", num(phi));

  material mat;
  try {
    mat = material::from_engineering(name, gamma, G, nu);
  } catch (const std::exception& e) {
    m.bad("name", "a valid material", e.what());
  }
  mat.damping = h;
  mat.cohesion = c_kpa * 1e3;
  mat.friction_deg = phi;
  return mat;
}

}  // namespace

material_names read_materials(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  lattice_spec& s = sc.lattice;
  material_names mats;
  const std::string what = "an array of material tables ([[materials]])";
  const auto mt = root.opt_tables("materials", what);
  if (!root.has("materials")) root.missing("materials", what);
  if (mt.empty()) root.bad("materials", "at least one material", "an empty array");
  for (std::size_t i = 0; i < mt.size(); ++i) {
    const table_in m(c, *mt[i], elem("materials", i), "a material",
                     {"name", "unit_weight_kN_m3", "shear_modulus_MPa", "poisson",
                      "damping_percent", "damping_ratio", "cohesion_kPa", "friction_deg"});
    material mat = read_material(m);
    if (std::find(mats.names.begin(), mats.names.end(), mat.name) != mats.names.end())
      m.bad("name", "a material name not used before", in_quotes(mat.name));
    mats.names.push_back(mat.name);
    s.materials.push_back(std::move(mat));
  }
  return mats;
}

void read_rayleigh(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  const lattice_spec& s = sc.lattice;
  bool damped = false;
  for (const auto& m : s.materials) damped = damped || m.damping > 0;
  if (const toml::table* rt = root.opt_table("rayleigh", "a [rayleigh] table")) {
    const table_in r(c, *rt, "rayleigh", "[rayleigh]", {"f1_Hz", "f2_Hz", "form"});
    const std::string form =
        r.opt_string("form", "\"particle\" or \"bond\" (string)").value_or("particle");
    if (form == "bond")
      sc.damping_form = rayleigh_form::bond;
    else if (form != "particle")
      r.bad("form", "\"particle\" (the paper's H K) or \"bond\" (bond-wise, symmetric)",
            in_quotes(form));
    const double f1 = r.number("f1_Hz", "the first reference frequency (number, Hz)");
    if (!(f1 > 0)) r.bad("f1_Hz", "a reference frequency f1 > 0 Hz", num(f1));
    const double f2 = r.number("f2_Hz", "the second reference frequency (number, Hz)");
    if (!(f2 > f1))
      r.bad("f2_Hz", "a reference frequency f2 > f1_Hz = " + num(f1) + " Hz", num(f2));
    if (damped) {
      sc.f1_hz = f1;
      sc.f2_hz = f2;
    }
  } else if (damped) {
    root.missing("rayleigh", "a [rayleigh] table with f1_Hz < f2_Hz (a material is damped)");
  }
}

// The bond form runs in the elastic solver only: refused with failure,
// gravity or a container (read after those sections).
void check_rayleigh_form(const table_in& root, const scene& sc) {
  if (sc.damping_form != rayleigh_form::bond) return;
  if (!(sc.failure.enabled || sc.gravity.g > 0 || sc.container.enabled)) return;
  const toml::table* rt = root.opt_table("rayleigh", "a [rayleigh] table");
  const table_in r(root.context(), *rt, "rayleigh", "[rayleigh]", {"f1_Hz", "f2_Hz", "form"});
  r.bad("form",
        "\"particle\" in a scene with failure, gravity or a container (the bond form is "
        "implemented for the elastic solver only)",
        "\"bond\"");
}

}  // namespace mpsquake::scene_io
