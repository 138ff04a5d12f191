// sim/campaign/campaign_file.cpp: reading and validating campaign files
// (docs/campaigns.md) and expanding their designs into samples.
//
// The file is read through the scene reader's TOML plumbing (table_in:
// unknown keys refused with a hint, types checked, messages
// "<file>:<line>:<col>: <key>: expected <what>, got <value>"). Every
// sample's scene is then read like `mpsquake run --set` would read it, so a
// design that leaves a bound of the scene is refused before anything runs,
// naming the sample and its overrides.
#include <openssl/evp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../scene/toml_reader.hpp"
#include "campaign_reader.hpp"
#include "../state_archive.hpp"
#include "mpsquake/sim/campaign.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "mpsquake/sim/scene.hpp"

#ifndef MPSQUAKE_VERSION
#define MPSQUAKE_VERSION "unknown"
#endif

namespace mpsquake {

using namespace scene_io;

namespace {

std::string read_text(const std::filesystem::path& file, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw scene_error(file.string() + ": is a directory, expected " + what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw scene_error(file.string() + ": expected " + what + ", got no readable file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A TOML value as override text: numbers in their shortest round-trip form,
// strings quoted, arrays and inline tables written out.
std::string value_text(const toml::node& n) {
  if (auto v = n.as_integer()) return std::to_string(v->get());
  if (auto v = n.as_floating_point()) {
    std::string s = num(v->get());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a float
    return s;
  }
  if (auto v = n.as_boolean()) return v->get() ? "true" : "false";
  if (auto v = n.as_string()) return in_quotes(v->get());
  if (auto a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + value_text(*a->get(i));
    return s + "]";
  }
  if (auto t = n.as_table()) {
    std::string s = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      s += (first ? "" : ", ") + in_quotes(k.str()) + " = " + value_text(v);
      first = false;
    }
    return s + "}";
  }
  return describe(n);
}

std::string number_text(double v) {
  std::string s = num(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// a CSV cell as a TOML value: as written when it is one, else a string
std::string cell_value(std::string cell) {
  while (!cell.empty() && std::isspace(static_cast<unsigned char>(cell.back()))) cell.pop_back();
  std::size_t b = 0;
  while (b < cell.size() && std::isspace(static_cast<unsigned char>(cell[b]))) ++b;
  cell = cell.substr(b);
  try {
    const toml::table t = toml::parse("v = " + cell);
    if (const toml::node* v = t.get("v")) return value_text(*v);
  } catch (const toml::parse_error&) {
  }
  return in_quotes(cell);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.emplace_back();
    else if (ch != '\r') out.back() += ch;
  }
  return out;
}

struct reader {
  ctx c;
  campaign_spec& spec;

  void campaign_table(const table_in& root) {
    const table_in t(c, root.table("campaign", "the [campaign] table"), "campaign", "[campaign]",
                     {"scene", "set", "design", "samples", "seed", "rows", "csv", "time_series",
                      "early_stop", "checkpoint_s"});
    const std::string sc = t.string("scene", "the base scene file (a path relative to this file)");
    spec.scene_file = c.dir / sc;
    if (const toml::array* a = t.opt_array("set", "an array of \"key=value\" strings")) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto* s = a->get(i)->as_string();
        if (!s || s->get().find('=') == std::string::npos)
          fail(c, a->get(i), elem(t.key("set"), i), "a \"key=value\" string (as --set takes)", describe(*a->get(i)));
        spec.scene_overrides.push_back(s->get());
      }
    }
    spec.design = t.opt_string("design", "the design").value_or("grid");
    const std::vector<std::string> designs{"list", "csv", "grid", "lhs", "sobol"};
    if (std::find(designs.begin(), designs.end(), spec.design) == designs.end())
      t.bad("design", "one of " + list_quoted(designs), in_quotes(spec.design) + suggestion(spec.design, designs));
    const bool sampled = spec.design == "lhs" || spec.design == "sobol";
    if (t.has("samples") && !sampled) t.bad("samples", "no samples key (only lhs and sobol designs take it)", "samples");
    if (sampled) {
      const double n = t.number("samples", "the number of samples (an integer >= 1)");
      if (n < 1 || n != std::floor(n) || n > 1e7) t.bad("samples", "an integer in [1, 1e7]", num(n));
      spec.samples = std::size_t(n);
    }
    if (const auto s = t.opt_number("seed", "a seed (an integer >= 0)")) {
      if (*s < 0 || *s != std::floor(*s) || *s > 9e15) t.bad("seed", "an integer in [0, 9e15]", num(*s));
      spec.seed = std::uint64_t(*s);
    }
    spec.time_series = t.opt_bool("time_series", "true or false").value_or(false);
    spec.early_stop = t.opt_bool("early_stop", "true or false").value_or(true);
    if (const auto s = t.opt_number("checkpoint_s", "wall seconds between checkpoints (>= 0; 0: none)")) {
      if (*s < 0) t.bad("checkpoint_s", "wall seconds >= 0 (0: no checkpoints)", num(*s));
      spec.checkpoint_s = *s;
    }
    if (t.has("rows") && spec.design != "list") t.bad("rows", "no rows key (only the list design takes it)", "rows");
    if (t.has("csv") && spec.design != "csv") t.bad("csv", "no csv key (only the csv design takes it)", "csv");
    if (spec.design == "list") list_rows(t);
    if (spec.design == "csv") spec.csv = c.dir / t.string("csv", "the design table (a CSV file relative to this file)");
  }

  void list_rows(const table_in& t) {
    const toml::array* a = t.opt_array("rows", "an array of rows, each an array of the parameters' values");
    if (!a || a->empty()) t.missing("rows", "an array of rows, each an array of the parameters' values");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::array* r = a->get(i)->as_array();
      if (!r) fail(c, a->get(i), elem(t.key("rows"), i), "a row: an array of the parameters' values", describe(*a->get(i)));
      std::vector<std::string> row;
      for (std::size_t j = 0; j < r->size(); ++j) row.push_back(value_text(*r->get(j)));
      spec.rows.push_back(std::move(row));
    }
  }

  void parameters(const table_in& root) {
    const auto ps = root.opt_tables("parameters", "[[parameters]] tables");
    std::set<std::string> names;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const table_in t(c, *ps[i], elem("parameters", i), "a [[parameters]] table",
                       {"key", "name", "min", "max", "log", "values", "count"});
      campaign_parameter p;
      p.key = t.string("key", "a scene key, as --set takes it (\"materials.soil.cohesion_kPa\")");
      if (p.key.empty() || p.key.find('=') != std::string::npos) t.bad("key", "a scene key without '='", in_quotes(p.key));
      p.name = t.opt_string("name", "the parameter's column name").value_or(p.key);
      if (!names.insert(p.name).second) t.bad("name", "a name no other parameter has", in_quotes(p.name));
      p.log = t.opt_bool("log", "true or false").value_or(false);
      const bool bounded = spec.design == "lhs" || spec.design == "sobol";
      if (const toml::array* v = t.opt_array("values", "an array of values")) {
        if (spec.design != "grid") t.bad("values", "no values (only the grid design takes them)", "values");
        if (v->empty()) t.bad("values", "at least one value", "[]");
        for (std::size_t j = 0; j < v->size(); ++j) p.values.push_back(value_text(*v->get(j)));
      }
      if (const auto n = t.opt_number("count", "the grid's number of values (an integer >= 1)")) {
        if (spec.design != "grid" || !p.values.empty()) t.bad("count", "no count (only a grid without values takes it)", num(*n));
        if (*n < 1 || *n != std::floor(*n) || *n > 1e6) t.bad("count", "an integer in [1, 1e6]", num(*n));
        p.count = std::size_t(*n);
      }
      const bool need_bounds = bounded || (spec.design == "grid" && p.values.empty());
      if (need_bounds) {
        if (spec.design == "grid" && p.count == 0) t.missing("values", "the grid's values, or min, max and count");
        p.min = t.number("min", "the lower bound");
        p.max = t.number("max", "the upper bound (> min)");
        if (!(p.max > p.min) && !(spec.design == "grid" && p.count == 1 && p.max == p.min))
          t.bad("max", "a bound above min = " + num(p.min), num(p.max));
        if (p.log && p.min <= 0) t.bad("min", "a bound > 0 (log = true)", num(p.min));
      } else if (t.has("min") || t.has("max")) {
        t.bad(t.has("min") ? "min" : "max", "no bounds (the " + spec.design + " design gives the values)", "a bound");
      }
      spec.parameters.push_back(std::move(p));
    }
    if (spec.parameters.empty() && spec.design != "grid")
      root.missing("parameters", "at least one [[parameters]] table (the " + spec.design + " design varies them)");
  }

