// sim/run_estimate.cpp: the cost of a run from its scene (see
// mpsquake/sim/run_estimate.hpp).
#include "mpsquake/sim/run_estimate.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <system_error>

#include "mpsquake/timestep.hpp"

namespace mpsquake {
namespace {

// Peak memory per particle, measured (header): the model, the solver's
// state and scratch, plus the Lanczos basis (float, 3 dofs x max_iterations)
// that a damped scene keeps while its stable step is found.
constexpr double bytes_fixed = 40e6;           // the program, oneTBB, HDF5
constexpr double bytes_per_particle = 1600;    // measured 3.3 kB with the basis below
constexpr double bytes_per_failure_particle = 400;  // bond state, contacts
constexpr double basis_limit = 1024.0 * 1024 * 1024;  // as estimate_stable_dt

// The stable step from closed forms, at or below the solver's: the rotation
// mode 2 D / (sqrt(24) Vs) (within 0.2 % of the Lanczos limit undamped),
// the lattice P mode D / Vp, and with Rayleigh damping the bound of a
// uniform h_max (the solver's particle-wise limit is above it).
double closed_form_dt(const scene& sc) {
  const lattice_spec& s = sc.lattice;
  double vs = 0, vp = 0, hmax = 0;
  for (const material& m : s.materials) {
    vs = std::max(vs, m.vs());
    vp = std::max(vp, m.vp());
    hmax = std::max(hmax, m.damping);
  }
  if (!(vs > 0) || !(vp > 0)) return 0;
  const double dt_u = dt_options{}.safety * std::min(2 * s.D / (std::sqrt(24.0) * vs), s.D / vp);
  if (!(hmax > 0) || !(sc.f2_hz > sc.f1_hz) || !(sc.f1_hz > 0)) return dt_u;
  const double a2 = 2 / (2 * std::numbers::pi * (sc.f1_hz + sc.f2_hz));
  const double xi = a2 * hmax * (2 / dt_u) / 2;
  return dt_u * (std::sqrt(1 + xi * xi) - xi);
}

bool damped(const scene& sc) {
  for (const material& m : sc.lattice.materials)
    if (m.damping > 0) return true;
  return false;
}

std::string gb(double b) {
  char t[32];
  std::snprintf(t, sizeof t, b < 1e9 ? "%.3g MB" : "%.3g GB", b < 1e9 ? b / 1e6 : b / 1e9);
  return t;
}

// counts as integers up to a million, other numbers in 3 digits
std::string sci(double v) {
  char t[32];
  const bool count = v >= 1 && v < 1e6 && v == std::floor(v);
  std::snprintf(t, sizeof t, count ? "%.0f" : "%.3g", v);
  return t;
}

}  // namespace

std::string run_estimate::describe() const {
  std::string o = "estimate: " + sci(particles) + " particles, " + (dt_exact ? "" : "at most ") +
                  sci(steps) + " steps (" + sci(particle_steps) + " particle-steps), memory " +
                  gb(memory_bytes) + ", output " + gb(output_bytes) + " (" + sci(samples) +
                  " samples, " + sci(snapshots) + " snapshots)";
  return o;
}

run_estimate estimate_run(const scene& sc, double dt) {
  const lattice_spec& s = sc.lattice;
  run_estimate e;
  const double D = s.D;
  double body = s.domain.area() / (D * D);
  if (sc.container.enabled) {
    const polygon::box b = s.domain.bounds();
    body += 2 * ((b.xmax - b.xmin) / D + 4) + 4 * ((b.ymax - b.ymin) / D + 2);  // table, walls
  }
  e.particles = std::ceil(body);
  e.dt_exact = dt > 0;
  double step = dt;
  if (!(step > 0)) {
    const double limit = sc.dt_factor * closed_form_dt(sc);
    step = limit > 0 ? std::min(sc.sample_dt, sc.sample_dt / std::ceil(sc.sample_dt / limit - 1e-9))
                     : sc.sample_dt;
  }
  e.dt = step;
  const double static_s = sc.gravity.g > 0 ? sc.gravity.static_max_s : 0;
  e.steps = std::ceil((sc.duration + static_s) / step);
  e.particle_steps = e.steps * e.particles;
  e.samples = sc.sample_dt > 0 ? std::floor(sc.duration / sc.sample_dt) + 1 : 0;
  e.snapshots = (sc.snapshot_dt > 0 ? std::floor(sc.duration / sc.snapshot_dt) + 1 : 0) +
                double(sc.collapse.stage_end_s.size()) + (sc.gravity.g > 0 ? 1 : 0);
  const bool failure = sc.failure.enabled || sc.gravity.g > 0 || sc.container.enabled;
  const double R = double(sc.receivers.size());
  // receivers: t + 3 vectors x 2 components, HDF5 f8 and CSV text (~13 B a value)
  const double per_sample = 8 * (1 + 6 * R) + 13 * (1 + 6 * R);
  // snapshots: 9 float32 fields and xyz (3 float32) per particle, the XDMF
  // text and the HDF5 objects (32 kB: the main job at D = 4 m writes 52.1 MB
  // for 61 snapshots of 16,820 particles), plus broken bonds (int32 pairs, up
  // to 6 a particle)
  const double per_snapshot = e.particles * (12 * 4 + (failure ? 6 * 8 : 0)) + 32768;
  e.output_bytes = e.samples * per_sample + e.snapshots * per_snapshot + e.particles * 24 + 1e5;
  const double basis = 3 * e.particles * dt_options{}.max_iterations * 4.0;
  e.memory_bytes = bytes_fixed +
                   e.particles * (bytes_per_particle + (failure ? bytes_per_failure_particle : 0)) +
                   (damped(sc) && basis <= basis_limit ? basis : 0);
  return e;
}

run_limits machine_limits(const std::filesystem::path& out) {
  run_limits l;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) l.memory_bytes = 0.9 * double(pages) * double(page);
  if (!out.empty()) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(out, ec);
    while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
    // (a read-only file system is left to the result folder's own check,
    // which says so; its free space means nothing)
    struct statvfs v {};
    if (!p.empty() && statvfs(p.c_str(), &v) == 0 && !(v.f_flag & ST_RDONLY))
      l.output_bytes = double(v.f_bavail) * double(v.f_frsize);
  }
  return l;
}

