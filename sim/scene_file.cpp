// sim/scene_file.cpp: reading and validating TOML scene files (schema in
// docs/scene-files.md).
//
// The file is parsed with toml++, the --set overrides are written into the
// parsed table, and then every table is read through a `table_in`, which
// first rejects keys the schema does not know (with a "did you mean" hint)
// and then reads each field with its type, range and units checked. Nothing
// is built before the whole scene has been read; the first problem found
// throws a scene_error
//   "<file>[:line:col]: <key path>: expected <what>, got <value>[ (from --set ...)]".
//
// Layers become regions exactly as sim/scenes.cpp writes the wave-slope
// scene: the top layer is the default material, and every lower layer, from
// the top down, a rectangle reaching 1 m beyond the domain from below up to
// the layer's top (the last region containing a point wins).
#include "mpsquake/sim/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <toml++/toml.h>

namespace mpsquake {
namespace {

constexpr double standard_gravity = 9.81;  // m/s2, as the shared cases convert g

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A derived value (1 / fc, 3 re, a unit conversion): six digits.
std::string approx(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string in_quotes(std::string_view s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o + '"';
}

std::string list_quoted(const std::vector<std::string>& v) {
  std::string o;
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + in_quotes(v[i]);
  return o;
}

/// The value as it reads in a message: numbers plain, strings quoted,
/// containers by kind.
std::string describe(const toml::node& n) {
  if (auto* i = n.as_integer()) return std::to_string(i->get());
  if (auto* f = n.as_floating_point()) return num(f->get());
  if (auto* s = n.as_string()) return in_quotes(s->get());
  if (auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto* a = n.as_array()) return "an array of " + std::to_string(a->size());
  if (n.is_table()) return "a table";
  return "a date/time";
}

/// The same with the type named, for type errors.
std::string describe_typed(const toml::node& n) {
  if (n.is_integer() || n.is_floating_point()) return "the number " + describe(n);
  if (n.is_string()) return "the string " + describe(n);
  if (n.is_boolean()) return "the boolean " + describe(n);
  return describe(n);
}

// --- "did you mean": edit distance, case-insensitive

std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto low = [](char ch) { return char(std::tolower(static_cast<unsigned char>(ch))); };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] =
          std::min({row[j] + 1, row[j - 1] + 1, diag + (low(a[i - 1]) == low(b[j - 1]) ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// "; did you mean 'x'?" naming the closest candidates, or "".
std::string suggestion(std::string_view given, const std::vector<std::string>& candidates) {
  std::size_t best = std::numeric_limits<std::size_t>::max();
  std::vector<std::string> near;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(given, c);
    // a key with its unit suffix left off, or the other way round
    const bool prefix = given.size() >= 3 && (c.starts_with(given) || given.starts_with(c));
    if (prefix) d = std::min<std::size_t>(d, 1);
    if (d > std::max<std::size_t>(2, given.size() / 3) && !prefix) continue;
    if (d < best) {
      best = d;
      near.clear();
    }
    if (d == best) near.push_back(c);
  }
  if (near.empty()) return "";
  std::string o = "; did you mean ";
  for (std::size_t i = 0; i < near.size(); ++i)
    o += (i ? (i + 1 == near.size() ? " or " : ", ") : "") + in_quotes(near[i]);
  return o + "?";
}

// --- where a problem is, and the message

struct override_record {
  std::string key;   ///< normalised key path ("materials[2].poisson")
  std::string text;  ///< as given ("materials.rock.poisson=0.3")
};

struct ctx {
  std::string source;         ///< the file's name in messages
  std::filesystem::path dir;  ///< relative paths in the scene are relative to it
  std::vector<override_record> overrides;
};

/// Is `a` the key path `b` or inside it ("a.b[1].c" inside "a.b")?
bool within(std::string_view a, std::string_view b) {
  return a.starts_with(b) && (a.size() == b.size() || a[b.size()] == '.' || a[b.size()] == '[');
}

[[noreturn]] void fail_at(const ctx& c, const toml::source_region* at, std::string_view key,
                          std::string_view expected, std::string_view got) {
  std::string msg = c.source;
  // line:column only for what was read from the file (not for --set values)
  if (at && at->begin.line > 0 && at->path && *at->path == c.source)
    msg += ":" + std::to_string(at->begin.line) + ":" + std::to_string(at->begin.column);
  msg += ": ";
  msg += key;
  msg += ": expected ";
  msg += expected;
  msg += ", got ";
  msg += got;
  for (auto it = c.overrides.rbegin(); it != c.overrides.rend(); ++it)
    if (within(key, it->key) || within(it->key, key)) {
      msg += " (from --set " + it->text + ")";
      break;
    }
  throw scene_error(msg);
}

[[noreturn]] void fail(const ctx& c, const toml::node* at, std::string_view key,
                       std::string_view expected, std::string_view got) {
  fail_at(c, at ? &at->source() : nullptr, key, expected, got);
}

std::string join(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}
std::string elem(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

// --- reading one table of the schema

/// One table of the scene: construction rejects the keys not in `keys`
/// (`what` names the table in that message); the getters check types.
class table_in {
 public:
  table_in(const ctx& c, const toml::table& t, std::string path, std::string_view what,
           std::vector<std::string> keys)
      : c_(c), t_(t), path_(std::move(path)) {
    for (auto&& kv : t_) {
      const toml::key& k = kv.first;
      if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
      std::string allowed;
      for (std::size_t i = 0; i < keys.size(); ++i) allowed += (i ? ", " : "") + keys[i];
      fail_at(c_, &k.source(), join(path_, k.str()),
              "a key of " + std::string(what) + " (" + allowed + ")",
              "the unknown key " + in_quotes(k.str()) + suggestion(k.str(), keys));
    }
  }

  const ctx& context() const { return c_; }
  const std::string& path() const { return path_; }
  std::string key(std::string_view k) const { return join(path_, k); }
  const toml::node* find(std::string_view k) const { return t_.get(k); }
  bool has(std::string_view k) const { return find(k) != nullptr; }

  /// A problem with the value of `k` (at the value, else at the table).
  [[noreturn]] void bad(std::string_view k, std::string_view expected, std::string_view got) const {
    const toml::node* n = find(k);
    fail(c_, n ? n : &t_, key(k), expected, got);
  }
  [[noreturn]] void missing(std::string_view k, std::string_view expected) const {
    fail(c_, &t_, key(k), expected, "nothing (the key is missing)");
  }

  std::optional<double> opt_number(std::string_view k, std::string_view what) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    double v = 0;
    if (auto* i = n->as_integer())
      v = double(i->get());
    else if (auto* f = n->as_floating_point())
      v = f->get();
    else
      bad(k, what, describe_typed(*n));
    if (!std::isfinite(v)) bad(k, "a finite number: " + std::string(what), describe(*n));
    return v;
  }
  double number(std::string_view k, std::string_view what) const {
    if (auto v = opt_number(k, what)) return *v;
    missing(k, what);
  }

  std::optional<std::string> opt_string(std::string_view k, std::string_view what) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    if (auto* s = n->as_string()) return s->get();
    bad(k, what, describe_typed(*n));
  }
  std::string string(std::string_view k, std::string_view what) const {
    if (auto v = opt_string(k, what)) return *v;
    missing(k, what);
  }

  std::optional<bool> opt_bool(std::string_view k, std::string_view what) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    if (auto* b = n->as_boolean()) return b->get();
    bad(k, what, describe_typed(*n));
  }

  const toml::table* opt_table(std::string_view k, std::string_view what) const {
    const toml::node* n = find(k);
    if (!n) return nullptr;
    if (auto* t = n->as_table()) return t;
    bad(k, what, describe_typed(*n));
  }
  const toml::table& table(std::string_view k, std::string_view what) const {
    if (auto* t = opt_table(k, what)) return *t;
    missing(k, what);
  }

  const toml::array* opt_array(std::string_view k, std::string_view what) const {
    const toml::node* n = find(k);
    if (!n) return nullptr;
    if (auto* a = n->as_array()) return a;
    bad(k, what, describe_typed(*n));
  }

  /// An array of tables (`[[k]]`), each element checked to be a table.
  std::vector<const toml::table*> opt_tables(std::string_view k, std::string_view what) const {
    std::vector<const toml::table*> out;
    const toml::array* a = opt_array(k, what);
    if (!a) return out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_table()) fail(c_, &e, elem(key(k), i), what, describe_typed(e));
      out.push_back(e.as_table());
    }
    return out;
  }

