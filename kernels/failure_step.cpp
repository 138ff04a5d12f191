// kernels/failure_step.cpp: the step of a scene with failure as a table of
// stages (see mpsquake/failure_solver.hpp, docs/step-graph.md) and the
// stages' bodies.
#include "mpsquake/failure_solver.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iterator>

namespace mpsquake {

namespace {
using sweep_clock = std::chrono::steady_clock;
inline std::int64_t sweep_ns(sweep_clock::time_point a, sweep_clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count();
}
struct lap_timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double& acc;
  explicit lap_timer(double& a) : acc(a) {}
  ~lap_timer() { acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};
}  // namespace

// The step's two tables. Dependencies follow from reads and writes
// (step_table.hpp): every stage reads `order`, which the contact list may
// change (a re-sort), so all follow it; counts needs neither integrate nor
// swap and may run beside them. The timers (failure_timings) are not listed:
// each stage adds to its own field; the sweep's close splits the sweep's time.
template <class Real>
std::span<const stage<failure_solver<Real>>> failure_solver<Real>::stages(bool fused) {
  using S = failure_solver;
  using A = failure_array;
  constexpr stage<S> candidates_stage = {
      .name = "contact list: Verlet list when moved > skin/2 (may re-sort); body force at t_n",
      .reads = arrays({A::order, A::state, A::clock, A::bonds, A::walls, A::v}),
      .writes = arrays({A::order, A::candidates, A::walls, A::body_force, A::stats}),
      .once = [](S& s) { s.candidates(); return false; },
      .timer = [](S& s) { return &s.timings_.candidates; }};
  constexpr array_set force_reads =
      arrays({A::order, A::state, A::bonds, A::strength, A::material, A::p, A::body_force, A::g_prev,
              A::candidates, A::contacts, A::open, A::flags});
  constexpr array_set force_writes =
      arrays({A::bonds, A::f, A::g_prev, A::open, A::contacts, A::counts, A::flags, A::sweep_time});
  constexpr stage<S> tail[] = {
      {.name = "walls: plane-wall contact forces (serial)",
       .reads = arrays({A::order, A::state, A::material, A::walls}),
       .writes = arrays({A::f, A::walls, A::stats}),
       .once = [](S& s) { s.walls(); return false; },
       .timer = [](S& s) { return &s.timings_.walls; }},
      {.name = "integrate: leapfrog (damped kernel when damped)",
       .reads = arrays({A::order, A::state, A::material, A::f, A::v, A::damping, A::g_prev, A::clock}),
       .writes = arrays({A::v, A::g_prev, A::next_state}),
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.integrate_chunk(b, e); },
       .timer = [](S& s) { return &s.timings_.integrate; }},
      {.name = "swap: cur ^= 1, t += dt",
       .reads = arrays({A::clock}),
       .writes = arrays({A::clock}),
       .once = [](S& s) { s.swap(); return false; }},
      {.name = "counts: the step's slips, breaks, contacts summed in particle order",
       .reads = arrays({A::order, A::counts, A::contacts}),
       .writes = arrays({A::stats, A::flags}),
       .once = [](S& s) { s.count_step(); return false; },
       .timer = [](S& s) { return &s.timings_.counts; }},
  };
  static constexpr stage<S> fused_table[] = {
      candidates_stage,
      {.name = "fused sweep: pressure, then (lagging by the reach) failure + force and contacts",
       .reads = force_reads,
       .writes = force_writes | arrays({A::p}),
       .once = [](S& s) { return s.sweep_begin(); },
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.sweep_chunk(b, e); }},
      {.name = "sweep strips: failure + force and contacts near the ends of each task",
       .reads = force_reads,
       .writes = force_writes,
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.strips_chunk(b, e); }},
      {.name = "sweep close: the step's flags; the sweep's time split",
       .reads = arrays({A::flags, A::sweep_time}),
       .writes = arrays({A::flags}),
       .once = [](S& s) { s.sweep_close(); return false; }},
      tail[0], tail[1], tail[2], tail[3],
  };
  static constexpr stage<S> pass_table[] = {
      candidates_stage,
      {.name = "pressure: p_i over the intact bonds",
       .reads = arrays({A::order, A::state, A::bonds, A::material}),
       .writes = arrays({A::p}),
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.pressure_chunk(b, e); },
       .timer = [](S& s) { return &s.timings_.pressure; }},
      {.name = "failure + force: break or slip each bond, bond forces, body force",
       .reads = arrays({A::order, A::state, A::bonds, A::strength, A::material, A::p, A::body_force,
                        A::g_prev, A::open}),
       .writes = arrays({A::bonds, A::f, A::g_prev, A::open, A::counts, A::flags}),
       .once = [](S& s) { s.broke_.store(false); return true; },
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.force_chunk(b, e); },
       .timer = [](S& s) { return &s.timings_.force; }},
      {.name = "contacts: form, drop, slide, contact forces",
       .reads = arrays({A::order, A::state, A::bonds, A::strength, A::material, A::f, A::candidates,
                        A::contacts, A::open, A::flags}),
       .writes = arrays({A::f, A::contacts, A::counts, A::flags}),
       .once = [](S& s) { return s.contacts_begin(); },
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.contacts_chunk(b, e); },
       .timer = [](S& s) { return &s.timings_.contacts; }},
      tail[0], tail[1], tail[2], tail[3],
  };
  if (fused) return fused_table;
  return pass_table;
}

