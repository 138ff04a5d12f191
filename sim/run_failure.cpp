// sim/run_failure.cpp: running a scene with failure, gravity or a container
// (the centrifuge-collapse case): the static stage under gravity, then the
// shaking in the table's frame with the per-stage collapse report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "mpsquake/executor.hpp"
#include "mpsquake/sim/failure_solver.hpp"
#include "mpsquake/sim/run.hpp"
#include "run_internal.hpp"

namespace mpsquake::detail {

}  // namespace mpsquake::detail

namespace mpsquake {

template <class Real>
scene_body<Real> build_scene_body(const scene& sc) {
  const lattice_spec& s = sc.lattice;
  std::vector<material> mats = s.materials;
  lattice_sites ls = lattice_points(s);
  if (ls.points.empty()) throw std::invalid_argument("geometry.domain: no lattice point lies inside it");
  scene_body<Real> out;
  out.xmin = out.ymin = 1e300;
  out.xmax = out.ymax = -1e300;
  for (auto v : s.domain.vertices) {
    out.xmin = std::min(out.xmin, v.x);
    out.xmax = std::max(out.xmax, v.x);
    out.ymin = std::min(out.ymin, v.y);
    out.ymax = std::max(out.ymax, v.y);
  }
  out.body_particles = ls.points.size();
  if (sc.container.enabled) {
    // the bottom row's material (the first site: rows go up)
    material t = mats[std::size_t(ls.material.front())];
    t.name = "table";
    t.cohesion = 1e30;  // bonds to the table never slip or break
    mats.push_back(t);
    const int tm = int(mats.size()) - 1;
    const double D = s.D;
    const long jb = ls.site.front()[1];  // the body's bottom row
    for (long j = jb - 2; j < jb; ++j)
      for (long i = long(std::floor(out.xmin / D)) - 2; i <= long(std::ceil(out.xmax / D)) + 1; ++i) {
        const point2 p{D / 2 + double(i) * D, D / 2 + double(j) * D};
        if (p.x < out.xmin - 2 * D || p.x > out.xmax + 2 * D) continue;
        ls.points.push_back(p);
        ls.material.push_back(tm);
      }
  }
  out.m = build_from_points<Real>(ls.points, ls.material, mats, s.D, s.re_over_D, 0, 0, 0, true,
                                 s.order);
  // identities are the points' order: the table's are >= body_particles
  for (std::size_t i = 0; i < out.m.n; ++i)
    if (!out.m.is_hole(i) && std::size_t(out.m.id[i]) >= out.body_particles) {
      out.m.fix(i);
      ++out.table_particles;
    }
  if (!sc.container.enabled && sc.base == base_kind::fixed)
    for (std::int32_t pid : base_row(out.m)) out.m.fix(std::size_t(out.m.index_of_id[std::size_t(pid)]));
  out.m.set_rayleigh(sc.f1_hz, sc.f2_hz);
  return out;
}

template scene_body<float> build_scene_body<float>(const scene&);
template scene_body<double> build_scene_body<double>(const scene&);

}  // namespace mpsquake