 private:
  const ctx& c_;
  const toml::table& t_;
  std::string path_;
};

/// A point [x, y] (m).
point2 read_point(const ctx& c, const toml::node& n, const std::string& key) {
  const toml::array* a = n.as_array();
  const std::string what = "a point [x, y] of two numbers (m)";
  if (!a || a->size() != 2) fail(c, &n, key, what, describe_typed(n));
  double xy[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node& e = *a->get(i);
    if (auto* iv = e.as_integer())
      xy[i] = double(iv->get());
    else if (auto* fv = e.as_floating_point())
      xy[i] = fv->get();
    else
      fail(c, &e, elem(key, i), "a coordinate (number, m)", describe_typed(e));
    if (!std::isfinite(xy[i])) fail(c, &e, elem(key, i), "a finite coordinate (m)", describe(e));
  }
  return {xy[0], xy[1]};
}

double cross(point2 o, point2 a, point2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool segments_meet(point2 p1, point2 p2, point2 q1, point2 q2) {
  auto sgn = [](double v) { return (v > 0) - (v < 0); };
  const int d1 = sgn(cross(q1, q2, p1)), d2 = sgn(cross(q1, q2, p2));
  const int d3 = sgn(cross(p1, p2, q1)), d4 = sgn(cross(p1, p2, q2));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto on = [](point2 a, point2 b, point2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
  };
  return (d1 == 0 && on(q1, q2, p1)) || (d2 == 0 && on(q1, q2, p2)) ||
         (d3 == 0 && on(p1, p2, q1)) || (d4 == 0 && on(p1, p2, q2));
}

double polygon_area(const polygon& p) {
  double a = 0;
  const std::size_t n = p.vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    a += p.vertices[j].x * p.vertices[i].y - p.vertices[i].x * p.vertices[j].y;
  return std::abs(a) / 2;
}

/// A simple polygon: at least 3 vertices, no repeated neighbours, edges
/// meeting only at their shared vertex, an area.
polygon read_polygon(const table_in& t, std::string_view k) {
  const ctx& c = t.context();
  const std::string what = "a polygon: an array of at least 3 points [x, y] (m)";
  const toml::array* a = t.opt_array(k, what);
  if (!a) t.missing(k, what);
  if (a->size() < 3) t.bad(k, what, describe(*a));
  polygon p;
  for (std::size_t i = 0; i < a->size(); ++i)
    p.vertices.push_back(read_point(c, *a->get(i), elem(t.key(k), i)));
  const std::size_t n = p.vertices.size();
  auto at = [&](std::size_t i) -> std::string {
    std::string v = "(";  // (appended piecewise: "(" + std::string trips g++ 12's -Wrestrict)
    v += num(p.vertices[i].x);
    v += ", ";
    v += num(p.vertices[i].y);
    v += ")";
    return v;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (p.vertices[i].x == p.vertices[j].x && p.vertices[i].y == p.vertices[j].y)
      fail(c, a->get(j), elem(t.key(k), j), "a vertex different from the one before it",
           at(j) + " twice");
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
      if (segments_meet(p.vertices[i], p.vertices[(i + 1) % n], p.vertices[j],
                        p.vertices[(j + 1) % n]))
        fail(c, a->get(j), elem(t.key(k), j),
             "a simple polygon (edges meeting only at their shared vertices)",
             "the edge " + at(j) + "-" + at((j + 1) % n) + " meeting the edge " + at(i) + "-" +
                 at((i + 1) % n));
    }
  if (!(polygon_area(p) > 0)) t.bad(k, "a polygon with an area", "collinear vertices");
  return p;
}

struct bbox {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
};
bbox bounds(const polygon& p) {
  bbox b;
  for (auto v : p.vertices) {
    b.xmin = std::min(b.xmin, v.x);
    b.xmax = std::max(b.xmax, v.x);
    b.ymin = std::min(b.ymin, v.y);
    b.ymax = std::max(b.ymax, v.y);
  }
  return b;
}

bool is_multiple(double v, double D) {
  const double r = v / D;
  return std::abs(r - std::round(r)) <= 1e-9 * std::max(1.0, std::abs(r));
}

// --- the sections of the scene

struct material_names {
  std::vector<std::string> names;
  /// Index of the material named by the string value of `k` in `t`.
  int lookup(const table_in& t, std::string_view k, const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return int(i);
    t.bad(k, "the name of a material (" + list_quoted(names) + ")",
          in_quotes(name) + suggestion(name, names));
  }
};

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

struct layer_in {
  std::size_t index;  ///< in the file
  int material;
  std::optional<double> y_min, y_max;
  const table_in* t;
};

/// Layers to regions, the way sim/scenes.cpp writes them (see the file's head).
void read_layers(const table_in& root, const std::vector<const toml::table*>& tables,
                 const material_names& mats, const bbox& box, lattice_spec& s) {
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

/// The stages of a stepped-sine motion as read (for the collapse report).
struct stepped_sine_params {
  double frequency = 0;
  std::vector<sine_stage> stages;
  double t_start = 0;
};

/// Limits of a motion: |amplitude| <= max_amplitude (m/s2), described as
/// `amplitude_what` in messages.
struct motion_limits {
  std::string what = "an input motion";  ///< "an input motion", "a table motion"
  double max_amplitude = 100;
  std::string amplitude_what = "an amplitude |A| <= 100 m/s2 (about 10 g)";
};

/// One motion table (input.x, input.y, container.table_x); `stepped`, when
/// given, receives a stepped sine's stages.
std::shared_ptr<const motion> read_motion(const table_in& parent, std::string_view dir_key,
                                          const motion_limits& lim = {},
                                          std::optional<stepped_sine_params>* stepped = nullptr) {
  const ctx& c = parent.context();
  const toml::table* tt = parent.opt_table(dir_key, lim.what + " (table with a kind)");
  if (!tt) return nullptr;
  const std::string key = parent.key(dir_key);
  // the kind decides the keys
  std::string kind;
  {
    const toml::node* k = tt->get("kind");
    if (!k)
      fail(c, tt, join(key, "kind"),
           "the kind of motion (\"ricker\", \"stepped-sine\" or \"file\")",
           "nothing (the key is missing)");
    if (!k->is_string())
      fail(c, k, join(key, "kind"), "the kind of motion (string)", describe_typed(*k));
    kind = k->as_string()->get();
  }
  auto amplitude = [&lim](const table_in& t, std::string_view k) {
    const double a = t.number(k, "an acceleration amplitude (number, m/s2)");
    if (std::abs(a) > lim.max_amplitude)
      t.bad(k, lim.amplitude_what,
            num(a) + " (looks like gal = cm/s2: that is " + approx(a / 100) + " m/s2)");
    return a;
  };
  try {
    if (kind == "ricker") {
      const table_in t(c, *tt, key, "a ricker input", {"kind", "amplitude_m_s2", "fc_Hz", "t0_s"});
      const double A = amplitude(t, "amplitude_m_s2");
      const double fc = t.number("fc_Hz", "a centre frequency (number, Hz)");
      if (!(fc > 0)) t.bad("fc_Hz", "a centre frequency fc > 0 Hz", num(fc));
      const double t0 = t.number("t0_s", "the time of the peak (number, s)");
      if (!(t0 * fc >= 1))
        t.bad("t0_s",
              "a peak time t0 >= 1 / fc_Hz = " + approx(1 / fc) +
                  " s, so that the wavelet starts from rest",
              num(t0));
      return make_ricker(A, fc, t0);
    }
    if (kind == "stepped-sine") {
      const table_in t(c, *tt, key, "a stepped-sine input",
                       {"kind", "frequency_Hz", "stages", "taper_cycles", "t_start_s"});
      const double f = t.number("frequency_Hz", "a frequency (number, Hz)");
      if (!(f > 0)) t.bad("frequency_Hz", "a frequency f > 0 Hz", num(f));
      const std::string what = "an array of stages {amplitude_m_s2, cycles}";
      const auto st = t.opt_tables("stages", what);
      if (!t.has("stages")) t.missing("stages", what);
      if (st.empty())
        t.bad("stages", "at least one stage {amplitude_m_s2, cycles}", "an empty array");
      std::vector<sine_stage> stages;
      for (std::size_t i = 0; i < st.size(); ++i) {
        const table_in s(c, *st[i], elem(t.key("stages"), i), "a stage",
                         {"amplitude_m_s2", "cycles"});
        sine_stage g;
        g.amplitude = amplitude(s, "amplitude_m_s2");
        g.cycles = s.number("cycles", "a number of cycles (number)");
        if (!(g.cycles > 0)) s.bad("cycles", "a number of cycles > 0", num(g.cycles));
        stages.push_back(g);
      }
      const double taper =
          t.opt_number("taper_cycles", "a taper length (number, cycles)").value_or(1.0);
      // > 0: the window needs a taper to bring v and d back to 0 (make_stepped_sine)
      if (!(taper > 0)) t.bad("taper_cycles", "a taper length > 0 cycles", num(taper));
      const double t_start = t.opt_number("t_start_s", "a start time (number, s)").value_or(0.0);
      if (!(t_start >= 0)) t.bad("t_start_s", "a start time >= 0 s", num(t_start));
      if (stepped) *stepped = stepped_sine_params{f, stages, t_start};
      return make_stepped_sine(f, std::move(stages), taper, t_start);
    }
    if (kind == "file") {
      const table_in t(c, *tt, key, "a file input",
                       {"kind", "path", "format", "scale", "units", "baseline_correction"});
      const std::string rel =
          t.string("path", "the accelerogram's path, relative to the scene file (string)");
      if (rel.empty()) t.bad("path", "a path to an accelerogram file", "\"\"");
      accelerogram_options o;
      const std::string fmt = t.opt_string("format", "a format (string)").value_or("auto");
      if (fmt == "auto")
        o.format = accelerogram_format::automatic;
      else if (fmt == "columns")
        o.format = accelerogram_format::columns;
      else if (fmt == "peer-at2")
        o.format = accelerogram_format::peer_at2;
      else
        t.bad("format", "\"auto\", \"columns\" or \"peer-at2\"",
              in_quotes(fmt) + suggestion(fmt, {"auto", "columns", "peer-at2"}));
      o.scale = t.opt_number("scale", "a scale factor (number)").value_or(1.0);
      if (o.scale == 0) t.bad("scale", "a non-zero scale factor", "0");
      if (auto u = t.opt_string("units", "the acceleration units of the columns (string)")) {
        const std::vector<std::string> units{"m/s2", "g", "gal", "cm/s2"};
        if (*u == "m/s2")
          o.units_to_si = 1;
        else if (*u == "g")
          o.units_to_si = standard_gravity;
        else if (*u == "gal" || *u == "cm/s2")
          o.units_to_si = 0.01;
        else
          t.bad("units", "\"m/s2\", \"g\", \"gal\" or \"cm/s2\"",
                in_quotes(*u) + suggestion(*u, units));
        if (o.format == accelerogram_format::peer_at2 && *u != "g")
          t.bad("units", "\"g\" or no units for a PEER AT2 file (its values are in g)",
                in_quotes(*u));
      }
      o.baseline_correction = t.opt_bool("baseline_correction", "true or false").value_or(true);
      const std::filesystem::path p = c.dir / std::filesystem::path(rel);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec))
        t.bad("path", "an existing accelerogram file (relative to the scene file)",
              in_quotes(rel) + " (looked for " + p.string() + ")");
      try {
        return read_accelerogram(p.string(), o);
      } catch (const std::exception& e) {
        t.bad("path", "a readable accelerogram", e.what());
      }
    }
  } catch (const scene_error&) {
    throw;
  } catch (const std::exception& e) {
    fail(c, tt, key, "a motion that can be made", e.what());
  }
  const toml::node* k = tt->get("kind");
  fail(c, k, join(key, "kind"), "the kind of motion (\"ricker\", \"stepped-sine\" or \"file\")",
       in_quotes(kind) + suggestion(kind, {"ricker", "stepped-sine", "file"}));
}

