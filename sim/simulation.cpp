// sim/simulation.cpp: the simulation object and its run loop (see
// mpsquake/sim/simulation.hpp). The loop is written once for every scene;
// what differs between the elastic stepper and the one with failure sits in
// the two stepper adapters of sim/steppers.hpp (build, step, snapshot
// fields, counts).
#include "mpsquake/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <unistd.h>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/failure_solver.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "mpsquake/solver.hpp"
#include "run_internal.hpp"
#include "simulation_impl.hpp"
#include "receiver_set.hpp"
#include "steppers.hpp"

namespace mpsquake {

namespace {

using detail::clock_type;
using detail::elastic_stepper;
using detail::failure_stepper;
using detail::since;
using detail::stepper_counts;

template <class Real, class Stepper>
struct typed_impl final : simulation::impl {
  Stepper st;
  model<Real>& m;
  std::size_t collapse_r = std::size_t(-1);
  // the receivers (their particles' identities: a scene with failure may
  // re-sort the particles) and their records
  detail::receiver_set<Real> rec;
  std::vector<double> u_static;    // the receivers' particles' u in the static state
  // snapshots
  std::vector<std::size_t> real;    ///< storage index of each real particle, in identity order
  std::vector<std::int32_t> pos_of; ///< storage index -> position in `real`
  std::vector<double> f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy, sxx, syy, sxy;
  std::vector<std::int32_t> f_broken;
  // stages
  std::vector<std::size_t> stage_step;
  std::size_t next_stage = 0, stage_first = 0;
  clock_type::time_point stage_wall;
  failure_timings stage_t0{};

  static constexpr bool failure = std::is_same_v<Stepper, failure_stepper<Real>>;
  static model<Real>& model_of(Stepper& s) {
    if constexpr (failure) return s.body.m;
    else return s.m;
  }

  typed_impl(const scene& s, const simulation_options& o) : impl(s, o), m(model_of(st)) {
    const auto t_setup = clock_type::now();
    // what the run will cost, before anything is built
    const run_estimate guess = estimate_run(sc);
    if (opt.progress) std::fprintf(stderr, "mpsquake run: %s: %s\n", sc.name.c_str(), guess.describe().c_str());
    if (opt.check_limits) check_fits(guess, sc, machine_limits({}));
    if (opt.host) {
      ex = opt.host;
    } else {
      own_ex = std::make_unique<tbb_executor>(opt.threads);
      ex = own_ex.get();
    }
    res.kernels = std::string(isa_name(opt.kernels));
    per_sample = std::size_t(st.build(sc, res, *ex, opt));
    res.particles = m.particles();
    res.damped = m.damped();
    total = std::size_t(std::llround(sc.duration / res.dt));
    snap_every = sc.snapshot_dt > 0
                     ? std::max<std::size_t>(1, std::size_t(std::llround(sc.snapshot_dt / res.dt)))
                     : 0;
    receiver_history& rh = res.receivers;
    for (std::size_t r = 0; r < sc.receivers.size(); ++r) {
      const receiver_spec& rs = sc.receivers[r];
      std::int32_t pid = -1;
      try {
        pid = nearest_surface_particle(m, rs.x, rs.y);
      } catch (const std::invalid_argument& e) {  // name the file and the key
        throw scene_error((sc.path.empty() ? sc.name : sc.path.string()) + ": receivers[" +
                          std::to_string(r) + "] '" + rs.name + "': " + e.what());
      }
      const std::size_t i = std::size_t(m.index_of_id[std::size_t(pid)]);
      rh.names.push_back(rs.name);
      rh.at.push_back({m.x0[i], m.y0[i]});
      rh.particle.push_back(std::size_t(pid));
      rec.rid.push_back(pid);
      if (rs.name == sc.collapse.receiver) collapse_r = r;
    }
    const std::size_t R = rec.size();
    if (sc.container.enabled) rec.table = sc.container.table_x;
    res.receivers.filter = rec.set_up(sc, m, per_sample, res.dt);
    u_static.assign(2 * R, 0);
    collapse_report& rep = res.collapse;
    rep.threshold = sc.collapse.threshold_m;
    rep.receiver = sc.collapse.receiver;
    for (double te : sc.collapse.stage_end_s) stage_step.push_back(std::size_t(std::llround(te / res.dt)));
    index_real();
    res.setup_seconds = since(t_setup);
    if (opt.progress) print_setup();
  }

