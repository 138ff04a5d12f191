// kernels/failure_solver.cpp: the step of a scene with failure (see
// mpsquake/failure_solver.hpp).
#include "mpsquake/failure_solver.hpp"

#include "mpsquake/diagnostics.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>
#include <span>
#include <sstream>

namespace mpsquake {

template <class Real>
failure_solver<Real>::failure_solver(model<Real>& m, double dt, const dt_estimate& limit,
                                     executor& ex, failure_solver_options opt)
    : m_(m), ex_(ex), opt_(opt), dt_(dt) {
  check_time_step(dt, limit);
  if (m_.bond_damped())
    throw std::invalid_argument(
        "rayleigh.form = \"bond\": the bond form of the damping is implemented for the elastic "
        "solver only (no failure, gravity or container); use rayleigh.form = \"particle\"");
  if (opt_.grain == 0 || opt_.grain % max_lanes != 0)
    throw std::invalid_argument("failure_solver_options.grain: expected a positive multiple of " +
                                std::to_string(max_lanes));
  if (!isa_available(opt_.kernels))
    throw std::invalid_argument("failure_solver_options.kernels: instruction set not available");
  if (opt_.fused_block == 0 || opt_.fused_block % max_lanes != 0)
    throw std::invalid_argument("failure_solver_options.fused_block: expected a positive multiple of " +
                                std::to_string(max_lanes));
  if (opt_.contact_capacity < 1)
    throw std::invalid_argument("failure_solver_options.contact_capacity: expected >= 1");
  if (!(opt_.skin_over_D > 0))
    throw std::invalid_argument("failure_solver_options.skin_over_D: expected > 0");
  const std::size_t S = m_.stride;
  bonds_ = mpsquake::bond_state<Real>::from_model(m_);
  const neighbour_view<Real> nv = bonds_.neighbours(m_);
  strength_arrays<Real> sa = strength_arrays<Real>::from_model(m_);
  coh_ = std::move(sa.coh);
  tanphi_ = std::move(sa.tanphi);
  // per particle
  mass_.assign(S, Real(0));
  slipped_.assign(S, Real(0));
  broken_.assign(S, Real(0));
  real_.assign(S, 0);
  fixed_.assign(S, 0);
  double vp = 0;
  for (const material& mt : m_.materials) vp = std::max(vp, mt.vp());
  max_speed_ = opt_.max_speed > 0 ? opt_.max_speed : 100 * vp;
  for (std::size_t i = 0; i < m_.n; ++i) {
    real_[i] = 1;
    if (m_.inv_m[i] == Real(0))
      fixed_[i] = 1;
    else
      mass_[i] = Real(1) / m_.inv_m[i];
  }
  compute_open_bits();
  // contacts
  const std::size_t C = std::size_t(opt_.contact_capacity);
  cj_.assign(C * S, -1);
  cr0x_.assign(C * S, Real(0));
  cr0y_.assign(C * S, Real(0));
  cinv_r0_.assign(C * S, Real(0));
  cw_.assign(C * S, Real(0));
  ccount_.assign(S, 0);
  ccounts_.assign(4 * S, 0);
  cand_.start.assign(S + 1, 0);
  if (m_.damped()) {
    // g(u^0) for the stiffness-proportional term of the first step
    const auto mv = m_.material_data();
    const auto sv = m_.state();
    const auto pc = m_.coeffs();
    const auto bs = bonds();
    const auto st = strength();
    const force_view<Real> g{m_.gx_prev.data(), m_.gy_prev.data(), m_.gt_prev.data()};
    const isa ki = opt_.kernels;
    ex_.parallel_for(S, opt_.grain, [&](std::size_t b, std::size_t e) {
      failure_pressure_pass<Real>(ki, nv, bs, mv, sv, pc, m_.p.data(), b, e);
    });
    ex_.parallel_for(S, opt_.grain, [&](std::size_t b, std::size_t e) {
      failure_force_pass<Real>(ki, nv, bs, st, mv, sv, pc, m_.p.data(), {}, {}, {}, g, b, e);
    });
  }
  table_ = std::make_unique<step_table<failure_solver>>(stages(opt_.fused), *this, S, opt_.grain);
  plan_ = ex_.plan(*table_);
}

template <class Real>
failure_solver<Real>::~failure_solver() = default;

template <class Real>
bond_state_view<Real> failure_solver<Real>::bonds() {
  return bonds_.view();
}

template <class Real>
contact_view<Real> failure_solver<Real>::contacts() {
  return {opt_.contact_capacity, m_.stride, cj_.data(),  cr0x_.data(),
          cr0y_.data(),          cinv_r0_.data(), cw_.data(), ccount_.data()};
}

template <class Real>
void failure_solver<Real>::virial_stress(double* sxx, double* syy, double* sxy) {
  mpsquake::virial_stress(m_, bonds_.neighbours(m_), bonds(), contacts(), tanphi_.data(), sxx, syy, sxy);
}

template <class Real>
strength_view<Real> failure_solver<Real>::strength() const {
  return {coh_.data(), tanphi_.data()};
}

template <class Real>
void failure_solver<Real>::unbond(const std::function<bool(std::int32_t, std::int32_t)>& unbonded) {
  const neighbour_view<Real> nvb = bonds_.neighbours(m_);
  for (int k = 0; k < m_.slots; ++k)
    for (std::size_t i = 0; i < m_.n; ++i) {
      const std::size_t off = nvb.at(k, i);
      const std::size_t j = std::size_t(nvb.j[off]);
      if (!real_[i] || j == i || j >= m_.n || !real_[j] || bonds_.w[off] == Real(0)) continue;
      if (unbonded(m_.id[i], m_.id[j])) {
        bonds_.w[off] = bonds_.w_initial[off] = Real(0);
      }
    }
  bonds_.compute_changed(m_);
  compute_open_bits();
}

template <class Real>
void failure_solver<Real>::compute_open_bits() {
  const neighbour_view<Real> nv = bonds_.neighbours(m_);
  open_bits_.assign(std::size_t(open_slot_words(m_.slots)) * m_.stride, 0);
  any_open_ = false;
  for (std::size_t i = 0; i < m_.n; ++i) {
    if (!real_[i]) continue;
    mark_open_slots(nv, bonds_.w.data(), i, open_bits_.data());
    for (int q = 0; q < open_slot_words(m_.slots); ++q)
      any_open_ = any_open_ || open_bits_[std::size_t(q) * m_.stride + i] != 0;
  }
}

template <class Real>
void failure_solver<Real>::disable_failure() {
  for (std::size_t i = 0; i < m_.n; ++i)
    if (real_[i]) coh_[i] = Real(1e30);
}

template <class Real>
void failure_solver<Real>::add_wall(double px, double py, double nx, double ny,
                                    double friction_deg) {
  const double len = std::hypot(nx, ny);
  if (!(len > 0) || !std::isfinite(px) || !std::isfinite(py))
    throw std::invalid_argument("failure_solver::add_wall: expected a finite point and a non-zero normal");
  if (!(friction_deg >= 0 && friction_deg < 90))
    throw std::invalid_argument("failure_solver::add_wall: expected 0 <= friction angle < 90 degrees");
  plane_wall wl;
  wl.px = px;
  wl.py = py;
  wl.nx = nx / len;
  wl.ny = ny / len;
  wl.tanphi = std::tan(friction_deg * std::numbers::pi / 180.0);
  walls_.push_back(std::move(wl));
  have_build_ = false;  // the wall's candidates come with the next build
}

template <class Real>
void failure_solver<Real>::rebuild_candidates_if_needed() {
  const std::size_t n = m_.n;
  auto sv = m_.state();
  const double skin = opt_.skin_over_D * m_.D;
  bool need = !have_build_;
  if (!need) {
    const double lim2 = 0.25 * skin * skin;
    for (std::size_t i = 0; i < n && !need; ++i) {
      if (!real_[i] || fixed_[i]) continue;
      const double dx = double(sv.ux[i]) - double(ux_build_[i]);
      const double dy = double(sv.uy[i]) - double(uy_build_[i]);
      need = dx * dx + dy * dy > lim2;
    }
  }
  if (!need) return;
  // a particle that moved far may be one that went unstable: name it
  check_state();
  if (opt_.resort_over_D > 0) {
    if (ux_sort_.empty()) {
      ux_sort_.assign(sv.ux, sv.ux + m_.stride);
      uy_sort_.assign(sv.uy, sv.uy + m_.stride);
    }
    const double lim2 = std::pow(opt_.resort_over_D * m_.D, 2);
    bool far = false;
    for (std::size_t i = 0; i < n && !far; ++i) {
      const double dx = double(sv.ux[i]) - double(ux_sort_[i]);
      const double dy = double(sv.uy[i]) - double(uy_sort_[i]);
      far = real_[i] && dx * dx + dy * dy > lim2;
    }
    if (far) {
      resort();
      sv = m_.state();  // the arrays moved
    }
  }
  contact_geometry<Real> g;
  g.x0 = m_.x0.data();
  g.y0 = m_.y0.data();
  g.real = real_.data();
  g.fixed = fixed_.data();
  cand_ = build_contact_candidates<Real>(bonds_.neighbours(m_), g, sv, n,
                                         opt_.contact_distance_over_D * m_.D + skin);
  cand_.start.resize(m_.stride + 1, cand_.start.back());
  // wall candidates: movable particles within D/2 + skin of a wall
  for (plane_wall& wl : walls_) wall_candidates(wl, g, sv, n, m_.D, skin);
  ux_build_.assign(sv.ux, sv.ux + m_.stride);
  uy_build_.assign(sv.uy, sv.uy + m_.stride);
  have_build_ = true;
  ++stats_.candidate_builds;
  stats_.candidate_pairs = std::int64_t(cand_.pairs());
}

// The model's order (model::order) of the current positions, ties by the old
// index, so the order is a function of the state alone:
//   rows    row_permutation with y_ref the lowest reference position: while
//           every particle is within D/2 of its lattice row the order does not
//           change (and the run table with it);
//   morton  morton_permutation of the current cells (cell size D, over the
//           current bounding box).
template <class Real>
void failure_solver<Real>::resort() {
  const std::size_t n = m_.n, S = m_.stride;
  if (n == 0) return;
  const auto sv = m_.state();
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = m_.x0[i] + double(sv.ux[i]);
    y[i] = m_.y0[i] + double(sv.uy[i]);
  }
  const std::vector<std::int32_t> perm =
      m_.order == particle_order::rows
          ? row_permutation(x, y, m_.D, *std::min_element(m_.y0.begin(), m_.y0.begin() + long(n)))
          : morton_permutation(x, y, m_.D);
  const particle_permutation P(perm, S);
  m_.reorder(P);
  // the solver's per-slot and per-particle arrays
  for (auto* a : {&bonds_.r0x, &bonds_.r0y, &bonds_.sepx, &bonds_.sepy, &bonds_.w, &bonds_.inv_r0,
                  &bonds_.w_initial})
    P.blocked(*a, m_.slots);
  P.blocked_indices(bonds_.j, m_.slots);
  bonds_.compute_runs();
  bonds_.compute_changed(m_);
  for (auto* a : {&coh_, &tanphi_, &mass_, &slipped_, &broken_}) P.rows(*a);
  for (auto* a : {&real_, &fixed_, &ccount_}) P.rows(*a);
  compute_open_bits();
  P.slot_major(ccounts_, 4);  // the four per-particle counts, slot-major
  const int C = opt_.contact_capacity;
  for (auto* a : {&cr0x_, &cr0y_, &cinv_r0_, &cw_}) P.slot_major(*a, C);
  P.slot_major_indices(cj_, C);
  // wall contacts keep their anchors, under the new indices (sorted)
  for (plane_wall& wl : walls_) wall_rename(wl, P);
  // the Verlet list is rebuilt (by the caller, or at the next step)
  have_build_ = false;
  const auto s2 = m_.state();
  ux_sort_.assign(s2.ux, s2.ux + S);
  uy_sort_.assign(s2.uy, s2.uy + S);
  ++stats_.resorts;
}