/// A container's table is the domain's bottom edge over its whole width, its
/// walls the vertical edges rising from both ends of it.
void check_container_domain(const table_in& geo, const polygon& p, const bbox& b) {
  const std::size_t n = p.vertices.size();
  auto find = [&](double x, double y) {
    for (std::size_t i = 0; i < n; ++i)
      if (p.vertices[i].x == x && p.vertices[i].y == y) return i;
    return n;
  };
  const std::size_t i = find(b.xmin, b.ymin), j = find(b.xmax, b.ymin);
  const std::string what =
      "a domain whose bottom edge spans its whole width (the shaking table, from (" +
      num(b.xmin) + ", " + num(b.ymin) + ") to (" + num(b.xmax) + ", " + num(b.ymin) +
      ")) with vertical edges rising from both its ends (the walls), as container.enabled = true "
      "needs";
  if (i == n || j == n)
    geo.bad("domain", what, "no vertex at the corner (" + num(i == n ? b.xmin : b.xmax) + ", " +
                                num(b.ymin) + ")");
  const std::size_t next_i = (i + 1) % n, prev_i = (i + n - 1) % n;
  std::size_t other_i, other_j;  // the neighbours of the bottom corners off the bottom edge
  if (next_i == j) {
    other_i = prev_i;
    other_j = (j + 1) % n;
  } else if (prev_i == j) {
    other_i = next_i;
    other_j = (j + n - 1) % n;
  } else {
    geo.bad("domain", what, "the corners joined by more than one edge (a bottom that is not flat)");
  }
  auto at = [&](std::size_t k) {
    std::string o(1, '(');
    o += num(p.vertices[k].x);
    o += ", ";
    o += num(p.vertices[k].y);
    return o + ')';
  };
  if (p.vertices[other_i].x != b.xmin)
    geo.bad("domain", what, "the edge " + at(i) + "-" + at(other_i) + " (not vertical)");
  if (p.vertices[other_j].x != b.xmax)
    geo.bad("domain", what, "the edge " + at(j) + "-" + at(other_j) + " (not vertical)");
}

