// sim/calibration/calibration_file.cpp: reading calibration files
// (docs/calibration.md), with the scene reader's messages.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "../campaign/campaign_reader.hpp"
#include "../scene/toml_reader.hpp"
#include "mpsquake/sim/calibration.hpp"
#include "mpsquake/sim/scene.hpp"

namespace mpsquake {

using namespace scene_io;

namespace {

std::vector<std::string> set_list(const ctx& c, const table_in& t, const char* key) {
  std::vector<std::string> out;
  if (const toml::array* a = t.opt_array(key, "an array of \"key=value\" strings"))
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto* s = a->get(i)->as_string();
      if (!s || s->get().find('=') == std::string::npos)
        fail(c, a->get(i), elem(t.key(key), i), "a \"key=value\" string (as --set takes)", describe(*a->get(i)));
      out.push_back(s->get());
    }
  return out;
}

void read_settings(const ctx& c, const table_in& root, const std::vector<std::string>& cli_sets,
                   calibration_spec& spec) {
    const table_in t(c, root.table("calibration", "the [calibration] table"), "calibration", "[calibration]",
                   {"scene", "set", "coarse_set", "rel_tol", "coarse_rel_tol", "coarse_widen", "max_evaluations",
                    "checkpoint_s", "parallel", "ensemble", "jitter"});
  spec.scene_file = c.dir / t.string("scene", "the base scene file (a path relative to this file)");
  spec.scene_overrides = set_list(c, t, "set");
  for (const auto& s : cli_sets) spec.scene_overrides.push_back(s);
  spec.coarse_overrides = set_list(c, t, "coarse_set");
  const auto positive = [&](const char* k, double& v, double lo, double hi, const char* what) {
    if (auto x = t.opt_number(k, what)) {
      if (!(*x >= lo && *x <= hi)) t.bad(k, what, num(*x));
      v = *x;
    }
  };
  positive("rel_tol", spec.rel_tol, 1e-6, 0.5, "a relative tolerance in [1e-6, 0.5]");
  positive("coarse_rel_tol", spec.coarse_rel_tol, 1e-6, 0.5, "a relative tolerance in [1e-6, 0.5]");
  positive("coarse_widen", spec.coarse_widen, 1.0, 10.0, "a factor in [1, 10]");
  positive("checkpoint_s", spec.checkpoint_s, 0, 1e9, "wall seconds >= 0");
  double n = double(spec.max_evaluations);
  positive("max_evaluations", n, 1, 1e5, "an integer in [1, 1e5]");
  if (n != std::floor(n)) t.bad("max_evaluations", "an integer in [1, 1e5]", num(n));
  spec.max_evaluations = std::size_t(n);
  double par = double(spec.parallel);
  positive("parallel", par, 1, 64, "an integer in [1, 64] (candidates per round)");
  if (par != std::floor(par)) t.bad("parallel", "an integer in [1, 64] (candidates per round)", num(par));
  spec.parallel = std::size_t(par);
  double ens = double(spec.ensemble);
  positive("ensemble", ens, 1, 101, "an integer in [1, 101] (runs per point)");
  if (ens != std::floor(ens)) t.bad("ensemble", "an integer in [1, 101] (runs per point)", num(ens));
  spec.ensemble = std::size_t(ens);
  positive("jitter", spec.jitter, 0, 0.5, "a relative spread in [0, 0.5]");
  
}

void read_unknowns(const ctx& c, const table_in& root, std::set<std::string>& names, calibration_spec& spec) {
  const auto us = root.opt_tables("unknowns", "[[unknowns]] tables");
  if (us.empty()) root.missing("unknowns", "at least one [[unknowns]] table (a scene key with bounds)");
  for (std::size_t i = 0; i < us.size(); ++i) {
    const table_in t(c, *us[i], elem("unknowns", i), "an [[unknowns]] table", {"key", "name", "min", "max", "log"});
    calibration_unknown u;
    u.key = t.string("key", "a scene key, as --set takes it");
    u.name = t.opt_string("name", "the unknown's column name").value_or(u.key);
    if (!names.insert(u.name).second) t.bad("name", "a name no other unknown has", in_quotes(u.name));
    u.min = t.number("min", "the lower bound");
    u.max = t.number("max", "the upper bound (> min)");
    if (!(u.max > u.min)) t.bad("max", "a bound above min = " + num(u.min), num(u.max));
    u.log = t.opt_bool("log", "true or false").value_or(false);
    if (u.log && u.min <= 0) t.bad("min", "a bound > 0 (log = true)", num(u.min));
    spec.unknowns.push_back(u);
  }
}

// target.macro_strength = {cohesion_kPa, friction_deg}, confining_kPa = [...]:
// the scene is a biaxial test run at each confining pressure
void read_macro_target(const ctx& c, const table_in& t, calibration_spec& spec) {
  for (const char* other : {"collapse_stage", "metric", "value", "minimise"})
    if (t.has(other)) t.bad(other, "nothing beside macro_strength", other);
  const table_in m(c, t.table("macro_strength", "a table {cohesion_kPa = c', friction_deg = phi'}"),
                   t.key("macro_strength"), "target.macro_strength", {"cohesion_kPa", "friction_deg"});
  spec.macro_cohesion_kPa = m.number("cohesion_kPa", "the macro cohesion c' (kPa, > 0)");
  if (!(spec.macro_cohesion_kPa > 0 && spec.macro_cohesion_kPa <= 1e7))
    m.bad("cohesion_kPa", "the macro cohesion c' in (0, 1e7] kPa", num(spec.macro_cohesion_kPa));
  spec.macro_friction_deg = m.number("friction_deg", "the macro friction angle phi' (degrees)");
  if (!(spec.macro_friction_deg >= 0 && spec.macro_friction_deg < 90))
    m.bad("friction_deg", "the macro friction angle phi' in [0, 90) degrees", num(spec.macro_friction_deg));
  spec.confining_kPa = {50, 100, 200, 400};
  if (const toml::array* a = t.opt_array("confining_kPa", "an array of confining pressures (kPa)")) {
    spec.confining_kPa.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = a->get(i)->value<double>();
      if (!v || !(*v >= 0 && *v <= 1e6) ||
          std::find(spec.confining_kPa.begin(), spec.confining_kPa.end(), *v) != spec.confining_kPa.end())
        fail(c, a->get(i), elem(t.key("confining_kPa"), i), "a confining pressure in [0, 1e6] kPa, not repeated",
             describe(*a->get(i)));
      spec.confining_kPa.push_back(*v);
    }
    if (spec.confining_kPa.size() < 2)
      t.bad("confining_kPa", "at least two confining pressures (an envelope needs two Mohr circles)",
            std::to_string(spec.confining_kPa.size()));
  }
  spec.target = calibration_spec::target_kind::macro_strength;
  spec.metric.name = "biaxial_peak";
  spec.metric.what = campaign_metric::kind::biaxial_peak;
}