template <class Real>
void failure_solver<Real>::check_state() const {
  const auto sv = const_cast<model<Real>&>(m_).state();
  std::vector<std::size_t> bad;
  double vmax = 0;
  for (std::size_t i = 0; i < m_.n; ++i) {
    if (!real_[i]) continue;
    const double vx = m_.vx[i], vy = m_.vy[i];
    const double sp = std::sqrt(vx * vx + vy * vy);
    const bool ok = std::isfinite(double(sv.ux[i])) && std::isfinite(double(sv.uy[i])) &&
                    std::isfinite(double(sv.th[i])) && std::isfinite(sp) && sp <= max_speed_;
    if (!ok) {
      if (bad.size() < 8) bad.push_back(i);
      vmax = std::isfinite(sp) ? std::max(vmax, sp) : sp;
    }
  }
  if (bad.empty()) return;
  std::ostringstream o;
  o << "unstable at step " << steps_ << " (t = " << time_ << " s): particles";
  for (std::size_t i : bad)
    o << " " << m_.id[i] << " at (" << m_.x0[i] << ", " << m_.y0[i] << ")";
  o << " have a non-finite state or move faster than " << max_speed_
    << " m/s (largest speed seen " << vmax << " m/s); the time step " << dt_
    << " s may be too large for the contacts (lower run.dt_factor)";
  throw instability_error(o.str());
}