/// Report stages of a stepped-sine table motion: one stage of non-zero
/// amplitude and the zero-amplitude (rest) stages after it; each ends at
/// t_start + (cycles up to its end) / f. Rests before the first shaking stage
/// belong to none.
void report_stages(const stepped_sine_params& p, collapse_spec& out) {
  double cycles = 0, amplitude = 0;
  bool open = false;
  auto close = [&] {
    if (!open) return;
    out.stage_end_s.push_back(p.t_start + cycles / p.frequency);
    out.stage_amplitude.push_back(amplitude);
  };
  for (const sine_stage& st : p.stages) {
    if (st.amplitude != 0) {
      close();
      open = true;
      amplitude = st.amplitude;
    }
    cycles += st.cycles;
  }
  close();
}

bool name_ok(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
  });
}

scene read_scene(const ctx& c, const toml::table& doc) {
  scene sc;
  const table_in root(c, doc, "", "the scene",
                      {"name", "lattice", "geometry", "materials", "layers", "regions", "rayleigh",
                       "base", "input", "receivers", "run", "output", "failure", "gravity",
                       "container", "collapse"});
  sc.name = root.string("name", "the scene's name (string)");
  if (!name_ok(sc.name))
    root.bad("name", "a name of letters, digits, '-', '_' and '.'", in_quotes(sc.name));
  lattice_spec& s = sc.lattice;

  // lattice
  const table_in lat(c, root.table("lattice", "a [lattice] table"), "lattice", "[lattice]",
                     {"D", "re_over_D", "precision", "offset_m", "order"});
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
    lat.bad("order", "\"rows\" or \"morton\"", in_quotes(order) + suggestion(order, {"rows", "morton"}));
  s.order = order == "rows" ? particle_order::rows : particle_order::morton;

  // materials (before the geometry, which names them)
  material_names mats;
  {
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
  }

  // geometry
  const table_in geo(c, root.table("geometry", "a [geometry] table"), "geometry", "[geometry]",
                     {"domain", "periodic_x", "default_material"});
  s.domain = read_polygon(geo, "domain");
  const bbox box = bounds(s.domain);
  const double re = s.re_over_D * s.D;
  if (!(s.D < std::min(box.xmax - box.xmin, box.ymax - box.ymin)))
    lat.bad("D",
            "a spacing smaller than the domain (" + num(box.xmax - box.xmin) + " m x " +
                num(box.ymax - box.ymin) + " m)",
            num(s.D));
  if (polygon_area(s.domain) / (s.D * s.D) > 1e9)
    lat.bad(
        "D", "a spacing giving at most 1e9 particles (domain area / D^2)",
        num(s.D) + " (" + approx(polygon_area(s.domain) / (s.D * s.D)) + " particles; is D in m?)");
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

  // layers and regions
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

  // Rayleigh damping
  bool damped = false;
  for (const auto& m : s.materials) damped = damped || m.damping > 0;
  if (const toml::table* rt = root.opt_table("rayleigh", "a [rayleigh] table")) {
    const table_in r(c, *rt, "rayleigh", "[rayleigh]", {"f1_Hz", "f2_Hz"});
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

  // failure
  if (const toml::table* ft = root.opt_table("failure", "a [failure] table")) {
    const table_in f(c, *ft, "failure", "[failure]", {"enabled", "skin_over_D"});
    sc.failure.enabled = f.opt_bool("enabled", "true or false").value_or(false);
    sc.failure.skin_over_D =
        f.opt_number("skin_over_D", "a Verlet skin in units of D (number)").value_or(0.3);
    if (!(sc.failure.skin_over_D > 0 && sc.failure.skin_over_D <= 2))
      f.bad("skin_over_D", "a Verlet skin 0 < skin/D <= 2", num(sc.failure.skin_over_D));
  }

  // gravity
  if (const toml::table* gt = root.opt_table("gravity", "a [gravity] table")) {
    const table_in g(c, *gt, "gravity", "[gravity]",
                     {"g_m_s2", "N", "static_max_s", "static_tolerance"});
    const std::string one = "gravity as one of g_m_s2 (m/s2) and N (multiples of 9.81 m/s2)";
    if (g.has("g_m_s2") && g.has("N")) g.bad("N", one, "both");
    if (g.has("g_m_s2")) {
      sc.gravity.g = g.number("g_m_s2", "a gravity (number, m/s2)");
      if (!(sc.gravity.g >= 0 && sc.gravity.g <= 1000 * standard_gravity)) {
        const std::string hint =
            sc.gravity.g < 0 ? " (gravity points down by definition: give its magnitude)" : "";
        g.bad("g_m_s2", "a gravity 0 <= g <= 9810 m/s2 (1000 g)", num(sc.gravity.g) + hint);
      }
    } else if (g.has("N")) {
      const double N = g.number("N", "a gravity in multiples of 9.81 m/s2 (number)");
      if (!(N >= 0 && N <= 1000)) g.bad("N", "a gravity 0 <= N <= 1000 (times 9.81 m/s2)", num(N));
      sc.gravity.g = N * standard_gravity;
    } else {
      g.missing("g_m_s2", one);
    }
    sc.gravity.static_max_s =
        g.opt_number("static_max_s", "a time limit of the static stage (number, s)").value_or(10.0);
    if (!(sc.gravity.static_max_s > 0))
      g.bad("static_max_s", "a time limit of the static stage > 0 s",
            num(sc.gravity.static_max_s));
    sc.gravity.static_tolerance =
        g.opt_number("static_tolerance",
                     "a kinetic energy tolerance of the static stage (number, a fraction)")
            .value_or(1e-6);
    if (!(sc.gravity.static_tolerance > 0 && sc.gravity.static_tolerance < 1))
      g.bad("static_tolerance",
            "a tolerance 0 < tol < 1 (kinetic energy as a fraction of the work done by gravity)",
            num(sc.gravity.static_tolerance));
  }

  // container on a shaking table
  std::optional<stepped_sine_params> table_stages;
  if (const toml::table* ct = root.opt_table("container", "a [container] table")) {
    const table_in ctn(c, *ct, "container", "[container]", {"enabled", "table_x"});
    sc.container.enabled = ctn.opt_bool("enabled", "true or false").value_or(false);
    // up to 10 times the scene's gravity (at N g, N x 100 m/s2), at least 100 m/s2
    motion_limits lim;
    lim.what = "a table motion";
    lim.max_amplitude = 100 * std::max(1.0, sc.gravity.g / standard_gravity);
    if (lim.max_amplitude > 100)
      lim.amplitude_what = "an amplitude |A| <= " + approx(lim.max_amplitude) +
                           " m/s2 (about 10 times gravity g = " + approx(sc.gravity.g) + " m/s2)";
    sc.container.table_x = read_motion(ctn, "table_x", lim, &table_stages);
    if (sc.container.enabled) {
      if (s.period_x > 0)
        geo.bad("periodic_x", "no periodic x with container.enabled = true (walls at both sides)",
                "true");
      check_container_domain(geo, s.domain, box);
      if (table_stages) report_stages(*table_stages, sc.collapse);
    }
  }

  // base (with a container: the table, bonded to the body: "fixed" or left out)
  std::string kind;
  const toml::table* bt = root.opt_table("base", "a [base] table");
  if (!bt && !sc.container.enabled) root.missing("base", "a [base] table");
  if (bt) {
    const table_in base(c, *bt, "base", "[base]", {"kind", "medium"});
    if (sc.container.enabled) {
      kind = base.opt_string("kind", "\"fixed\" or no kind with a container").value_or("fixed");
      if (kind != "fixed")
        base.bad("kind",
                 "\"fixed\" or no kind with container.enabled = true (the base is the shaking "
                 "table, bonded to the body)",
                 in_quotes(kind));
    } else {
      kind = base.string("kind", "\"free\", \"fixed\" or \"viscous\"");
    }
    if (kind == "free")
      sc.base = base_kind::free;
    else if (kind == "fixed")
      sc.base = base_kind::fixed;
    else if (kind == "viscous")
      sc.base = base_kind::viscous;
    else
      base.bad("kind", "\"free\", \"fixed\" or \"viscous\"",
               in_quotes(kind) + suggestion(kind, {"free", "fixed", "viscous"}));
    if (auto medium = base.opt_string("medium", "the material below the base (string)"))
      sc.base_medium = mats.lookup(base, "medium", *medium);
    else if (sc.base == base_kind::viscous)
      base.missing("medium",
                   "the material below a viscous base (its rho Vp and rho Vs make the dashpots)");
  } else {
    kind = "fixed";
    sc.base = base_kind::fixed;
  }

  // input motions
  if (const toml::table* it = root.opt_table("input", "an [input] table")) {
    const table_in in(c, *it, "input", "[input]", {"x", "y"});
    sc.input_x = read_motion(in, "x");
    sc.input_y = read_motion(in, "y");
    if (sc.container.enabled && (sc.input_x || sc.input_y))
      in.bad(sc.input_x ? "x" : "y",
             "no input motion with container.enabled = true (the table motion "
             "container.table_x drives the scene)",
             "a motion");
    if (sc.base != base_kind::viscous && (sc.input_x || sc.input_y))
      in.bad(sc.input_x ? "x" : "y",
             "no input motion unless base.kind = \"viscous\" (the 2E input of the viscous base)",
             "a motion with base.kind = " + in_quotes(kind));
  }

  // receivers
  {
    const auto rt = root.opt_tables("receivers", "an array of receiver tables ([[receivers]])");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < rt.size(); ++i) {
      const table_in r(c, *rt[i], elem("receivers", i), "a receiver", {"name", "x", "y"});
      receiver_spec rs;
      rs.name = r.string("name", "a receiver name (string)");
      if (rs.name.empty()) r.bad("name", "a non-empty receiver name", "\"\"");
      if (!seen.insert(rs.name).second)
        r.bad("name", "a receiver name not used before", in_quotes(rs.name));
      rs.x = r.number("x", "a coordinate (number, m)");
      rs.y = r.number("y", "a coordinate (number, m)");
      if (!s.domain.contains({rs.x, rs.y}))
        r.bad("x", "a receiver inside the domain or on its boundary",
              in_quotes(rs.name) + " at (" + num(rs.x) + ", " + num(rs.y) + ")");
      sc.receivers.push_back(std::move(rs));
    }
  }

  // collapse criterion
  if (const toml::table* ct = root.opt_table("collapse", "a [collapse] table")) {
    const table_in col(c, *ct, "collapse", "[collapse]", {"receiver", "threshold_m"});
    if (!sc.container.enabled)
      col.bad("receiver",
              "a [collapse] criterion only with container.enabled = true (its displacement is "
              "relative to the table)",
              "a [collapse] table without a container");
    std::vector<std::string> names;
    for (const auto& r : sc.receivers) names.push_back(r.name);
    const std::string what = "the name of a receiver (" + list_quoted(names) + ")";
    const std::string rn = col.string("receiver", what);
    if (std::find(names.begin(), names.end(), rn) == names.end())
      col.bad("receiver", names.empty() ? "the name of a receiver ([[receivers]] has none)" : what,
              in_quotes(rn) + suggestion(rn, names));
    sc.collapse.receiver = rn;
    sc.collapse.threshold_m =
        col.opt_number("threshold_m", "a permanent displacement (number, m)").value_or(1.0);
    if (!(sc.collapse.threshold_m > 0))
      col.bad("threshold_m", "a collapse threshold > 0 m", num(sc.collapse.threshold_m));
  }

  // run and output
  const table_in run(c, root.table("run", "a [run] table"), "run", "[run]",
                     {"duration_s", "dt_factor"});
  sc.duration = run.number("duration_s", "a simulated time (number, s)");
  if (!(sc.duration > 0)) run.bad("duration_s", "a simulated time > 0 s", num(sc.duration));
  sc.dt_factor =
      run.opt_number("dt_factor", "a fraction of the stable time step (number)").value_or(0.9);
  if (!(sc.dt_factor > 0 && sc.dt_factor <= 1))
    run.bad("dt_factor", "a fraction of the stable time step 0 < dt_factor <= 1",
            num(sc.dt_factor));
  const table_in out(c, root.table("output", "an [output] table"), "output", "[output]",
                     {"sample_dt_s", "snapshot_dt_s"});
  sc.sample_dt = out.number("sample_dt_s", "a receiver sampling interval (number, s)");
  if (!(sc.sample_dt > 0 && sc.sample_dt <= sc.duration))
    out.bad("sample_dt_s",
            "a sampling interval 0 < dt <= run.duration_s = " + num(sc.duration) + " s",
            num(sc.sample_dt));
  sc.snapshot_dt = out.opt_number("snapshot_dt_s", "a snapshot interval (number, s)").value_or(0.0);
  if (!(sc.snapshot_dt >= 0 && sc.snapshot_dt <= sc.duration))
    out.bad("snapshot_dt_s",
            "a snapshot interval 0 <= dt <= run.duration_s = " + num(sc.duration) + " s (0: none)",
            num(sc.snapshot_dt));
  return sc;
}