  void motions(const table_in& root) {
    const toml::table* mt = root.opt_table("motions", "the [motions] table");
    if (!mt) return;
    const table_in t(c, *mt, "motions", "[motions]", {"key", "folder", "extensions", "set"});
    spec.motion_key = t.string("key", "the scene key of the motion (\"input.x\" or \"container.table_x\")");
    const std::string folder = t.string("folder", "a folder of accelerograms (relative to this file)");
    spec.motion_folder = c.dir / folder;
    std::vector<std::string> ext;
    if (const toml::array* a = t.opt_array("extensions", "an array of file extensions (\".AT2\")"))
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto* s = a->get(i)->as_string();
        if (!s) fail(c, a->get(i), elem(t.key("extensions"), i), "an extension (a string)", describe(*a->get(i)));
        ext.push_back(s->get());
      }
    std::error_code ec;
    if (!std::filesystem::is_directory(spec.motion_folder, ec))
      t.bad("folder", "a folder of accelerograms", in_quotes(folder) + " (" + spec.motion_folder.string() + " is not a folder)");
    for (const auto& e : std::filesystem::directory_iterator(spec.motion_folder, ec)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || name.empty() || name[0] == '.') continue;
      if (!ext.empty() && std::find(ext.begin(), ext.end(), e.path().extension().string()) == ext.end()) continue;
      spec.motion_files.push_back(name);
    }
    std::sort(spec.motion_files.begin(), spec.motion_files.end());
    if (spec.motion_files.empty())
      t.bad("folder", "a folder holding accelerograms" + (ext.empty() ? std::string() : " with the extensions " + list_quoted(ext)),
            in_quotes(folder) + " (no such file in it)");
    if (const toml::table* s = t.opt_table("set", "an inline table of the motion's keys ({format = \"auto\", units = \"g\"})"))
      for (auto&& [k, v] : *s) {
        if (k.str() == "kind" || k.str() == "path")
          fail(c, &v, t.key("set." + std::string(k.str())), "a key other than kind and path (the campaign sets them)", in_quotes(k.str()));
        spec.motion_extra += ", " + std::string(k.str()) + " = " + value_text(v);
      }
  }

  void metrics(const table_in& root) {
    const auto ms = root.opt_tables("metrics", "[[metrics]] tables");
    if (ms.empty()) root.missing("metrics", "at least one [[metrics]] table (what each sample records)");
    std::set<std::string> names;
    for (const auto& p : spec.parameters) names.insert(p.name);
    for (std::size_t i = 0; i < ms.size(); ++i) spec.metrics.push_back(one_metric(*ms[i], elem("metrics", i), names));
  }

  campaign_metric one_metric(const toml::table& tt, const std::string& path, std::set<std::string>& names) {
    const std::map<std::string, campaign_metric::kind> kinds{
        {"peak_displacement", campaign_metric::kind::peak_displacement},
        {"residual_displacement", campaign_metric::kind::residual_displacement},
        {"peak_velocity", campaign_metric::kind::peak_velocity},
        {"peak_acceleration", campaign_metric::kind::peak_acceleration},
        {"collapse_stage", campaign_metric::kind::collapse_stage},
        {"collapse_time", campaign_metric::kind::collapse_time},
        {"broken_bonds", campaign_metric::kind::broken_bonds},
        {"nrmse", campaign_metric::kind::nrmse},
        {"biaxial_peak", campaign_metric::kind::biaxial_peak}};
    std::vector<std::string> kind_names;
    for (auto& [k, v] : kinds) kind_names.push_back(k);
    {
      const table_in t(c, tt, path, "a metric table",
                       {"name", "kind", "receiver", "component", "quantity", "reference", "column"});
      campaign_metric m;
      m.name = t.string("name", "the metric's column name");
      static const std::set<std::string> reserved{"hash", "idx", "status", "message", "motion", "overrides", "wall_s",
                                                  "particle_steps", "steps", "t_end", "early_stop", "resumed",
                                                  "series", "host", "updated"};
      if (m.name.empty() || reserved.count(m.name) || !names.insert(m.name).second)
        t.bad("name", "a name no parameter, other metric or store column (hash, status, ...) has", in_quotes(m.name));
      const std::string k = t.string("kind", "the metric's kind");
      const auto it = kinds.find(k);
      if (it == kinds.end()) t.bad("kind", "one of " + list_quoted(kind_names), in_quotes(k) + suggestion(k, kind_names));
      m.what = it->second;
      using K = campaign_metric::kind;
      const bool at_receiver = m.what != K::collapse_stage && m.what != K::collapse_time && m.what != K::broken_bonds &&
                               m.what != K::biaxial_peak;
      if (at_receiver) {
        m.receiver = t.string("receiver", "the receiver's name");
        const std::string comp = t.opt_string("component", "x, y or norm").value_or("norm");
        if (comp == "x") m.component = 0;
        else if (comp == "y") m.component = 1;
        else if (comp == "norm") m.component = 2;
        else t.bad("component", "\"x\", \"y\" or \"norm\"", in_quotes(comp));
      } else {
        for (const char* key : {"receiver", "component"})
          if (t.has(key)) t.bad(key, std::string("no ") + key + " (a " + k + " metric is of the whole body)", key);
      }
      if (m.what == K::nrmse) {
        m.quantity = t.opt_string("quantity", "acceleration, velocity or displacement").value_or("acceleration");
        if (m.quantity != "acceleration" && m.quantity != "velocity" && m.quantity != "displacement")
          t.bad("quantity", "\"acceleration\", \"velocity\" or \"displacement\"", in_quotes(m.quantity));
        if (m.component == 2) t.bad("component", "\"x\" or \"y\" (an NRMSE compares one component)", "\"norm\"");
        m.reference = c.dir / t.string("reference", "a reference CSV (t in the first column; relative to this file)");
        m.column = t.string("column", "the reference CSV's column (its header up to \" [\")");
        read_reference(t, m);
      } else {
        for (const char* key : {"quantity", "reference", "column"})
          if (t.has(key)) t.bad(key, std::string("no ") + key + " (only an nrmse metric takes it)", key);
      }
      return m;
    }
  }

  void read_reference(const table_in& t, campaign_metric& m) {
    std::istringstream in(read_text(m.reference, "a reference CSV"));
    std::string line;
    std::getline(in, line);
    const auto head = split_csv(line);
    std::size_t col = head.size();
    for (std::size_t j = 0; j < head.size(); ++j) {
      std::string h = head[j];
      if (auto p = h.find(" ["); p != std::string::npos) h = h.substr(0, p);
      while (!h.empty() && h.front() == ' ') h.erase(h.begin());
      if (h == m.column) col = j;
    }
    if (col == head.size() || col == 0)
      t.bad("column", "a column of " + m.reference.string() + " other than the first (t)", in_quotes(m.column));
    std::size_t ln = 1;
    while (std::getline(in, line)) {
      ++ln;
      if (line.empty() || line[0] == '#') continue;
      const auto cells = split_csv(line);
      double tv = NAN, v = NAN;
      const auto parse = [](const std::string& s, double& x) {
        const char* b = s.data();
        while (*b == ' ') ++b;
        return std::from_chars(b, s.data() + s.size(), x).ec == std::errc{};
      };
      if (cells.size() <= col || !parse(cells[0], tv) || !parse(cells[col], v) || !std::isfinite(tv) || !std::isfinite(v))
        throw scene_error(m.reference.string() + ":" + std::to_string(ln) + ": expected numbers in the columns t and " +
                          m.column + ", got \"" + line.substr(0, 60) + "\"");
      if (!m.ref_t.empty() && tv <= m.ref_t.back())
        throw scene_error(m.reference.string() + ":" + std::to_string(ln) + ": expected increasing times, got " + num(tv));
      m.ref_t.push_back(tv);
      m.ref_v.push_back(v);
    }
    if (m.ref_t.size() < 2) t.bad("reference", "a reference CSV with at least two rows", m.reference.string());
  }

  void csv_rows() {
    std::istringstream in(read_text(spec.csv, "a design table (CSV)"));
    std::string line;
    if (!std::getline(in, line)) throw scene_error(spec.csv.string() + ": expected a header line, got an empty file");
    const auto head = split_csv(line);
    std::vector<std::size_t> col(spec.parameters.size(), head.size());
    for (std::size_t j = 0; j < head.size(); ++j) {
      std::string h = head[j];
      while (!h.empty() && std::isspace(static_cast<unsigned char>(h.back()))) h.pop_back();
      while (!h.empty() && std::isspace(static_cast<unsigned char>(h.front()))) h.erase(h.begin());
      std::size_t k = 0;
      while (k < spec.parameters.size() && spec.parameters[k].name != h && spec.parameters[k].key != h) ++k;
      if (k == spec.parameters.size())
        throw scene_error(spec.csv.string() + ":1: column " + std::to_string(j + 1) +
                          ": expected a parameter's name or key, got \"" + h + "\"");
      col[k] = j;
    }
    for (std::size_t k = 0; k < col.size(); ++k)
      if (col[k] == head.size())
        throw scene_error(spec.csv.string() + ":1: expected a column for the parameter \"" + spec.parameters[k].name +
                          "\", got none");
    std::size_t ln = 1;
    while (std::getline(in, line)) {
      ++ln;
      if (line.find_first_not_of(" \r\t") == std::string::npos || line[0] == '#') continue;
      const auto cells = split_csv(line);
      if (cells.size() != head.size())
        throw scene_error(spec.csv.string() + ":" + std::to_string(ln) + ": expected " + std::to_string(head.size()) +
                          " cells, got " + std::to_string(cells.size()));
      std::vector<std::string> row;
      for (std::size_t k = 0; k < col.size(); ++k) row.push_back(cell_value(cells[col[k]]));
      spec.rows.push_back(std::move(row));
    }
    if (spec.rows.empty()) throw scene_error(spec.csv.string() + ": expected at least one row, got none");
  }
};

