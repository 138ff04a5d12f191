// sim/run.cpp: running a scene (see mpsquake/sim/run.hpp).
#include "mpsquake/sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/sim/scenes.hpp"
#include "mpsquake/sim/solver.hpp"
#include "run_internal.hpp"

#ifndef MPSQUAKE_REVISION
#define MPSQUAKE_REVISION "unknown"
#endif

namespace mpsquake {

template <class Real>
std::vector<std::int32_t> base_row(const model<Real>& m) {
  double ymin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.n; ++i)
    if (!m.is_hole(i)) ymin = std::min(ymin, m.y0[i]);
  std::vector<std::int32_t> ids;
  for (std::size_t i = 0; i < m.n; ++i)
    if (!m.is_hole(i) && m.y0[i] < ymin + 0.5 * m.D) ids.push_back(m.id[i]);
  std::sort(ids.begin(), ids.end());
  return ids;
}

template <class Real>
std::int32_t nearest_surface_particle(const model<Real>& m, double x, double y) {
  const int interior = lattice_neighbours(m.re / m.D);
  double best = std::numeric_limits<double>::infinity();
  std::int32_t id = -1;
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.is_hole(i) || m.nbonds[i] >= interior) continue;
    const double d = std::hypot(m.x0[i] - x, m.y0[i] - y);
    // ties (a point midway between two particles): the smaller identity
    if (d < best - 1e-9 * m.D || (std::abs(d - best) <= 1e-9 * m.D && m.id[i] < id)) {
      best = d;
      id = m.id[i];
    }
  }
  if (id < 0 || best > 2 * m.re) {
    std::ostringstream o;
    o << "receiver at (" << x << ", " << y << "): no surface particle within 2 re = " << 2 * m.re
      << " m";
    throw std::invalid_argument(o.str());
  }
  return id;
}

std::string detail::fmt_time(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else
    std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  return b;
}


template <class Real>
std::unique_ptr<result_writer> detail::open_result_writer(
    const scene& sc, const run_options& opt, const model<Real>& m, const std::string& kernels,
    unsigned threads, double dt, double dt_limit, const std::vector<receiver_point>& rpts,
    const std::vector<std::size_t>& real) {
  run_info info;
  info.scene_name = sc.name;
  info.scene_path = sc.path.string();
  info.scene_text = sc.text;
  for (const std::string& o : sc.overrides) info.overrides += o + "\n";
  info.revision = MPSQUAKE_REVISION;
  info.precision = sizeof(Real) == 8 ? "double" : "float";
  info.kernels = kernels;
  info.threads = threads;
  info.D = m.D;
  info.dt = dt;
  info.dt_limit = dt_limit;
  info.particles = m.particles();
  std::vector<std::int32_t> id, mat;
  std::vector<double> x0, y0;
  for (std::size_t i : real) {
    id.push_back(m.id[i]);
    mat.push_back(m.mat[i]);
    x0.push_back(m.x0[i]);
    y0.push_back(m.y0[i]);
  }
  return std::make_unique<result_writer>(opt.out, info, rpts, id, x0, y0, mat);
}
template std::unique_ptr<result_writer> detail::open_result_writer<float>(
    const scene&, const run_options&, const model<float>&, const std::string&, unsigned, double,
    double, const std::vector<receiver_point>&, const std::vector<std::size_t>&);
template std::unique_ptr<result_writer> detail::open_result_writer<double>(
    const scene&, const run_options&, const model<double>&, const std::string&, unsigned, double,
    double, const std::vector<receiver_point>&, const std::vector<std::size_t>&);

namespace {
using detail::fmt_time;

template <class Real>
run_result run_typed(const scene& sc, const run_options& opt) {
  const auto t_setup = std::chrono::steady_clock::now();
  lattice_spec spec = sc.lattice;
  const bool periodic = spec.period_x > 0 || spec.period_y > 0;
  if (opt.tiled && !periodic) {
    spec.tile_w = default_tile_w;
    spec.tile_h = default_tile_h;
  }
  model<Real> m = build_lattice<Real>(spec);
  m.set_rayleigh(sc.f1_hz, sc.f2_hz);
  const auto since = [](std::chrono::steady_clock::time_point a) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  };

  run_result res;
  res.particles = m.particles();
  res.damped = m.damped();
  res.kernels = std::string(isa_name(opt.kernels));
  res.lattice_seconds = since(t_setup);