template <class Real>
double failure_solver<Real>::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < m_.n; ++i) {
    if (!real_[i] || fixed_[i]) continue;
    const double vx = m_.vx[i], vy = m_.vy[i], om = m_.om[i];
    e += 0.5 * (vx * vx + vy * vy) / double(m_.inv_m[i]) + 0.5 * om * om / double(m_.inv_i[i]);
  }
  return e;
}

template <class Real>
double failure_solver<Real>::relax(double alpha, double min_time, double max_time,
                                   double tolerance,
                                   const std::function<bool(double, double)>& progress) {
  const std::size_t S = m_.stride;
  const bool was_damped = m_.damped();
  avector<Real> alpha_keep, beta_keep;
  if (was_damped) {
    alpha_keep = m_.damp_alpha;
    beta_keep = m_.damp_beta;
  } else {
    m_.damp_alpha.assign(S, Real(0));
    m_.damp_beta.assign(S, Real(0));
    m_.gx_prev.assign(S, Real(0));
    m_.gy_prev.assign(S, Real(0));
    m_.gt_prev.assign(S, Real(0));
  }
  for (std::size_t i = 0; i < S; ++i) {
    m_.damp_alpha[i] = real_[i] && !fixed_[i] ? Real(alpha) : Real(0);
    m_.damp_beta[i] = Real(0);
  }
  // the static state under gravity alone: no frame motion (its time starts after)
  std::shared_ptr<const motion> frame = std::move(frame_);
  frame_.reset();
  const double t0 = time_;
  double ratio = 1;
  int below = 0;  // consecutive checks below the tolerance
  while (time_ - t0 < max_time) {
    step(32);
    const auto sv = m_.state();
    double work = 0;  // by gravity: sum m g . u
    for (std::size_t i = 0; i < m_.n; ++i)
      if (real_[i] && !fixed_[i])
        work += double(mass_[i]) * (gx_ * double(sv.ux[i]) + gy_ * double(sv.uy[i]));
    ratio = work > 0 ? kinetic_energy() / work : 1.0;
    if (progress && !progress(time_ - t0, ratio)) break;  // stopped by the caller
    // below the tolerance for 8 checks in a row (256 steps): not the one
    // instant at which an oscillation passes through rest
    below = ratio < tolerance ? below + 1 : 0;
    if (time_ - t0 >= min_time && below >= 8) break;
  }
  frame_ = std::move(frame);
  const double took = time_ - t0;
  if (was_damped) {
    m_.damp_alpha = alpha_keep;
    m_.damp_beta = beta_keep;
  } else {
    m_.damp_alpha.clear();
    m_.damp_beta.clear();
    m_.gx_prev.clear();
    m_.gy_prev.clear();
    m_.gt_prev.clear();
  }
  std::fill(m_.vx.begin(), m_.vx.end(), Real(0));
  std::fill(m_.vy.begin(), m_.vy.end(), Real(0));
  std::fill(m_.om.begin(), m_.om.end(), Real(0));
  time_ = 0;
  steps_ = 0;
  return took;
}

template <class Real>
std::vector<std::pair<std::int32_t, std::int32_t>> failure_solver<Real>::broken_pairs() const {
  std::vector<std::pair<std::int32_t, std::int32_t>> out;
  const neighbour_view<Real> nvb = bonds_.neighbours(m_);
  for (int k = 0; k < m_.slots; ++k)
    for (std::size_t i = 0; i < m_.n; ++i) {
      const std::size_t off = nvb.at(k, i);
      const std::size_t j = std::size_t(nvb.j[off]);
      if (j > i && j < m_.n && bonds_.w_initial[off] > Real(0) && bonds_.w[off] == Real(0))
        out.emplace_back(std::int32_t(i), std::int32_t(j));
    }
  std::sort(out.begin(), out.end());
  return out;
}

template class failure_solver<float>;
template class failure_solver<double>;

}  // namespace mpsquake
