// sim/scene/read_motion.cpp: one motion table (input.x, input.y,
// container.table_x; docs/scene-files.md "[input.x], [input.y]"): its kind
// ("ricker", "stepped-sine" or "file") decides its keys. An accelerogram
// file is read here, relative to the scene file, and its own messages
// (sim/motion.cpp: file, line, what was expected) are kept whole after the
// scene's key.
#include <cmath>
#include <filesystem>
#include <system_error>

#include "sections.hpp"

namespace mpsquake::scene_io {
namespace {

/// The motion's kind (a string; missing: refused).
std::string motion_kind(const ctx& c, const toml::table& tt, const std::string& key) {
  const toml::node* k = tt.get("kind");
  if (!k)
    fail(c, &tt, join(key, "kind"), "the kind of motion (\"ricker\", \"stepped-sine\" or \"file\")",
         "nothing (the key is missing)");
  if (!k->is_string())
    fail(c, k, join(key, "kind"), "the kind of motion (string)", describe_typed(*k));
  return k->as_string()->get();
}

double amplitude(const table_in& t, std::string_view k, const motion_limits& lim) {
  const double a = t.number(k, "an acceleration amplitude (number, m/s2)");
  if (std::abs(a) > lim.max_amplitude)
    t.bad(k, lim.amplitude_what,
          num(a) + " (looks like gal = cm/s2: that is " + approx(a / 100) + " m/s2)");
  return a;
}

std::unique_ptr<motion> read_ricker(const ctx& c, const toml::table& tt, const std::string& key,
                                    const motion_limits& lim) {
  const table_in t(c, tt, key, "a ricker input", {"kind", "amplitude_m_s2", "fc_Hz", "t0_s"});
  const double A = amplitude(t, "amplitude_m_s2", lim);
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

std::unique_ptr<motion> read_stepped_sine(const ctx& c, const toml::table& tt,
                                          const std::string& key, const motion_limits& lim,
                                          std::optional<stepped_sine_params>* stepped) {
  const table_in t(c, tt, key, "a stepped-sine input",
                   {"kind", "frequency_Hz", "stages", "taper_cycles", "t_start_s"});
  const double f = t.number("frequency_Hz", "a frequency (number, Hz)");
  if (!(f > 0)) t.bad("frequency_Hz", "a frequency f > 0 Hz", num(f));
  const std::string what = "an array of stages {amplitude_m_s2, cycles}";
  const auto st = t.opt_tables("stages", what);
  if (!t.has("stages")) t.missing("stages", what);
  if (st.empty()) t.bad("stages", "at least one stage {amplitude_m_s2, cycles}", "an empty array");
  std::vector<sine_stage> stages;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const table_in s(c, *st[i], elem(t.key("stages"), i), "a stage", {"amplitude_m_s2", "cycles"});
    sine_stage g;
    g.amplitude = amplitude(s, "amplitude_m_s2", lim);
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

/// format, scale, units and baseline_correction of a file motion.
accelerogram_options read_accelerogram_options(const table_in& t) {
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
  return o;
}

std::unique_ptr<motion> read_file_motion(const ctx& c, const toml::table& tt,
                                         const std::string& key) {
  const table_in t(c, tt, key, "a file input",
                   {"kind", "path", "format", "scale", "units", "baseline_correction"});
  const std::string rel =
      t.string("path", "the accelerogram's path, relative to the scene file (string)");
  if (rel.empty()) t.bad("path", "a path to an accelerogram file", "\"\"");
  const accelerogram_options o = read_accelerogram_options(t);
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

}  // namespace

std::shared_ptr<const motion> read_motion(const table_in& parent, std::string_view dir_key,
                                          const motion_limits& lim,
                                          std::optional<stepped_sine_params>* stepped) {
  const ctx& c = parent.context();
  const toml::table* tt = parent.opt_table(dir_key, lim.what + " (table with a kind)");
  if (!tt) return nullptr;
  const std::string key = parent.key(dir_key);
  const std::string kind = motion_kind(c, *tt, key);  // the kind decides the keys
  try {
    if (kind == "ricker") return read_ricker(c, *tt, key, lim);
    if (kind == "stepped-sine") return read_stepped_sine(c, *tt, key, lim, stepped);
    if (kind == "file") return read_file_motion(c, *tt, key);
  } catch (const scene_error&) {
    throw;
  } catch (const std::exception& e) {
    fail(c, tt, key, "a motion that can be made", e.what());
  }
  const toml::node* k = tt->get("kind");
  fail(c, k, join(key, "kind"), "the kind of motion (\"ricker\", \"stepped-sine\" or \"file\")",
       in_quotes(kind) + suggestion(kind, {"ricker", "stepped-sine", "file"}));
}

}  // namespace mpsquake::scene_io
