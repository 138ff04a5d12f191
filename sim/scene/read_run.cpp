// sim/scene/read_run.cpp: [[receivers]] (the points recorded), [run] (how
// long, what fraction of the stable step) and [output] (how often).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "sections.hpp"

namespace mpsquake::scene_io {
namespace {

/// The name in quotes with its line breaks shown as \n, \r (a message is one line).
std::string shown(const std::string& name) {
  std::string o;
  for (char ch : in_quotes(name)) {
    if (ch == '\n')
      o += "\\n";
    else if (ch == '\r')
      o += "\\r";
    else
      o += ch;
  }
  return o;
}

/// The distance from p to the polygon's edges.
double distance_to_edges(const polygon& poly, point2 p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t nv = poly.vertices.size();
  for (std::size_t k = 0; k < nv; ++k) {
    const point2 a = poly.vertices[k], b = poly.vertices[(k + 1) % nv];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    double t = len2 > 0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - (a.x + t * ex), p.y - (a.y + t * ey)));
  }
  return best;
}

}  // namespace

void read_receivers(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  const lattice_spec& s = sc.lattice;
  const auto rt = root.opt_tables("receivers", "an array of receiver tables ([[receivers]])");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < rt.size(); ++i) {
    const table_in r(c, *rt[i], elem("receivers", i), "a receiver", {"name", "x", "y", "radius_m"});
    receiver_spec rs;
    rs.name = r.string("name", "a receiver name (string)");
    if (rs.name.empty()) r.bad("name", "a non-empty receiver name", "\"\"");
    // the name heads the receiver's columns of receivers.csv (sim/output.cpp)
    if (rs.name.find_first_of(",\"\r\n") != std::string::npos)
      r.bad("name",
            "a receiver name without a comma, quote or line break (it heads CSV columns)",
            shown(rs.name));
    if (!seen.insert(rs.name).second)
      r.bad("name", "a receiver name not used before", in_quotes(rs.name));
    rs.x = r.number("x", "a coordinate (number, m)");
    rs.y = r.number("y", "a coordinate (number, m)");
    if (!s.domain.contains({rs.x, rs.y}))
      r.bad("x", "a receiver inside the domain or on its boundary",
            in_quotes(rs.name) + " at (" + num(rs.x) + ", " + num(rs.y) + ")");
    // a receiver records the surface particle nearest to it: one farther
    // than 2 re from every edge would find none (checked again, with the
    // particles, when the lattice is built)
    const double reach = 2 * s.re_over_D * s.D;
    if (const double d = distance_to_edges(s.domain, {rs.x, rs.y}); d > reach)
      r.bad("x", "a receiver on the surface: within 2 re = " + num(reach) +
                     " m of the domain's boundary (it records the nearest surface particle)",
            in_quotes(rs.name) + " at (" + num(rs.x) + ", " + num(rs.y) + "), " + num(d) +
                " m inside");
    rs.radius = r.opt_number("radius_m", "a radius (number, m)").value_or(0.0);
    if (!(rs.radius >= 0 && rs.radius <= 20 * s.D))
      r.bad("radius_m", "a radius 0 <= r <= 20 D = " + num(20 * s.D) + " m (0: the one particle)",
            num(rs.radius));
    sc.receivers.push_back(std::move(rs));
  }
}

void read_run(const table_in& root, scene& sc) {
  const table_in run(root.context(), root.table("run", "a [run] table"), "run", "[run]",
                     {"duration_s", "dt_factor"});
  if (sc.biaxial.enabled) {  // the duration follows from [biaxial]
    if (run.has("duration_s"))
      run.bad("duration_s",
              "no duration_s in a biaxial scene (the test lasts biaxial.confine_s + ramp_s / 2 + "
              "axial_strain_end / strain_rate_per_s = " + num(sc.duration) + " s)",
              describe(*run.find("duration_s")));
  } else {
    sc.duration = run.number("duration_s", "a simulated time (number, s)");
    if (!(sc.duration > 0)) run.bad("duration_s", "a simulated time > 0 s", num(sc.duration));
  }
  sc.dt_factor =
      run.opt_number("dt_factor", "a fraction of the stable time step (number)").value_or(0.9);
  if (!(sc.dt_factor > 0 && sc.dt_factor <= 1))
    run.bad("dt_factor", "a fraction of the stable time step 0 < dt_factor <= 1",
            num(sc.dt_factor));
}

void read_output(const table_in& root, scene& sc) {
  const table_in out(root.context(), root.table("output", "an [output] table"), "output",
                     "[output]",
                     {"sample_dt_s", "snapshot_dt_s", "receiver_filter", "receiver_cutoff_Hz"});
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
  const std::string filter = out.opt_string("receiver_filter", "a filter (string)").value_or("none");
  if (filter == "lowpass")
    sc.filter = receiver_filter::lowpass;
  else if (filter != "none")
    out.bad("receiver_filter", "\"none\" (the value at each sample) or \"lowpass\" (filtered "
            "before decimation)", in_quotes(filter));
  const auto cutoff = out.opt_number("receiver_cutoff_Hz", "a cutoff frequency (number, Hz)");
  if (cutoff) {
    const double nyquist = 0.5 / sc.sample_dt;
    if (sc.filter != receiver_filter::lowpass)
      out.bad("receiver_cutoff_Hz", "no cutoff unless receiver_filter = \"lowpass\"", num(*cutoff));
    if (!(*cutoff >= 0.05 * nyquist && *cutoff <= 0.95 * nyquist))
      out.bad("receiver_cutoff_Hz",
              "a cutoff between 5 % and 95 % of the records' Nyquist frequency 0.5 / sample_dt_s = " +
                  num(nyquist) + " Hz",
              num(*cutoff));
    sc.filter_cutoff_hz = *cutoff;
  }
  // a snapshot holds every particle's fields: more often than the receivers
  // are sampled it is a snapshot every few steps (hundreds of MB), never meant
  if (sc.snapshot_dt > 0 && sc.snapshot_dt < sc.sample_dt * (1 - 1e-9))
    out.bad("snapshot_dt_s",
            "a snapshot interval at least output.sample_dt_s = " + num(sc.sample_dt) +
                " s (0: none)",
            num(sc.snapshot_dt));
}

}  // namespace mpsquake::scene_io