  std::size_t pidx(std::size_t r) const { return rec.pidx(r); }
  double solver_time() const override { return st.solver_time(); }
  std::size_t solver_steps() const override { return st.solver_steps(); }

  void index_real() {  // again after every re-sort of the particles
    real.clear();
    pos_of.assign(m.stride, -1);
    for (std::size_t pid = 0; pid < m.index_of_id.size(); ++pid)
      if (m.index_of_id[pid] >= 0) {
        pos_of[std::size_t(m.index_of_id[pid])] = std::int32_t(real.size());
        real.push_back(std::size_t(m.index_of_id[pid]));
      }
  }

  void print_setup() const {
    const char* prec = sizeof(Real) == 8 ? "double" : "float";
    if constexpr (failure)
      std::fprintf(stderr,
                   "mpsquake run: %s: %zu particles (%zu rigid %s particles; %s, %s kernels, %u "
                   "threads), failure %s, damping %s, gravity %.4g m/s2\n  %s\n  dt = %.6g s (%.3f "
                   "of dt_limit %.6g s); setup %.1f s\n",
                   sc.name.c_str(), res.particles, res.boundary_particles,
                   sc.biaxial.enabled ? "platen" : "table", prec, res.kernels.c_str(),
                   ex->concurrency(), sc.failure.enabled ? "on" : "off", res.damped ? "on" : "off",
                   sc.gravity.g, res.limit.report().c_str(), res.dt, res.dt / res.limit.dt_limit,
                   res.limit.dt_limit, res.setup_seconds);
    else
      std::fprintf(stderr,
                   "mpsquake run: %s: %zu particles (%s, %s kernels, %u threads), %zu boundary "
                   "particles, damping %s\n  %s\n  dt = %.6g s (%.3f of dt_limit %.6g s), %zu steps "
                   "for %.3g s; setup %.1f s (particles %.1f s, step estimate %.1f s)\n",
                   sc.name.c_str(), res.particles, prec, res.kernels.c_str(), ex->concurrency(),
                   res.boundary_particles, res.damped ? "on" : "off", res.limit.report().c_str(),
                   res.dt, res.dt / res.limit.dt_limit, res.limit.dt_limit, total, sc.duration,
                   res.setup_seconds, res.lattice_seconds, res.dt_seconds);
    run_estimate e = estimate_run(sc, res.dt);
    e.particles = double(res.particles);
    e.particle_steps = e.steps * e.particles;
    std::fprintf(stderr, "  %s\n", e.describe().c_str());
  }

  void attach_output(std::shared_ptr<result_folder> dir) override {
    if (!attachable)
      throw std::logic_error("simulation::attach_output after the first step (of the run or since restore)");
    std::vector<receiver_point> rpts;
    for (std::size_t r = 0; r < rec.size(); ++r)
      rpts.push_back({res.receivers.names[r], res.receivers.at[r].x, res.receivers.at[r].y});
    index_real();
    if constexpr (failure) st.out_dir = dir->path();  // biaxial.csv
    out = detail::open_result_writer(sc, std::move(dir), m, res.kernels, ex->concurrency(), res.dt,
                                     res.limit.dt_limit, rpts, real, res.receivers.filter);
  }

  particle_state_view particles() const override {
    particle_state_view v;
    v.n = m.n;
    v.id = m.id.data();
    v.material = m.mat.data();
    v.x0 = m.x0.data();
    v.y0 = m.y0.data();
    const auto s = m.state();
    if constexpr (sizeof(Real) == 8) {
      v.ux = s.ux; v.uy = s.uy; v.theta = s.th; v.vx = m.vx.data(); v.vy = m.vy.data();
    } else {
      v.single = true;
      v.ux_f = s.ux; v.uy_f = s.uy; v.theta_f = s.th; v.vx_f = m.vx.data(); v.vy_f = m.vy.data();
    }
    return v;
  }