  // base boundary
  std::vector<viscous_boundary> bounds;
  if (sc.base != base_kind::free) {
    const std::vector<std::int32_t> ids = base_row(m);
    res.boundary_particles = ids.size();
    if (sc.base == base_kind::fixed) {
      for (std::int32_t pid : ids) m.fix(std::size_t(m.index_of_id[std::size_t(pid)]));
    } else {
      if (sc.base_medium < 0 || std::size_t(sc.base_medium) >= m.materials.size())
        throw std::invalid_argument("base: viscous base needs the material of the medium below");
      const material& below = m.materials[std::size_t(sc.base_medium)];
      viscous_boundary vb;
      vb.ids = ids;
      vb.rate_x = below.vs() / m.D;  // tangential
      vb.rate_y = below.vp() / m.D;  // normal
      vb.input_x = sc.input_x;
      vb.input_y = sc.input_y;
      bounds.push_back(std::move(vb));
    }
  }

  tbb_executor ex(opt.threads);
  const auto t_dt = std::chrono::steady_clock::now();
  res.limit = estimate_stable_dt(m, {}, &ex);
  res.dt_seconds = since(t_dt);
  const int per_sample = int(std::ceil(sc.sample_dt / (sc.dt_factor * res.limit.dt_limit) - 1e-9));
  const double dt = sc.sample_dt / std::max(per_sample, 1);
  res.dt = dt;
  solver_options so;
  so.kernels = opt.kernels;
  elastic_solver<Real> sol(m, dt, res.limit, ex, so, std::move(bounds));

  // receivers
  receiver_history& rh = res.receivers;
  std::vector<std::size_t> ridx;
  std::vector<receiver_point> rpts;
  for (const receiver_spec& r : sc.receivers) {
    const std::int32_t pid = nearest_surface_particle(m, r.x, r.y);
    const std::size_t i = std::size_t(m.index_of_id[std::size_t(pid)]);
    rh.names.push_back(r.name);
    rh.at.push_back({m.x0[i], m.y0[i]});
    rh.particle.push_back(std::size_t(pid));
    ridx.push_back(i);
    rpts.push_back({r.name, m.x0[i], m.y0[i]});
  }
  const std::size_t R = ridx.size();

  // result files
  std::unique_ptr<result_writer> out;
  std::vector<std::size_t> real;  // indices of the real particles, in identity order
  real.reserve(m.particles());
  for (std::size_t pid = 0; pid < m.index_of_id.size(); ++pid)
    if (m.index_of_id[pid] >= 0) real.push_back(std::size_t(m.index_of_id[pid]));
  if (!opt.out.empty())
    out = detail::open_result_writer(sc, opt, m, res.kernels, ex.concurrency(), dt, res.limit.dt_limit,
                                     rpts, real);

  const std::size_t total_steps =
      std::size_t(std::llround(sc.duration / dt));
  const std::size_t snap_every =
      sc.snapshot_dt > 0 ? std::max<std::size_t>(1, std::size_t(std::llround(sc.snapshot_dt / dt)))
                         : 0;
  std::vector<double> vb(2 * R), acc(2 * R), vel(2 * R), disp(2 * R);
  std::vector<double> f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy;
  std::vector<double> sxx(m.n), syy(m.n), sxy(m.n);
  auto snapshot = [&](double t) {
    if (!out) return;
    const auto nv = m.neighbours();
    pressure_pass<Real>(opt.kernels, nv, m.material_data(), m.state(), m.coeffs(), m.p.data(), 0,
                        m.stride);
    virial_stress(m, sxx.data(), syy.data(), sxy.data());
    for (auto* a : {&f_ux, &f_uy, &f_vx, &f_vy, &f_th, &f_p, &f_sxx, &f_syy, &f_sxy}) a->clear();
    const auto st = m.state();
    for (std::size_t i : real) {
      f_ux.push_back(double(st.ux[i]));
      f_uy.push_back(double(st.uy[i]));
      f_vx.push_back(double(m.vx[i]));
      f_vy.push_back(double(m.vy[i]));
      f_th.push_back(double(st.th[i]));
      f_p.push_back(double(m.p[i]));
      f_sxx.push_back(sxx[i]);
      f_syy.push_back(syy[i]);
      f_sxy.push_back(sxy[i]);
    }
    snapshot_fields f{f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy, {}, false};
    out->add_snapshot(t, f);
  };