void check_fits(const run_estimate& e, const scene& sc, const run_limits& lim) {
  const std::string where = (sc.path.empty() ? sc.name : sc.path.string()) + ": ";
  if (lim.memory_bytes > 0 && e.memory_bytes > lim.memory_bytes)
    throw scene_error(where + "lattice.D = " + sci(sc.lattice.D) + " m gives " + sci(e.particles) +
                      " particles, about " + gb(e.memory_bytes) + " of memory, more than this " +
                      "machine's " + gb(lim.memory_bytes) + " (90 % of its memory): use a larger D " +
                      "(the memory goes as 1 / D^2)");
  if ((lim.steps > 0 && e.steps > lim.steps) ||
      (lim.particle_steps > 0 && e.particle_steps > lim.particle_steps)) {
    const bool by_sample = e.dt >= sc.sample_dt * (1 - 1e-9);
    throw scene_error(where + sci(e.steps) + " time steps of " + sci(e.dt) + " s for run.duration_s = " +
                      sci(sc.duration) + " s, " + sci(e.particle_steps) + " particle-steps: more than " +
                      sci(lim.steps) + " steps or " + sci(lim.particle_steps) +
                      " particle-steps cannot end; " +
                      (by_sample ? "output.sample_dt_s = " + sci(sc.sample_dt) +
                                       " s sets the step: use a larger sample interval"
                                 : "lower run.duration_s or use a larger lattice.D"));
  }
  if (lim.output_bytes > 0 && e.output_bytes > lim.output_bytes) {
    const double snap = e.snapshots * e.particles * 48;
    throw scene_error(where + "the results would take about " + gb(e.output_bytes) + " (" +
                      sci(e.samples) + " receiver samples, " + sci(e.snapshots) + " snapshots of " +
                      sci(e.particles) + " particles), more than the " + gb(lim.output_bytes) +
                      " free where they go: " +
                      (snap > 0.5 * e.output_bytes
                           ? "use a larger output.snapshot_dt_s (now " + sci(sc.snapshot_dt) + " s)"
                           : "use a larger output.sample_dt_s (now " + sci(sc.sample_dt) + " s)"));
  }
}

}  // namespace mpsquake