  void add_force_impulse(std::span<const double> fx, std::span<const double> fy) override {
    if (fx.size() != m.n || fy.size() != m.n)
      throw std::invalid_argument("simulation::add_force_impulse: expected " + std::to_string(m.n) +
                                  " forces (one per particle) in fx and fy, got " +
                                  std::to_string(fx.size()) + " and " + std::to_string(fy.size()));
    const Real dt = Real(res.dt);
    for (std::size_t i = 0; i < m.n; ++i) {
      if (m.inv_m[i] == 0) continue;
      m.vx[i] += dt * Real(fx[i]) * m.inv_m[i];
      m.vy[i] += dt * Real(fy[i]) * m.inv_m[i];
    }
  }

  void snapshot(double t) {
    if (!out) return;
    index_real();
    sxx.resize(m.n);
    syy.resize(m.n);
    sxy.resize(m.n);
    st.stress(opt.kernels, sxx, syy, sxy);
    for (auto* a : {&f_ux, &f_uy, &f_vx, &f_vy, &f_th, &f_p, &f_sxx, &f_syy, &f_sxy}) a->clear();
    const auto s = m.state();
    for (std::size_t i : real) {
      f_ux.push_back(double(s.ux[i]));
      f_uy.push_back(double(s.uy[i]));
      f_vx.push_back(double(m.vx[i]));
      f_vy.push_back(double(m.vy[i]));
      f_th.push_back(double(s.th[i]));
      f_p.push_back(double(m.p[i]));
      f_sxx.push_back(sxx[i]);
      f_syy.push_back(syy[i]);
      f_sxy.push_back(sxy[i]);
    }
    f_broken.clear();
    for (auto [i, j] : st.broken_pairs()) {
      f_broken.push_back(pos_of[std::size_t(i)]);
      f_broken.push_back(pos_of[std::size_t(j)]);
    }
    snapshot_fields f{f_ux, f_uy, f_vx, f_vy, f_th, f_p, f_sxx, f_syy, f_sxy, f_broken, failure};
    out->add_snapshot(t, f);
  }

  // The static state under gravity (scenes with failure and gravity).
  // Returns false if stopped.
  bool static_stage() {
    if constexpr (failure) {
      if (sc.gravity.g > 0) {
        double vs = std::numeric_limits<double>::infinity();
        for (const material& mt : sc.lattice.materials) vs = std::min(vs, mt.vs());
        const double H = st.body.ymax - st.body.ymin;
        const double w0 = std::numbers::pi * vs / (2 * H);  // the body's first shear mode
        const double alpha = 2 * w0;                         // critical for it
        const double t_min = 2 * (2 * std::numbers::pi / w0);
        auto plast = clock_type::now();
        const auto ts = plast;
        bool stopped = false;
        const double took = st.sol->relax(
            alpha, t_min, sc.gravity.static_max_s, sc.gravity.static_tolerance,
            [&](double t, double ratio) {
              if (stop_requested()) {
                stopped = true;
                return false;
              }
              if (!opt.progress) return true;
              const auto now = clock_type::now();
              if (std::chrono::duration<double>(now - plast).count() < opt.progress_interval)
                return true;
              plast = now;
              std::fprintf(stderr,
                           "%s  static stage: t = %.3f s  kinetic/work = %.2e (target %.1e)  "
                           "broken %lld%s",
                           tty ? "\r" : "", t, ratio, sc.gravity.static_tolerance,
                           (long long)st.sol->stats().broken, tty ? "   " : "\n");
              std::fflush(stderr);
              return true;
            });
        res.static_time = took;
        res.static_broken = st.sol->stats().broken;
        if (opt.progress)
          std::fprintf(stderr,
                       "%s  static stage %s: %.3f s simulated (damping %.3g 1/s) in %.1f s; %lld "
                       "bonds broken, %lld slipping, %lld contacts\n",
                       tty ? "\n" : "", stopped ? "stopped" : "done", took, alpha, since(ts),
                       (long long)st.sol->stats().broken, (long long)st.sol->stats().slipping,
                       (long long)st.sol->stats().contacts);
        if (stopped) return false;
      }
    }
    const auto s = m.state();
    for (std::size_t r = 0; r < rec.size(); ++r) {
      u_static[2 * r] = double(s.ux[pidx(r)]);
      u_static[2 * r + 1] = double(s.uy[pidx(r)]);
    }
    return true;
  }