template <class Real>
std::span<const char* const> failure_solver<Real>::array_names() {
  static constexpr const char* names[] = {
      "order", "u^n theta^n", "cur t", "Verlet list", "body force", "bond state", "c tan(phi)",
      "mu lambda 1/m 1/I", "p", "f", "open slots", "contacts", "counts", "flags", "sweep clock",
      "walls", "stats", "v", "alpha beta", "g^{n-1}", "u^{n+1} theta^{n+1}"};
  static_assert(std::size(names) == std::size_t(failure_array::next_state) + 1);
  return names;
}

template <class Real>
struct failure_solver<Real>::step_views {
  neighbour_view<Real> nv;
  material_view<Real> mv;
  state_view<Real> sv;
  pair_coeffs<Real> pc;
  bond_state_view<Real> bs;
  strength_view<Real> st;
  force_view<Real> f;
};

template <class Real>
typename failure_solver<Real>::step_views failure_solver<Real>::views_now() {
  return {bonds_.neighbours(m_), m_.material_data(), m_.state(), m_.coeffs(), bonds(), strength(),
          m_.forces()};
}

template <class Real>
void failure_solver<Real>::candidates() {
  rebuild_candidates_if_needed();
  // body force of step n: gravity and the frame's acceleration at t_n
  const double ax = gx_ - (frame_ ? frame_->acceleration(time_) : 0.0);
  const double ay = gy_;
  body_ = {};
  if (ax != 0 || ay != 0 || body_ax_ != 0 || body_ay_ != 0) {
    body_.m = mass_.data();
    body_.ax = Real(ax);
    body_.ay = Real(ay);
    body_.dax = Real(ax - body_ax_);
    body_.day = Real(ay - body_ay_);
  }
  body_ax_ = ax;
  body_ay_ = ay;
}

// The fused sweep (failure_solver_options::fused): a task [b, e) computes
// the forces of [lo, hi), the particles whose neighbours (within the reach L)
// are all its own, as soon as their neighbours' pressures are done; the
// strips [b, lo) and [hi, e) follow in the strips stage, after every pressure. The
// executor splits the same range alike both times (n and grain the same).
namespace {
struct fused_span {
  std::size_t lo, hi;
};
inline fused_span fused_interior(std::size_t b, std::size_t e, std::size_t n, std::size_t L) {
  const std::size_t lo = b == 0 ? 0 : b + L;
  const std::size_t hi = e == n ? e : (e >= L ? e - L : 0);
  if (lo >= hi) return {e, e};  // no interior: all of it in the strips
  return {lo, hi};
}
inline std::size_t lanes_up(std::size_t x) { return (x + max_lanes - 1) / max_lanes * max_lanes; }
inline std::size_t lanes_down(std::size_t x) { return x / max_lanes * max_lanes; }
}  // namespace

