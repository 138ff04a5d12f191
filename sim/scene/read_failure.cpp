// sim/scene/read_failure.cpp: the sections of failure and collapse
// (docs/scene-files.md, "Failure and collapse"): [failure], [gravity],
// [container] with its table motion, and the [collapse] criterion.
#include <algorithm>

#include "geometry_checks.hpp"
#include "sections.hpp"

namespace mpsquake::scene_io {
namespace {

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

}  // namespace

void read_failure(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  if (const toml::table* ft = root.opt_table("failure", "a [failure] table")) {
    const table_in f(c, *ft, "failure", "[failure]", {"enabled", "skin_over_D"});
    sc.failure.enabled = f.opt_bool("enabled", "true or false").value_or(false);
    sc.failure.skin_over_D =
        f.opt_number("skin_over_D", "a Verlet skin in units of D (number)").value_or(0.3);
    if (!(sc.failure.skin_over_D > 0 && sc.failure.skin_over_D <= 2))
      f.bad("skin_over_D", "a Verlet skin 0 < skin/D <= 2", num(sc.failure.skin_over_D));
  }
}

void read_gravity(const table_in& root, scene& sc) {
  const ctx& c = root.context();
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
}

void read_container(const table_in& root, const table_in& geo, scene& sc) {
  const ctx& c = root.context();
  const lattice_spec& s = sc.lattice;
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
      check_container_domain(geo, s.domain, s.domain.bounds());
      if (table_stages) report_stages(*table_stages, sc.collapse);
    }
  }
}

void read_collapse(const table_in& root, scene& sc) {
  const ctx& c = root.context();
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
}

}  // namespace mpsquake::scene_io