// --- overrides

struct segment {
  std::string text;
  bool bracketed = false;  ///< [n]
  bool quoted_key = false;
};

[[noreturn]] void bad_override(const ctx& c, const std::string& text, std::string_view expected,
                               std::string_view got) {
  throw scene_error(c.source + ": --set " + text + ": expected " + std::string(expected) +
                    ", got " + std::string(got));
}

/// Splits "a.b[2].\"c d\"=value" into segments and the value text.
std::pair<std::vector<segment>, std::string> split_override(const ctx& c, const std::string& text) {
  const std::string form =
      "key=value with a dotted key (lattice.D=4, materials.rock.damping_percent=5)";
  std::vector<segment> segs;
  std::size_t i = 0;
  auto skip_ws = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  };
  bool need_key = true;
  for (;;) {
    skip_ws();
    if (i >= text.size()) bad_override(c, text, form, "no '='");
    const char ch = text[i];
    if (need_key) {
      segment s;
      if (ch == '"') {
        s.quoted_key = true;
        for (++i; i < text.size() && text[i] != '"'; ++i) {
          if (text[i] == '\\' && i + 1 < text.size()) ++i;
          s.text += text[i];
        }
        if (i >= text.size()) bad_override(c, text, form, "an unterminated quoted key");
        ++i;
      } else {
        while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) ||
                                   text[i] == '_' || text[i] == '-'))
          s.text += text[i++];
        if (s.text.empty())
          bad_override(c, text, form, "an empty key at column " + std::to_string(i + 1));
      }
      segs.push_back(std::move(s));
      need_key = false;
    } else if (ch == '.') {
      ++i;
      need_key = true;
    } else if (ch == '[') {
      segment s;
      s.bracketed = true;
      for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i)
        s.text += text[i];
      if (s.text.empty() || i >= text.size() || text[i] != ']')
        bad_override(c, text, form + " ([n]: an index)", "a malformed index");
      ++i;
      segs.push_back(std::move(s));
    } else if (ch == '=') {
      ++i;
      break;
    } else {
      bad_override(c, text, form, std::string("'") + ch + "' at column " + std::to_string(i + 1));
    }
  }
  if (need_key) bad_override(c, text, form, "a key ending in '.'");
  std::string value = text.substr(i);
  while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.pop_back();
  const auto b = value.find_first_not_of(" \t");
  value = b == std::string::npos ? "" : value.substr(b);
  return {std::move(segs), std::move(value)};
}