  res.setup_seconds = since(t_setup);
  if (opt.progress)
    std::fprintf(stderr,
                 "mpsquake run: %s: %zu particles (%s, %s kernels, %u threads), %zu boundary "
                 "particles, damping %s\n  %s\n  dt = %.6g s (%.3f of dt_limit %.6g s), %zu steps "
                 "for %.3g s; setup %.1f s (particles %.1f s, step estimate %.1f s)\n",
                 sc.name.c_str(), res.particles, sizeof(Real) == 8 ? "double" : "float",
                 res.kernels.c_str(), ex.concurrency(), res.boundary_particles,
                 res.damped ? "on" : "off", res.limit.report().c_str(), dt, dt / res.limit.dt_limit,
                 res.limit.dt_limit, total_steps, sc.duration, res.setup_seconds,
                 res.lattice_seconds, res.dt_seconds);

  const bool tty = isatty(2) != 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  bool interrupted = false;
  std::size_t n = 0;
  for (; n <= total_steps; ++n) {
    if (opt.stop && opt.stop->load(std::memory_order_relaxed)) {
      interrupted = true;
      break;
    }
    const bool sample = n % std::size_t(std::max(per_sample, 1)) == 0;
    if (snap_every && n % snap_every == 0) snapshot(double(n) * dt);
    if (n == total_steps && !sample) break;
    if (sample) {
      const auto st = m.state();
      for (std::size_t r = 0; r < R; ++r) {
        vb[2 * r] = double(m.vx[ridx[r]]);
        vb[2 * r + 1] = double(m.vy[ridx[r]]);
        disp[2 * r] = double(st.ux[ridx[r]]);
        disp[2 * r + 1] = double(st.uy[ridx[r]]);
      }
    }
    sol.step();
    if (sample) {
      for (std::size_t r = 0; r < R; ++r) {
        const double ax = double(m.vx[ridx[r]]), ay = double(m.vy[ridx[r]]);
        acc[2 * r] = (ax - vb[2 * r]) / dt;
        acc[2 * r + 1] = (ay - vb[2 * r + 1]) / dt;
        vel[2 * r] = 0.5 * (ax + vb[2 * r]);
        vel[2 * r + 1] = 0.5 * (ay + vb[2 * r + 1]);
      }
      const double t = double(n) * dt;
      rh.t.push_back(t);
      rh.acc.insert(rh.acc.end(), acc.begin(), acc.end());
      rh.vel.insert(rh.vel.end(), vel.begin(), vel.end());
      rh.disp.insert(rh.disp.end(), disp.begin(), disp.end());
      if (out) out->add_sample(t, acc, vel, disp);
    }
    if (opt.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() >= opt.progress_interval) {
        last = now;
        const double wall = std::chrono::duration<double>(now - t0).count();
        const double rate = double(n + 1) * double(res.particles) / wall;
        const double left = wall * double(total_steps - n) / double(n + 1);
        std::fprintf(stderr, "%s  step %zu/%zu  t = %.3f/%.3f s  %.3g particle-steps/s  %s left%s",
                     tty ? "\r" : "", n + 1, total_steps, double(n + 1) * dt, sc.duration, rate,
                     fmt_time(left).c_str(), tty ? "   " : "\n");
        std::fflush(stderr);
      }
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.stats.steps = sol.steps();
  res.stats.simulated_time = sol.time();
  res.stats.wall_seconds = wall;
  res.stats.particle_steps_per_second =
      wall > 0 ? double(sol.steps()) * double(res.particles) / wall : 0;
  res.stats.completed = !interrupted;
  if (opt.progress)
    std::fprintf(stderr, "%s  %s after %zu steps (t = %.4g s) in %.2f s: %.3g particle-steps/s\n",
                 tty ? "\n" : "", interrupted ? "interrupted" : "done", sol.steps(), sol.time(),
                 wall, res.stats.particle_steps_per_second);
  if (out) out->finish(res.stats);
  return res;
}

}  // namespace

run_result run_scene(const scene& sc, const run_options& opt) {
  if (sc.failure.enabled || sc.gravity.g > 0 || sc.container.enabled) {
    if (sc.precision == "float") return detail::run_failure_typed<float>(sc, opt);
    if (sc.precision == "double") return detail::run_failure_typed<double>(sc, opt);
  }
  if (sc.precision == "float") return run_typed<float>(sc, opt);
  if (sc.precision == "double") return run_typed<double>(sc, opt);
  throw std::invalid_argument("precision: expected \"double\" or \"float\", got \"" + sc.precision +
                              "\"");
}

template std::vector<std::int32_t> base_row<float>(const model<float>&);
template std::vector<std::int32_t> base_row<double>(const model<double>&);
template std::int32_t nearest_surface_particle<float>(const model<float>&, double, double);
template std::int32_t nearest_surface_particle<double>(const model<double>&, double, double);

}  // namespace mpsquake