template <class Real>
void failure_solver<Real>::force_range(const step_views& v, std::size_t b, std::size_t e,
                                       std::atomic<bool>& broke) {
  if (b >= e) return;
  const auto t0 = sweep_clock::now();
  const Real* p = m_.p.data();
  const force_view<Real> jump =
      m_.damped() ? force_view<Real>{m_.gx_prev.data(), m_.gy_prev.data(), m_.gt_prev.data()}
                  : force_view<Real>{};
  const failure_counts<Real> counts{slipped_.data(), broken_.data()};
  failure_force_pass<Real>(opt_.kernels, v.nv, v.bs, v.st, v.mv, v.sv, v.pc, p, body_, counts, jump,
                           v.f, b, e);
  bool any = false;
  for (std::size_t i = b; i < e; ++i)
    if (broken_[i] != Real(0)) {  // a bond of i broke: its open slots anew
      mark_open_slots(v.nv, v.bs.w, i, open_bits_.data());
      any = true;
    }
  if (any) broke.store(true, std::memory_order_relaxed);  // once per range
  if (!opt_.fused) return;
  const auto t1 = sweep_clock::now();
  sweep_ns_[1].fetch_add(sweep_ns(t0, t1), std::memory_order_relaxed);
  // fused: the contacts of [b, e) next, their bonds' forces done. The pass
  // runs where the contacts pass would run it: everywhere if some slot was open,
  // some contact or candidate existed before the step, and where a bond broke
  // in this step; elsewhere it would only write zero counts (kept zero here)
  if (contacts_on_ || any) {
    const contact_view<Real> cv = contacts();
    contact_pass<Real>(cv, cand_, v.nv, contact_geom(), v.st, v.mv, v.sv, v.pc, v.f, ccounts_.data(),
                       b, e);
  } else if (ccounts_written_) {
    for (std::size_t q = 0; q < 4; ++q)
      std::fill(ccounts_.begin() + long(q * m_.stride + b), ccounts_.begin() + long(q * m_.stride + e), 0);
  }
  sweep_ns_[2].fetch_add(sweep_ns(t1, sweep_clock::now()), std::memory_order_relaxed);
}

template <class Real>
contact_geometry<Real> failure_solver<Real>::contact_geom() const {
  contact_geometry<Real> g;
  g.x0 = m_.x0.data();
  g.y0 = m_.y0.data();
  g.real = real_.data();
  g.fixed = fixed_.data();
  g.open_bits = open_bits_.data();
  g.contact_distance = Real(opt_.contact_distance_over_D * m_.D);
  g.re = Real(m_.re);
  return g;
}

// --- the passes (fused = false)

template <class Real>
void failure_solver<Real>::pressure_chunk(std::size_t b, std::size_t e) {
  const step_views v = views_now();
  failure_pressure_pass<Real>(opt_.kernels, v.nv, v.bs, v.mv, v.sv, v.pc, m_.p.data(), b, e);
}

template <class Real>
void failure_solver<Real>::force_chunk(std::size_t b, std::size_t e) {
  force_range(views_now(), b, e, broke_);
}

// With no contact, no open bond slot and no candidate pair anywhere the
// contact pass has nothing to do (it would only write the zero counts), and
// is skipped: a quiet stage does not pay for its loop.
template <class Real>
bool failure_solver<Real>::contacts_begin() {
  if (broke_.load()) any_open_ = true;
  if (!any_open_ && contact_slots_ == 0 && cand_.j.empty()) {
    if (ccounts_written_) std::fill(ccounts_.begin(), ccounts_.end(), 0);
    ccounts_written_ = false;
    return false;
  }
  ccounts_written_ = true;
  return true;
}

template <class Real>
void failure_solver<Real>::contacts_chunk(std::size_t b, std::size_t e) {
  const step_views v = views_now();
  contact_pass<Real>(contacts(), cand_, v.nv, contact_geom(), v.st, v.mv, v.sv, v.pc, v.f, ccounts_.data(),
                     b, e);
}

// --- the fused sweep (fused = true)

template <class Real>
bool failure_solver<Real>::sweep_begin() {
  sweep_t0_ = sweep_clock::now();
  for (auto& a : sweep_ns_) a.store(0);
  broke_.store(false);
  contacts_on_ = any_open_ || contact_slots_ != 0 || !cand_.j.empty();
  return true;
}

template <class Real>
void failure_solver<Real>::sweep_chunk(std::size_t b, std::size_t e) {
  const isa ki = opt_.kernels;
  const step_views v = views_now();
  Real* p = m_.p.data();
  const std::size_t S = m_.stride;
  const std::size_t L = lanes_up(bonds_.reach), blk = opt_.fused_block;
  const fused_span in = fused_interior(b, e, S, L);
  std::size_t done = in.lo;  // forces done in [in.lo, done)
  for (std::size_t x = b; x < e; x += blk) {
    const std::size_t pe = std::min(e, x + blk);
    const auto t0 = sweep_clock::now();
    failure_pressure_pass<Real>(ki, v.nv, v.bs, v.mv, v.sv, v.pc, p, x, pe);
    sweep_ns_[0].fetch_add(sweep_ns(t0, sweep_clock::now()), std::memory_order_relaxed);
    // the pressures of [b, pe) are done: the forces up to pe - L can follow
    const std::size_t front = pe == e ? in.hi : std::min(in.hi, pe >= L ? lanes_down(pe - L) : 0);
    if (front > done) {
      force_range(v, done, front, broke_);
      done = front;
    }
  }
}