double from_unit(const campaign_parameter& p, double u) {
  return p.log ? std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min))) : p.min + u * (p.max - p.min);
}

// the design's points: one row of parameter values (TOML text) per point
std::vector<std::vector<std::string>> design_points(const campaign_spec& spec) {
  const std::size_t d = spec.parameters.size();
  std::vector<std::vector<std::string>> pts;
  if (spec.design == "list" || spec.design == "csv") {
    for (std::size_t i = 0; i < spec.rows.size(); ++i) {
      if (spec.rows[i].size() != d)
        throw scene_error(spec.file.string() + ": campaign.rows[" + std::to_string(i) + "]: expected " +
                          std::to_string(d) + " values (one per parameter), got " + std::to_string(spec.rows[i].size()));
      pts.push_back(spec.rows[i]);
    }
  } else if (spec.design == "grid") {
    std::vector<std::vector<std::string>> axes;
    for (const auto& p : spec.parameters) {
      if (!p.values.empty()) {
        axes.push_back(p.values);
        continue;
      }
      std::vector<std::string> a;
      for (std::size_t k = 0; k < p.count; ++k)
        a.push_back(number_text(from_unit(p, p.count == 1 ? 0.0 : double(k) / double(p.count - 1))));
      axes.push_back(a);
    }
    std::size_t total = 1;
    for (const auto& a : axes) {
      total *= a.size();
      if (total > 10'000'000) throw scene_error(spec.file.string() + ": parameters: expected a grid of at most 1e7 points, got more");
    }
    for (std::size_t i = 0; i < total; ++i) {
      std::vector<std::string> row(d);
      std::size_t r = i;
      for (std::size_t k = d; k-- > 0;) {  // the first parameter varies slowest
        row[k] = axes[k][r % axes[k].size()];
        r /= axes[k].size();
      }
      pts.push_back(std::move(row));
    }
  } else {
    const std::vector<double> u = spec.design == "lhs" ? latin_hypercube(spec.samples, d, spec.seed)
                                                       : sobol_points(spec.samples, d, spec.seed);
    for (std::size_t i = 0; i < spec.samples; ++i) {
      std::vector<std::string> row;
      for (std::size_t k = 0; k < d; ++k) row.push_back(number_text(from_unit(spec.parameters[k], u[i * d + k])));
      pts.push_back(std::move(row));
    }
  }
  return pts;
}