  void record_broken() {
    res.broken_midpoints.clear();
    for (auto [i, j] : st.broken_pairs())
      res.broken_midpoints.push_back({0.5 * (m.x0[std::size_t(i)] + m.x0[std::size_t(j)]),
                                      0.5 * (m.y0[std::size_t(i)] + m.y0[std::size_t(j)])});
  }

  failure_timings timings() const {
    if constexpr (failure) return st.sol->timings();
    else return {};
  }

  // The end of stage next_stage + 1, at step `step`.
  void stage_report(std::size_t step) {
    collapse_report& rep = res.collapse;
    const double swall = since(stage_wall);
    const failure_timings tt = timings();
    const double ttot = tt.total() - stage_t0.total();
    const double tcon = (tt.contacts - stage_t0.contacts) + (tt.candidates - stage_t0.candidates);
    rep.particle_steps_per_second.push_back(
        swall > 0 ? double(step - stage_first) * double(res.particles) / swall : 0);
    rep.contact_share.push_back(ttot > 0 ? tcon / ttot : 0);
    const auto s = m.state();
    const std::size_t k = next_stage;
    rep.stage.push_back(std::int32_t(k + 1));
    rep.amplitude.push_back(k < sc.collapse.stage_amplitude.size() ? sc.collapse.stage_amplitude[k] : 0);
    rep.t_end.push_back(double(step) * res.dt);
    const std::size_t R = rec.size();
    double dux = 0, duy = 0;
    if (collapse_r < R) {
      dux = double(s.ux[pidx(collapse_r)]) - u_static[2 * collapse_r];
      duy = double(s.uy[pidx(collapse_r)]) - u_static[2 * collapse_r + 1];
    }
    const stepper_counts c = st.counts();
    rep.slope_top_ux.push_back(dux);
    rep.slope_top_uy.push_back(duy);
    rep.slipping.push_back(c.slipping);
    rep.broken.push_back(c.broken);
    rep.contacts.push_back(c.contacts);
    rep.snapshot.push_back(out ? std::int32_t(out->snapshots()) : -1);
    if (rep.collapse_stage == 0 && collapse_r < R && std::abs(dux) > rep.threshold) {
      rep.collapse_stage = std::int32_t(k + 1);
      record_broken();
    }
    snapshot(double(step) * res.dt);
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
    stage_t0 = timings();
    stage_wall = clock_type::now();
  }

  // the sink of the receivers' samples
  void record(double t, std::span<const double> a, std::span<const double> v, std::span<const double> d) {
    receiver_history& rh = res.receivers;
    rh.t.push_back(t);
    rh.acc.insert(rh.acc.end(), a.begin(), a.end());
    rh.vel.insert(rh.vel.end(), v.begin(), v.end());
    rh.disp.insert(rh.disp.end(), d.begin(), d.end());
    if (out) out->add_sample(t, a, v, d);
  }
  auto sink() {
    return [this](double t, std::span<const double> a, std::span<const double> v,
                  std::span<const double> d) { record(t, a, v, d); };
  }