/// Writes one override into the document and records its normalised key.
void apply_override(ctx& c, toml::table& doc, const std::string& text) {
  auto [segs, value_text] = split_override(c, text);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text, "--set " + text);
  } catch (const toml::parse_error& e) {
    bad_override(
        c, text,
        "a TOML value after '=' (a number, true/false, an array, or a string in double quotes: "
        "base.kind=\"fixed\")",
        in_quotes(value_text) + " (" + std::string(e.description()) + ")");
  }
  toml::node* value = parsed.get("v");

  toml::node* cur = &doc;
  std::string key;  // normalised path of cur
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const segment& s = segs[k];
    const bool last = k + 1 == segs.size();
    if (toml::table* t = cur->as_table(); t && !s.bracketed) {
      const std::string next = join(key, s.text);
      if (last) {
        t->insert_or_assign(s.text, std::move(*value));
        key = next;
        break;
      }
      toml::node* child = t->get(s.text);
      if (!child) child = &t->insert_or_assign(s.text, toml::table{}).first->second;
      cur = child;
      key = next;
    } else if (toml::array* a = cur->as_array()) {
      // an element by index, or the element table whose name is the segment
      std::size_t idx = a->size();
      const bool digits = !s.quoted_key && std::all_of(s.text.begin(), s.text.end(), [](char ch) {
        return std::isdigit(static_cast<unsigned char>(ch));
      });
      if (digits) {
        idx = s.text.size() < 10 ? std::stoul(s.text) : a->size();
      } else {
        for (std::size_t e = 0; e < a->size(); ++e)
          if (auto* et = a->get(e)->as_table())
            if (auto* nm = et->get("name");
                nm && nm->is_string() && nm->as_string()->get() == s.text)
              idx = e;
      }
      if (idx >= a->size()) {
        std::vector<std::string> names;
        for (std::size_t e = 0; e < a->size(); ++e)
          if (auto* et = a->get(e)->as_table())
            if (auto* nm = et->get("name"); nm && nm->is_string())
              names.push_back(nm->as_string()->get());
        std::string exp = "an index 0.." + std::to_string(a->size()) + " (exclusive) into " + key;
        if (!names.empty())
          exp += " or the name of one of its elements (" + list_quoted(names) + ")";
        bad_override(c, text, exp, in_quotes(s.text) + (digits ? "" : suggestion(s.text, names)));
      }
      key = elem(key, idx);
      if (last) {
        a->replace(a->cbegin() + std::ptrdiff_t(idx), std::move(*value));
        break;
      }
      cur = a->get(idx);
    } else {
      bad_override(c, text,
                   (key.empty() ? std::string("the scene") : key) + " to be a table or an array",
                   describe_typed(*cur));
    }
  }
  c.overrides.push_back({key, text});
}

scene parse_impl(const std::string& text, ctx c, std::span<const std::string> overrides) {
  toml::table doc;
  try {
    doc = toml::parse(text, c.source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw scene_error(c.source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": expected valid TOML, got a parse error: " + std::string(e.description()));
  }
  for (const std::string& o : overrides) apply_override(c, doc, o);
  scene sc = read_scene(c, doc);
  sc.text = text;
  sc.overrides.assign(overrides.begin(), overrides.end());
  return sc;
}

}  // namespace

scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw scene_error(file.string() +
                      ": expected a readable scene file, got a file that cannot be opened");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
    throw scene_error(file.string() + ": expected a readable scene file, got a read error");
  ctx c;
  c.source = file.string();
  c.dir = file.parent_path();
  scene sc = parse_impl(ss.str(), std::move(c), overrides);
  sc.path = file;
  return sc;
}

scene parse_scene(const std::string& text, const std::string& source,
                  std::span<const std::string> overrides) {
  ctx c;
  c.source = source;
  return parse_impl(text, std::move(c), overrides);
}

}  // namespace mpsquake