namespace mpsquake::detail {

template <class Real>
run_result run_failure_typed(const scene& sc, const run_options& opt) {
  const auto t_setup = std::chrono::steady_clock::now();
  const bool container = sc.container.enabled;
  scene_body<Real> body = build_scene_body<Real>(sc);
  model<Real>& m = body.m;
  const std::size_t table_particles = body.table_particles;

  run_result res;
  res.failure = true;
  res.particles = m.particles();
  res.boundary_particles = table_particles;
  res.damped = m.damped();
  res.kernels = std::string(isa_name(opt.kernels));

  tbb_executor ex(opt.threads);
  res.limit = estimate_stable_dt(m, {}, &ex);
  const int per_sample =
      std::max(1, int(std::ceil(sc.sample_dt / (sc.dt_factor * res.limit.dt_limit) - 1e-9)));
  // (unchecked_dt_scale: tests of the instability handling only)
  const double dt = sc.sample_dt / per_sample * opt.unchecked_dt_scale;
  res.dt = dt;
  dt_estimate checked_limit = res.limit;
  checked_limit.dt_limit *= opt.unchecked_dt_scale;
  failure_solver_options fo;
  fo.kernels = opt.kernels;
  fo.skin_over_D = sc.failure.skin_over_D;
  failure_solver<Real> sol(m, dt, checked_limit, ex, fo);
  if (!sc.failure.enabled) sol.disable_failure();
  double wall_phi = 0;
  for (std::size_t k = 0; k < sc.lattice.materials.size(); ++k)
    wall_phi = std::max(wall_phi, sc.lattice.materials[k].friction_deg);
  if (container) {
    sol.add_wall(body.xmin, 0, 1, 0, wall_phi);
    sol.add_wall(body.xmax, 0, -1, 0, wall_phi);
    sol.set_frame_motion(sc.container.table_x);
  }
  sol.set_gravity(0, -sc.gravity.g);

  // receivers (the surface particle nearest each point)
  receiver_history& rh = res.receivers;
  std::vector<std::size_t> ridx;  // receiver particle identities
  std::vector<receiver_point> rpts;
  auto pidx = [&](std::size_t r) { return std::size_t(m.index_of_id[ridx[r]]); };
  std::size_t collapse_r = std::size_t(-1);
  for (std::size_t r = 0; r < sc.receivers.size(); ++r) {
    const receiver_spec& rs = sc.receivers[r];
    const std::int32_t pid = nearest_surface_particle(m, rs.x, rs.y);
    const std::size_t i = std::size_t(m.index_of_id[std::size_t(pid)]);
    rh.names.push_back(rs.name);
    rh.at.push_back({m.x0[i], m.y0[i]});
    rh.particle.push_back(std::size_t(pid));
    ridx.push_back(std::size_t(pid));  // identities: the solver may re-sort the particles
    rpts.push_back({rs.name, m.x0[i], m.y0[i]});
    if (rs.name == sc.collapse.receiver) collapse_r = r;
  }
  const std::size_t R = ridx.size();

  // result files
  std::unique_ptr<result_writer> out;
  std::vector<std::size_t> real;  // storage index of each real particle, in identity order
  std::vector<std::int32_t> pos_of(m.stride, -1);  // storage index -> position in `real`
  auto index_real = [&] {  // again after every re-sort of the particles
    real.clear();
    std::fill(pos_of.begin(), pos_of.end(), -1);
    for (std::size_t pid = 0; pid < m.index_of_id.size(); ++pid)
      if (m.index_of_id[pid] >= 0) {
        pos_of[std::size_t(m.index_of_id[pid])] = std::int32_t(real.size());
        real.push_back(std::size_t(m.index_of_id[pid]));
      }
  };
  index_real();
  if (!opt.out.empty())
    out = open_result_writer(sc, opt, m, res.kernels, ex.concurrency(), dt, res.limit.dt_limit, rpts,
                             real);
  std::vector<double> f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy;
  std::vector<double> sxx(m.n), syy(m.n), sxy(m.n);
  std::vector<std::int32_t> f_broken;
  auto snapshot = [&](double t) {
    if (!out) return;
    index_real();
    failure_pressure_pass<Real>(opt.kernels, m.neighbours(), sol.bonds(), m.material_data(),
                                m.state(), m.coeffs(), m.p.data(), 0, m.stride);
    sxx.resize(m.n);
    syy.resize(m.n);
    sxy.resize(m.n);
    sol.virial_stress(sxx.data(), syy.data(), sxy.data());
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
    f_broken.clear();
    for (auto [i, j] : sol.broken_pairs()) {
      f_broken.push_back(pos_of[std::size_t(i)]);
      f_broken.push_back(pos_of[std::size_t(j)]);
    }
    snapshot_fields f{f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy, f_broken, true};
    out->add_snapshot(t, f);
  };

  const bool tty = isatty(2) != 0;
  res.setup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  if (opt.progress)
    std::fprintf(stderr,
                 "mpsquake run: %s: %zu particles (%zu rigid table particles; %s, %s kernels, %u "
                 "threads), failure %s, damping %s, gravity %.4g m/s2\n  %s\n  dt = %.6g s (%.3f "
                 "of dt_limit %.6g s); setup %.1f s\n",
                 sc.name.c_str(), res.particles, table_particles,
                 sizeof(Real) == 8 ? "double" : "float", res.kernels.c_str(), ex.concurrency(),
                 sc.failure.enabled ? "on" : "off", res.damped ? "on" : "off", sc.gravity.g,
                 res.limit.report().c_str(), dt, dt / res.limit.dt_limit, res.limit.dt_limit,
                 res.setup_seconds);

  auto static_stage = [&] {
    // 1. the static state under gravity
    if (sc.gravity.g > 0) {
      double vs = std::numeric_limits<double>::infinity();
      for (const material& mt : sc.lattice.materials) vs = std::min(vs, mt.vs());
      const double H = body.ymax - body.ymin;
      const double w0 = std::numbers::pi * vs / (2 * H);  // the body's first shear mode
      const double alpha = 2 * w0;                         // critical for it
      const double t_min = 2 * (2 * std::numbers::pi / w0);
      auto last = std::chrono::steady_clock::now();
      const auto ts = last;
      const double took = sol.relax(alpha, t_min, sc.gravity.static_max_s, sc.gravity.static_tolerance,
                                    [&](double t, double ratio) {
                                      if (!opt.progress) return;
                                      const auto now = std::chrono::steady_clock::now();
                                      if (std::chrono::duration<double>(now - last).count() <
                                          opt.progress_interval)
                                        return;
                                      last = now;
                                      std::fprintf(stderr,
                                                   "%s  static stage: t = %.3f s  kinetic/work = "
                                                   "%.2e (target %.1e)  broken %lld%s",
                                                   tty ? "\r" : "", t, ratio, sc.gravity.static_tolerance,
                                                   (long long)sol.stats().broken, tty ? "   " : "\n");
                                      std::fflush(stderr);
                                    });
      res.static_time = took;
      res.static_broken = sol.stats().broken;
      if (opt.progress)
        std::fprintf(stderr,
                     "%s  static stage done: %.3f s simulated (damping %.3g 1/s) in %.1f s; %lld bonds "
                     "broken, %lld slipping, %lld contacts\n",
                     tty ? "\n" : "", took, alpha,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count(),
                     (long long)sol.stats().broken, (long long)sol.stats().slipping,
                     (long long)sol.stats().contacts);
    }


  };
  // 2. shaking (t = 0 from here), in the table's frame
  const std::shared_ptr<const motion> table = container ? sc.container.table_x : nullptr;
  std::vector<double> u_static(2 * R);
  auto capture_static = [&] {
    const auto st = m.state();
    for (std::size_t r = 0; r < R; ++r) {
      u_static[2 * r] = double(st.ux[pidx(r)]);
      u_static[2 * r + 1] = double(st.uy[pidx(r)]);
    }
  };
  collapse_report& rep = res.collapse;
  rep.threshold = sc.collapse.threshold_m;
  rep.receiver = sc.collapse.receiver;
  std::vector<std::size_t> stage_step;
  for (double te : sc.collapse.stage_end_s) stage_step.push_back(std::size_t(std::llround(te / dt)));
  std::size_t next_stage = 0;

  const std::size_t total_steps = std::size_t(std::llround(sc.duration / dt));
  const std::size_t snap_every =
      sc.snapshot_dt > 0 ? std::max<std::size_t>(1, std::size_t(std::llround(sc.snapshot_dt / dt)))
                         : 0;
  std::vector<double> vb(2 * R), acc(2 * R), vel(2 * R), disp(2 * R);
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  bool interrupted = false;
  std::size_t n = 0;
  auto record_broken = [&] {
    res.broken_midpoints.clear();
    for (auto [i, j] : sol.broken_pairs())
      res.broken_midpoints.push_back({0.5 * (m.x0[std::size_t(i)] + m.x0[std::size_t(j)]),
                                      0.5 * (m.y0[std::size_t(i)] + m.y0[std::size_t(j)])});
  };
  auto stage_wall = std::chrono::steady_clock::now();
  std::size_t stage_first = 0;
  failure_timings stage_t0 = sol.timings();
  auto stage_report = [&](std::size_t step) {
    // the end of stage next_stage + 1 (at step `step`)
    const auto now = std::chrono::steady_clock::now();
    const double swall = std::chrono::duration<double>(now - stage_wall).count();
    const failure_timings& tt = sol.timings();
    const double ttot = tt.total() - stage_t0.total();
    const double tcon = (tt.contacts - stage_t0.contacts) + (tt.candidates - stage_t0.candidates);
    rep.particle_steps_per_second.push_back(
        swall > 0 ? double(step - stage_first) * double(res.particles) / swall : 0);
    rep.contact_share.push_back(ttot > 0 ? tcon / ttot : 0);
    const auto st = m.state();
    const std::size_t k = next_stage;
    rep.stage.push_back(std::int32_t(k + 1));
    rep.amplitude.push_back(k < sc.collapse.stage_amplitude.size() ? sc.collapse.stage_amplitude[k] : 0);
    rep.t_end.push_back(double(step) * dt);
    double dux = 0, duy = 0;
    if (collapse_r < R) {
      dux = double(st.ux[pidx(collapse_r)]) - u_static[2 * collapse_r];
      duy = double(st.uy[pidx(collapse_r)]) - u_static[2 * collapse_r + 1];
    }
    rep.slope_top_ux.push_back(dux);
    rep.slope_top_uy.push_back(duy);
    rep.slipping.push_back(sol.stats().slipping);
    rep.broken.push_back(sol.stats().broken);
    rep.contacts.push_back(sol.stats().contacts);
    rep.snapshot.push_back(out ? std::int32_t(out->snapshots()) : -1);
    if (rep.collapse_stage == 0 && collapse_r < R && std::abs(dux) > rep.threshold) {
      rep.collapse_stage = std::int32_t(k + 1);
      record_broken();
    }
    snapshot(double(step) * dt);
    if (out) out->write_collapse(rep);
    if (opt.progress)
      std::fprintf(stderr,
                   "%s  stage %zu (%.0f gal) ends at t = %.2f s: slope top %+.4f m (x), %+.4f m "
                   "(y) relative to the table; %lld bonds slipping, %lld broken, %lld contacts; "
                   "%.3g particle-steps/s, contacts %.1f %% of the step%s\n",
                   tty ? "\n" : "", k + 1, rep.amplitude.back() * 100, rep.t_end.back(), dux, duy,
                   (long long)rep.slipping.back(), (long long)rep.broken.back(),
                   (long long)rep.contacts.back(), rep.particle_steps_per_second.back(),
                   100 * rep.contact_share.back(),
                   rep.collapse_stage == std::int32_t(k + 1) ? "  <- COLLAPSE" : "");
    ++next_stage;
    stage_first = step;
    stage_t0 = sol.timings();
    stage_wall = std::chrono::steady_clock::now();
  };
  try {
    static_stage();
    capture_static();
    for (; n <= total_steps; ++n) {
      if (opt.stop && opt.stop->load(std::memory_order_relaxed)) {
        interrupted = true;
        break;
      }
      while (next_stage < stage_step.size() && stage_step[next_stage] == n) stage_report(n);
      const bool sample = n % std::size_t(per_sample) == 0;
      const bool stage_snap = !rep.snapshot.empty() && rep.t_end.back() == double(n) * dt;
      if (snap_every && n % snap_every == 0 && !stage_snap) snapshot(double(n) * dt);
      if (n == total_steps && !sample) break;
      const double tn = double(n) * dt;
      if (sample) {
        const auto st = m.state();
        for (std::size_t r = 0; r < R; ++r) {
          vb[2 * r] = double(m.vx[pidx(r)]);
          vb[2 * r + 1] = double(m.vy[pidx(r)]);
          disp[2 * r] = double(st.ux[pidx(r)]) + (table ? table->displacement(tn) : 0.0);
          disp[2 * r + 1] = double(st.uy[pidx(r)]);
        }
      }
      sol.step();
      if (sample) {
        const double at = table ? table->acceleration(tn) : 0.0;
        const double vt = table ? table->velocity(tn) : 0.0;
        for (std::size_t r = 0; r < R; ++r) {
          const double vx = double(m.vx[pidx(r)]), vy = double(m.vy[pidx(r)]);
          acc[2 * r] = (vx - vb[2 * r]) / dt + at;  // absolute: relative + table
          acc[2 * r + 1] = (vy - vb[2 * r + 1]) / dt;
          vel[2 * r] = 0.5 * (vx + vb[2 * r]) + vt;
          vel[2 * r + 1] = 0.5 * (vy + vb[2 * r + 1]);
        }
        rh.t.push_back(tn);
        rh.acc.insert(rh.acc.end(), acc.begin(), acc.end());
        rh.vel.insert(rh.vel.end(), vel.begin(), vel.end());
        rh.disp.insert(rh.disp.end(), disp.begin(), disp.end());
        if (out) out->add_sample(tn, acc, vel, disp);
      }
      if (opt.progress) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last).count() >= opt.progress_interval) {
          last = now;
          const double wall = std::chrono::duration<double>(now - t0).count();
          const double rate = double(n + 1) * double(res.particles) / wall;
          const double left = wall * double(total_steps - n) / double(n + 1);
          std::fprintf(stderr,
                       "%s  step %zu/%zu  t = %.3f/%.3f s  %.3g particle-steps/s  %s left  broken "
                       "%lld  slipping %lld  contacts %lld%s",
                       tty ? "\r" : "", n + 1, total_steps, double(n + 1) * dt, sc.duration, rate,
                       fmt_time(left).c_str(), (long long)sol.stats().broken,
                       (long long)sol.stats().slipping, (long long)sol.stats().contacts,
                       tty ? "   " : "\n");
          std::fflush(stderr);
        }
      }
    }
  } catch (const instability_error& e) {
    // everything up to here stays readable: the state as it is, then stop
    res.unstable = e.what();
    interrupted = true;
    snapshot(sol.time());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.stats.steps = sol.steps();
  res.stats.simulated_time = sol.time();
  res.stats.wall_seconds = wall;
  res.stats.particle_steps_per_second =
      wall > 0 ? double(sol.steps()) * double(res.particles) / wall : 0;
  res.stats.completed = !interrupted;
  if (rep.collapse_stage == 0) record_broken();
  res.broken = sol.stats().broken;
  res.contacts = sol.stats().contacts;
  res.contacts_formed = sol.stats().contacts_formed;
  if (opt.progress)
    std::fprintf(stderr,
                 "%s  %s after %zu steps (t = %.4g s) in %.2f s: %.3g particle-steps/s; %lld bonds "
                 "broken, %lld contacts formed%s\n",
                 tty ? "\n" : "", interrupted ? "stopped" : "done", sol.steps(), sol.time(), wall,
                 res.stats.particle_steps_per_second, (long long)res.broken,
                 (long long)res.contacts_formed,
                 rep.collapse_stage ? (", collapse in stage " + std::to_string(rep.collapse_stage)).c_str()
                                    : (rep.stage.empty() ? "" : ", no collapse"));
  if (out) out->finish(res.stats);
  if (!res.unstable.empty()) throw instability_error(res.unstable);
  return res;
}

template run_result run_failure_typed<float>(const scene&, const run_options&);
template run_result run_failure_typed<double>(const scene&, const run_options&);

}  // namespace mpsquake::detail