  void progress_line() {
    const auto now = clock_type::now();
    if (std::chrono::duration<double>(now - last).count() < opt.progress_interval) return;
    last = now;
    const double wall = std::chrono::duration<double>(now - t0).count();
    const double rate = double(n + 1) * double(res.particles) / wall;
    const double left = wall * double(total - n) / double(n + 1);
    const double dt = res.dt;
    if constexpr (failure) {
      const stepper_counts c = st.counts();
      std::fprintf(stderr,
                   "%s  step %zu/%zu  t = %.3f/%.3f s  %.3g particle-steps/s  %s left  broken "
                   "%lld  slipping %lld  contacts %lld%s",
                   tty ? "\r" : "", n + 1, total, double(n + 1) * dt, sc.duration, rate,
                   detail::fmt_time(left).c_str(), (long long)c.broken, (long long)c.slipping,
                   (long long)c.contacts, tty ? "   " : "\n");
    } else {
      std::fprintf(stderr, "%s  step %zu/%zu  t = %.3f/%.3f s  %.3g particle-steps/s  %s left%s",
                   tty ? "\r" : "", n + 1, total, double(n + 1) * dt, sc.duration, rate,
                   detail::fmt_time(left).c_str(), tty ? "   " : "\n");
    }
    std::fflush(stderr);
  }

  void end_run(bool stopped) {
    over = true;
    interrupted = stopped;
    rec.flush(sink());  // the filter's last samples: the part of their window that exists
    const stepper_counts c = st.counts();
    if (res.collapse.collapse_stage == 0) record_broken();
    res.broken = c.broken;
    res.contacts = c.contacts;
    res.contacts_formed = c.contacts_formed;
    if constexpr (failure) st.finish(res, opt.progress);
  }

  // One pass of the loop: false when the run is over.
  bool loop_once() {
    if (stop_requested()) {
      end_run(true);
      return false;
    }
    if constexpr (failure)
      if (st.done()) {  // a biaxial test past its peak
        end_run(false);
        return false;
      }
    const double dt = res.dt;
    while (next_stage < stage_step.size() && stage_step[next_stage] == n) stage_report(n);
    const bool sample = n % per_sample == 0;
    const bool stage_snap = !res.collapse.snapshot.empty() && res.collapse.t_end.back() == double(n) * dt;
    // the static state under gravity (t = 0) is always a snapshot: pictures and
    // users measure displacements from it (docs/result-files.md)
    const bool static_snap = n == 0 && failure && sc.gravity.g > 0;
    if (((snap_every && n % snap_every == 0) || static_snap) && !stage_snap) snapshot(double(n) * dt);
    if (n == total && !sample) {
      end_run(false);
      return false;
    }
    const double tn = double(n) * dt;
    if (sample || rec.filt) rec.before(tn);
    st.step();
    rec.after(tn, sample, sink());
    if (opt.progress) progress_line();
    if (++n > total) {
      end_run(false);
      return false;
    }
    return true;
  }

  // Saved states (sim/simulation_state.cpp): the model, the solver, the
  // loop's per-receiver and per-stage state.
  void io_typed(detail::state_archive& a) override {
    if constexpr (failure)
      if (st.biaxial)  // its loading and samples (sim/biaxial_driver.hpp) are not in the archive
        throw std::runtime_error(
            "simulation::save / restore: not implemented for a biaxial scene ([biaxial]): its "
            "loading state and samples are not saved");
    a.section("model");
    detail::io_model(a, m);
    a.section("solver");
    st.sol->io_state(a);
    a.section("receivers");
    std::vector<std::int32_t> ids = rec.rid;
    a.vec(ids);
    if (ids != rec.rid) a.fail("the receivers' particles differ from those of the scene rebuilt here");
    a.vec(u_static);
    rec.io(a);
    a.size(next_stage);
    a.size(stage_first);
    if (a.reading()) {
      if (u_static.size() != 2 * rec.size() || rec.vb.size() != 2 * rec.size() ||
          next_stage > stage_step.size())
        a.fail("the receivers' or stages' state does not fit the scene");
      index_real();  // the particles may have been re-sorted
      t0 = last = stage_wall = clock_type::now();
    }
  }

  void io_wall(detail::state_archive& a) override {
    a.pod(stage_t0);
    if constexpr (failure) {
      failure_timings t = st.sol->timings();
      a.pod(t);
      if (a.reading()) st.sol->set_timings(t);
    }
  }