std::string hex(const unsigned char* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

std::string sha256_hex(const std::string& bytes, std::size_t digits) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (!EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr))
    throw std::runtime_error("scene_content_hash: SHA-256 failed (OpenSSL)");
  return hex(md, len).substr(0, digits);
}

}  // namespace

toml::table detail::read_toml_file(const std::filesystem::path& file, const char* what, std::string& text) {
  text = read_text(file, what);
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw scene_error(file.string() + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": expected valid TOML, got a parse error: " + std::string(e.description()));
  }
}

campaign_metric detail::read_metric_table(const ctx& c, const toml::table& t, const std::string& path,
                                          std::set<std::string>& names) {
  campaign_spec dummy;
  reader r{c, dummy};
  return r.one_metric(t, path, names);
}

bool campaign_metric::decided_at_collapse() const noexcept {
  return what == kind::collapse_stage || what == kind::collapse_time;
}

std::string campaign_spec::record_signature() const {
  std::string s = "metrics:";
  for (const auto& m : metrics) {
    s += m.name + "|" + std::to_string(int(m.what)) + "|" + m.receiver + "|" + std::to_string(m.component) + "|" +
         m.quantity + "|" + m.column + "|";
    if (!m.ref_t.empty()) {
      std::string b(reinterpret_cast<const char*>(m.ref_t.data()), m.ref_t.size() * sizeof(double));
      b.append(reinterpret_cast<const char*>(m.ref_v.data()), m.ref_v.size() * sizeof(double));
      s += sha256_hex(b, 16);
    }
    s += ";";
  }
  s += " time_series:" + std::string(time_series ? "yes" : "no");
  return s;
}