void read_target(const ctx& c, const table_in& root, std::set<std::string>& names, calibration_spec& spec) {
  const table_in t(c, root.table("target", "the [target] table"), "target", "[target]",
                   {"collapse_stage", "metric", "value", "minimise", "macro_strength", "confining_kPa"});
  if (t.has("macro_strength")) {
    read_macro_target(c, t, spec);
  } else if (t.has("collapse_stage")) {
    const double k = t.number("collapse_stage", "the stage to collapse in (an integer >= 1)");
    if (k < 1 || k != std::floor(k)) t.bad("collapse_stage", "the stage to collapse in (an integer >= 1)", num(k));
    for (const char* other : {"metric", "value", "minimise"})
      if (t.has(other)) t.bad(other, "nothing beside collapse_stage", other);
    if (spec.unknowns.size() != 1)
      t.bad("collapse_stage", "one unknown (the collapse stage is searched by bracketing one strength value)",
            std::to_string(spec.unknowns.size()) + " unknowns");
    spec.target = calibration_spec::target_kind::collapse_stage;
    spec.stage = int(k);
    spec.metric.name = "collapse_stage";
    spec.metric.what = campaign_metric::kind::collapse_stage;
  } else {
    const toml::table& mt = t.table("metric", "the metric to match or minimise (the keys of a [[metrics]] table), "
                                    "or collapse_stage = k");
    spec.metric = detail::read_metric_table(c, mt, t.key("metric"), names);
    const bool minimise = t.opt_bool("minimise", "true or false").value_or(false);
    if (minimise == t.has("value")) t.bad("value", "either value (to match) or minimise = true", t.has("value") ? "both" : "neither");
    if (minimise) {
      spec.target = calibration_spec::target_kind::minimise;
    } else {
      spec.target = calibration_spec::target_kind::match;
      spec.value = t.number("value", "the value the metric should take");
    }
  }
}

// the base scene and the metric's receiver, checked once
void check_against_scene(const ctx& c, const calibration_spec& spec) {
  scene base;
  try {
    base = load_scene(spec.scene_file, spec.scene_overrides);
  } catch (const scene_error& e) {
    throw scene_error(c.source + ": calibration.scene: " + e.what());
  }
  if (!spec.metric.receiver.empty() &&
      std::none_of(base.receivers.begin(), base.receivers.end(),
                   [&](const receiver_spec& r) { return r.name == spec.metric.receiver; }))
    throw scene_error(c.source + ": target.metric.receiver: expected a receiver of " + spec.scene_file.string() +
                      ", got " + in_quotes(spec.metric.receiver));
  if (spec.target == calibration_spec::target_kind::macro_strength && !base.biaxial.enabled)
    throw scene_error(c.source + ": target.macro_strength: expected a biaxial scene (a [biaxial] section), but " +
                      spec.scene_file.string() + " has none");
  if (spec.target == calibration_spec::target_kind::macro_strength)
    for (const auto& u : spec.unknowns)
      if (u.key == "biaxial.confining_kPa")
        throw scene_error(c.source + ": unknowns: expected scene keys other than biaxial.confining_kPa (the "
                          "target's confining_kPa sets it), got biaxial.confining_kPa");
  if (spec.metric.decided_at_collapse() && (base.collapse.receiver.empty() || base.collapse.stage_end_s.empty()))
    throw scene_error(c.source + ": target: expected a target the scene can give, got a collapse target, but " +
                      spec.scene_file.string() + " has no collapse criterion over table stages");
  if (spec.target == calibration_spec::target_kind::collapse_stage &&
      std::size_t(spec.stage) > base.collapse.stage_end_s.size())
    throw scene_error(c.source + ": target.collapse_stage: expected a stage of the table motion (1 to " +
                      std::to_string(base.collapse.stage_end_s.size()) + "), got " + std::to_string(spec.stage));
}

}  // namespace

calibration_spec load_calibration(const std::filesystem::path& file, const std::vector<std::string>& cli_sets) {
  calibration_spec spec;
  spec.file = file;
  ctx c;
  c.source = file.string();
  c.dir = file.parent_path();
  const toml::table doc = detail::read_toml_file(file, "a calibration file (.toml)", spec.text);
  const table_in root(c, doc, "", "the calibration file", {"calibration", "unknowns", "target"});
  read_settings(c, root, cli_sets, spec);
  std::set<std::string> names;
  read_unknowns(c, root, names, spec);
  read_target(c, root, names, spec);
  check_against_scene(c, spec);
  return spec;
}

}  // namespace mpsquake