  bool step(std::size_t count) override {
    if (over) return false;
    auto w0 = clock_type::now();
    attachable = false;
    try {
      if (!started) {
        started = true;
        if (!static_stage()) {
          end_run(true);
          return false;
        }
        static_done = true;
        t0 = last = stage_wall = w0 = clock_type::now();
        stage_t0 = timings();
      }
      for (std::size_t k = 0; k < count; ++k)
        if (!loop_once()) break;
    } catch (const instability_error& e) {
      // everything up to here stays readable: the state as it is, then stop
      res.unstable = e.what();
      end_run(true);
      snapshot(st.solver_time());
    }
    stepping_wall += since(w0);
    return !over;
  }
};

template <class Real>
std::unique_ptr<simulation::impl> make_impl(const scene& sc, const simulation_options& opt) {
  if (sc.failure.enabled || sc.gravity.g > 0 || sc.container.enabled || sc.biaxial.enabled)
    return std::make_unique<typed_impl<Real, failure_stepper<Real>>>(sc, opt);
  return std::make_unique<typed_impl<Real, elastic_stepper<Real>>>(sc, opt);
}

}  // namespace

simulation::simulation(const scene& sc, const simulation_options& opt) {
  if (sc.precision == "double")
    p_ = make_impl<double>(sc, opt);
  else if (sc.precision == "float")
    p_ = make_impl<float>(sc, opt);
  else
    throw std::invalid_argument("precision: expected \"double\" or \"float\", got \"" + sc.precision +
                                "\"");
}
simulation::~simulation() {
  if (p_) {
    try {
      p_->finish();
    } catch (...) {  // a destructor does not throw: the files say "interrupted"
    }
  }
}
simulation::simulation(simulation&&) noexcept = default;
simulation& simulation::operator=(simulation&&) noexcept = default;

void simulation::attach_output(const std::filesystem::path& dir) {
  if (!p_->attachable)  // before the directory is taken: nothing is created
    throw std::logic_error("simulation::attach_output after the first step (of the run or since restore)");
  p_->attach_output(result_folder::acquire(dir, false));
}
void simulation::attach_output(std::shared_ptr<result_folder> folder) {
  if (!folder) throw std::invalid_argument("simulation::attach_output: no result folder");
  p_->attach_output(std::move(folder));
}
bool simulation::step(std::size_t count) { return p_->step(count); }
bool simulation::run_until(double t) {
  if (t >= duration()) {
    while (p_->step(std::numeric_limits<std::size_t>::max())) {
    }
    return false;
  }
  // the loop's step n is at t = n dt
  const double k = std::ceil(t / p_->res.dt - 1e-9);
  if (k > double(p_->n)) p_->step(std::size_t(k) - p_->n);
  return !p_->over;
}
void simulation::finish() { p_->finish(); }
void simulation::request_stop() noexcept { p_->stop.store(true, std::memory_order_relaxed); }
double simulation::time() const noexcept { return double(p_->n) * p_->res.dt; }
std::size_t simulation::steps() const noexcept { return p_->n; }
std::size_t simulation::total_steps() const noexcept { return p_->total; }
double simulation::dt() const noexcept { return p_->res.dt; }
double simulation::duration() const noexcept { return p_->sc.duration; }
bool simulation::over() const noexcept { return p_->over; }
bool simulation::completed() const noexcept { return p_->over && !p_->interrupted; }
const std::string& simulation::unstable() const noexcept { return p_->res.unstable; }
particle_state_view simulation::particles() const { return p_->particles(); }
void simulation::add_force_impulse(std::span<const double> fx, std::span<const double> fy) {
  p_->add_force_impulse(fx, fy);
}
const receiver_history& simulation::receivers() const noexcept { return p_->res.receivers; }
const collapse_report& simulation::stages() const noexcept { return p_->res.collapse; }
const run_result& simulation::result() const noexcept { return p_->res; }
const scene& simulation::scene_spec() const noexcept { return p_->sc; }

}  // namespace mpsquake