std::string scene_content_hash(const scene& sc) {
  scene copy = sc;  // the file's name, text and overrides do not decide the results
  copy.path.clear();
  copy.text.clear();
  copy.overrides.clear();
  copy.name.clear();
  detail::state_archive a;
  detail::io_scene(a, copy);
  // a biaxial test's fields (not in a saved state: such scenes are not saved),
  // only when it is one, so that the other scenes keep their hashes
  if (copy.biaxial.enabled) {
    biaxial_spec& b = copy.biaxial;
    for (double* x : {&b.width, &b.confining, &b.strain_rate, &b.axial_strain_end, &b.confine_s, &b.ramp_s, &b.peak_drop})
      a.pod(*x);
  }
  return sha256_hex(std::string("mpsquake " MPSQUAKE_VERSION "\n") + a.bytes(), 32);
}

campaign_sample resolve_sample(const campaign_spec& spec, std::size_t index, std::vector<std::string> overrides,
                               std::vector<std::string> values, const std::string& what) {
  campaign_sample s;
  s.index = index;
  s.overrides = std::move(overrides);
  s.values = std::move(values);
  scene sc;
  try {
    sc = load_scene(spec.scene_file, s.overrides);
  } catch (const scene_error& e) {
    throw scene_error(spec.file.string() + ": sample " + std::to_string(index) + " (" + what + "): " + e.what());
  }
  s.hash = scene_content_hash(sc);
  const run_estimate est = estimate_run(sc);
  s.particles = std::size_t(est.particles);
  s.particle_steps = est.particle_steps;
  s.memory_bytes = est.memory_bytes;
  return s;
}