// The sweep's second part: the strips at the ends of each task's range.
template <class Real>
void failure_solver<Real>::strips_chunk(std::size_t b, std::size_t e) {
  const step_views v = views_now();
  const fused_span in = fused_interior(b, e, m_.stride, lanes_up(bonds_.reach));  // as the sweep split it
  force_range(v, b, in.lo, broke_);
  force_range(v, in.hi, e, broke_);
}

// The sweep's wall time is split among pressure, force and contacts in the
// proportion of the time its tasks spent in each (summed over the threads).
template <class Real>
void failure_solver<Real>::sweep_close() {
  if (broke_.load()) any_open_ = true;
  ccounts_written_ = contacts_on_ || broke_.load();
  const double swept = std::chrono::duration<double>(sweep_clock::now() - sweep_t0_).count();
  const double np = double(sweep_ns_[0].load()), nf = double(sweep_ns_[1].load()),
               nc = double(sweep_ns_[2].load()), sum = np + nf + nc;
  if (sum > 0) {
    timings_.pressure += swept * np / sum;
    timings_.force += swept * nf / sum;
    timings_.contacts += swept * nc / sum;
  } else {
    timings_.force += swept;
  }
}

// --- both

template <class Real>
void failure_solver<Real>::walls() {
  if (force_hook_) force_hook_();
  if (walls_.empty()) return;
  const wall_counts c = wall_pass<Real>(walls_, m_.x0.data(), m_.y0.data(), m_.state(), m_.mu.data(),
                                        double(m_.coeffs().k_normal), m_.D, m_.re, m_.forces());
  stats_.wall_contacts = c.contacts;
  stats_.wall_slipping = c.slipping;
}

template <class Real>
void failure_solver<Real>::integrate_chunk(std::size_t b, std::size_t e) {
  const isa ki = opt_.kernels;
  // the integrate kernels with no bond slots (f is complete)
  neighbour_view<Real> none = m_.neighbours();
  none.slots = 0;
  none.lattice_r0x = none.lattice_r0y = none.lattice_inv_r0 = nullptr;
  none.runs = nullptr;
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const force_view<Real> f = m_.forces();
  const Real* p = m_.p.data();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  const step_params<Real> sp{Real(dt_)};
  if (m_.damped())
    pressure_force_integrate_damped_pass<Real>(ki, none, mv, sv, pc, p, f, m_.damping(), vv, out, sp, b, e);
  else
    pressure_force_integrate_pass<Real>(ki, none, mv, sv, pc, p, f, vv, out, sp, {}, b, e);
}

template <class Real>
void failure_solver<Real>::swap() {
  m_.swap_state();
  ++steps_;
  time_ = double(steps_) * dt_;
}

template <class Real>
void failure_solver<Real>::count_step() {
  const std::size_t S = m_.stride;
  // the step's counts (exact integers; each bond and contact has two sides)
  std::int64_t slip2 = 0, brk2 = 0, formed2 = 0, c2 = 0, over = 0;
  for (std::size_t i = 0; i < m_.n; ++i) {
    slip2 += std::int64_t(slipped_[i]);
    brk2 += std::int64_t(broken_[i]);
    formed2 += ccounts_[i];
    over += ccounts_[3 * S + i];
    c2 += ccount_[i];
  }
  stats_.slipping = slip2 / 2;
  stats_.broken += brk2 / 2;
  stats_.contacts_formed += formed2 / 2;
  stats_.contact_overflow += over;
  stats_.contacts = c2 / 2;
  contact_slots_ = c2;
}

template <class Real>
void failure_solver<Real>::step(std::size_t count) {
  for (std::size_t s = 0; s < count; ++s) {
    plan_->run();
    // after the plan: an instability_error reaches the caller directly
    if (opt_.check_interval && steps_ % opt_.check_interval == 0) {
      lap_timer tc(timings_.counts);
      check_state();
    }
  }
}

#define MPSQUAKE_FAILURE_STEP(R)                                                            \
  template std::span<const stage<failure_solver<R>>> failure_solver<R>::stages(bool);      \
  template std::span<const char* const> failure_solver<R>::array_names();                  \
  template void failure_solver<R>::step(std::size_t);
MPSQUAKE_FAILURE_STEP(float)
MPSQUAKE_FAILURE_STEP(double)
#undef MPSQUAKE_FAILURE_STEP

}  // namespace mpsquake