campaign_spec load_campaign(const std::filesystem::path& file, const std::vector<std::string>& cli_sets) {
  campaign_spec spec;
  spec.file = file;
  const toml::table doc = detail::read_toml_file(file, "a campaign file (.toml)", spec.text);
  reader r{ctx{}, spec};
  r.c.source = file.string();
  r.c.dir = file.parent_path();
  const table_in root(r.c, doc, "", "the campaign file", {"campaign", "parameters", "motions", "metrics"});
  r.campaign_table(root);
  r.parameters(root);
  r.motions(root);
  r.metrics(root);
  if (spec.design == "csv") r.csv_rows();
  for (const std::string& s : cli_sets) spec.scene_overrides.push_back(s);

  // the base scene, checked once, and its receivers and stages against the metrics
  scene base;
  try {
    base = load_scene(spec.scene_file, spec.scene_overrides);
  } catch (const scene_error& e) {
    throw scene_error(r.c.source + ": campaign.scene" + (spec.scene_overrides.empty() ? "" : " (with campaign.set and --set)") +
                      ": " + e.what());
  }
  for (std::size_t i = 0; i < spec.metrics.size(); ++i) {
    const campaign_metric& m = spec.metrics[i];
    const std::string key = r.c.source + ": " + elem("metrics", i);
    if (!m.receiver.empty() &&
        std::none_of(base.receivers.begin(), base.receivers.end(), [&](const receiver_spec& q) { return q.name == m.receiver; })) {
      std::vector<std::string> have;
      for (const auto& q : base.receivers) have.push_back(q.name);
      throw scene_error(key + ".receiver: expected a receiver of " + spec.scene_file.string() + " (" + list_quoted(have) +
                        "), got " + in_quotes(m.receiver));
    }
    if (m.decided_at_collapse() && (base.collapse.receiver.empty() || base.collapse.stage_end_s.empty()))
      throw scene_error(key + ".kind: expected a metric the scene can give, got a collapse metric, but " +
                        spec.scene_file.string() + " has no collapse criterion over table stages ([collapse] and a "
                        "stepped-sine container.table_x)");
    if (m.what == campaign_metric::kind::biaxial_peak && !base.biaxial.enabled)
      throw scene_error(key + ".kind: expected a metric the scene can give, got biaxial_peak, but " +
                        spec.scene_file.string() + " has no [biaxial] section");
    if (m.what == campaign_metric::kind::broken_bonds && !base.failure.enabled)
      throw scene_error(key + ".kind: expected a metric the scene can give, got broken_bonds, but " +
                        spec.scene_file.string() + " has failure.enabled = false");
  }

  const auto pts = design_points(spec);
  const std::size_t motions = std::max<std::size_t>(1, spec.motion_files.size());
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t k = 0; k < motions; ++k) {
      campaign_sample s;
      s.index = i * motions + k;
      s.values = pts[i];
      s.overrides = spec.scene_overrides;
      std::string own;
      for (std::size_t j = 0; j < pts[i].size(); ++j) {
        s.overrides.push_back(spec.parameters[j].key + "=" + pts[i][j]);
        own += (j ? " " : "") + s.overrides.back();
      }
      if (!spec.motion_files.empty()) {
        s.motion = spec.motion_files[k];
        const std::string path = std::filesystem::absolute(spec.motion_folder / s.motion).string();
        s.overrides.push_back(spec.motion_key + "={kind = \"file\", path = " + in_quotes(path) + spec.motion_extra + "}");
        own += (own.empty() ? "" : " ") + ("motion " + s.motion);
      }
      s = resolve_sample(spec, s.index, std::move(s.overrides), std::move(s.values), own);
      s.motion = spec.motion_files.empty() ? std::string() : spec.motion_files[k];
      if (auto [it, fresh] = seen.emplace(s.hash, s.index); !fresh)
        throw scene_error(r.c.source + ": sample " + std::to_string(s.index) + " (" + own +
                          "): expected a scene of its own, got the same scene as sample " + std::to_string(it->second) +
                          " (a value repeated in the design?)");
      spec.expanded.push_back(std::move(s));
    }
  return spec;
}

}  // namespace mpsquake
