// kernels/solver.cpp: the elastic step graph.
#include "mpsquake/solver.hpp"

#include <cmath>
#include <iterator>
#include <stdexcept>

namespace mpsquake {

// The step's table. Dependencies follow from reads and writes
// (step_table.hpp): bond and boundary: save may run together; the rest is a
// chain.
template <class Real>
std::span<const stage<elastic_solver<Real>>> elastic_solver<Real>::stages() {
  using S = elastic_solver;
  using A = elastic_array;
  static constexpr stage<S> table[] = {
      {.name = "bond: p and the elastic pair force and torque",
       .reads = arrays({A::neighbours, A::state, A::material, A::clock}),
       .writes = arrays({A::p, A::f}),
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.bond_chunk(b, e); }},
      {.name = "boundary: save v^{n-1/2}",
       .reads = arrays({A::boundary, A::v}),
       .writes = arrays({A::boundary_v}),
       .once = [](S& s) { s.save_boundaries(); return false; },
       .needed = [](const S& s) { return !s.boundaries_.empty(); }},
      {.name = "pressure force + integrate",
       .reads = arrays({A::neighbours, A::state, A::material, A::p, A::f, A::v, A::damping, A::g_prev, A::clock}),
       .writes = arrays({A::f, A::v, A::g_prev, A::next_state}),
       .chunk = [](S& s, std::size_t b, std::size_t e) { s.integrate_chunk(b, e); }},
      {.name = "boundary: dashpots and 2E input at t_n",
       .reads = arrays({A::boundary, A::boundary_v, A::state, A::material, A::damping, A::v, A::clock}),
       .writes = arrays({A::v, A::next_state}),
       .once = [](S& s) { s.apply_boundaries(); return false; },
       .needed = [](const S& s) { return !s.boundaries_.empty(); }},
      {.name = "swap: cur ^= 1, t += dt",
       .reads = arrays({A::clock}),
       .writes = arrays({A::clock}),
       .once = [](S& s) { s.swap(); return false; }},
  };
  return table;
}

template <class Real>
std::span<const char* const> elastic_solver<Real>::array_names() {
  static constexpr const char* names[] = {
      "neighbours", "u^n theta^n", "mu lambda 1/m 1/I", "p", "f", "v", "alpha beta", "g^{n-1}",
      "boundary", "boundary v^{n-1/2}", "u^{n+1} theta^{n+1}", "cur t"};
  static_assert(std::size(names) == std::size_t(elastic_array::clock) + 1);
  return names;
}

template <class Real>
boundary_view<Real> elastic_solver<Real>::boundary_data::view() {
  boundary_view<Real> b;
  b.count = index.size();
  b.index = index.data();
  b.rate_x = rate_x.data();
  b.rate_y = rate_y.data();
  b.fx = fx.empty() ? nullptr : fx.data();
  b.fy = fy.empty() ? nullptr : fy.data();
  b.vx_old = vx_old.data();
  b.vy_old = vy_old.data();
  return b;
}

template <class Real>
elastic_solver<Real>::elastic_solver(model<Real>& m, double dt, const dt_estimate& limit,
                                     executor& ex, solver_options opt,
                                     std::vector<viscous_boundary> boundaries)
    : m_(m), ex_(ex), opt_(opt), dt_(dt) {
  check_time_step(dt, limit);
  if (opt_.grain == 0 || opt_.grain % max_lanes != 0)
    throw std::invalid_argument("solver_options.grain: expected a positive multiple of " +
                                std::to_string(max_lanes));
  if (!isa_available(opt_.kernels))
    throw std::invalid_argument("solver_options.kernels: instruction set not available");
  for (std::size_t q = 0; q < boundaries.size(); ++q) {
    const viscous_boundary& vb = boundaries[q];
    const std::string name = "viscous_boundary[" + std::to_string(q) + "]";
    if (!(vb.rate_x >= 0 && vb.rate_y >= 0))
      throw std::invalid_argument(name + ": expected dashpot rates >= 0");
    if (!(vb.medium_rho >= 0) || !std::isfinite(vb.medium_rho))
      throw std::invalid_argument(name + ": expected a medium density >= 0 (0: the particles')");
    if ((!vb.fx.empty() && vb.fx.size() != vb.ids.size()) ||
        (!vb.fy.empty() && vb.fy.size() != vb.ids.size()))
      throw std::invalid_argument(name + ": fx, fy must be empty or one per particle");
    boundary_data bd;
    for (std::size_t k = 0; k < vb.ids.size(); ++k) {
      const std::int32_t pid = vb.ids[k];
      if (pid < 0 || std::size_t(pid) >= m_.index_of_id.size() || m_.index_of_id[std::size_t(pid)] < 0)
        throw std::invalid_argument(name + ": no particle with id " + std::to_string(pid));
      const std::size_t i = std::size_t(m_.index_of_id[std::size_t(pid)]);
      if (m_.inv_m[i] == Real(0))
        throw std::invalid_argument(name + ": particle " + std::to_string(pid) +
                                    " is fixed; a dashpot needs a free particle");
      bd.index.push_back(std::int32_t(i));
      // D rho V / m_i = (rho / rho_i) V / D: exactly the rate given when the
      // particle is of the medium's density
      const double rho_i = m_.materials[std::size_t(m_.mat[i])].rho;
      const double scale = vb.medium_rho > 0 && rho_i != vb.medium_rho ? vb.medium_rho / rho_i : 1.0;
      bd.rate_x.push_back(Real(vb.rate_x * scale));
      bd.rate_y.push_back(Real(vb.rate_y * scale));
      if (!vb.fx.empty()) bd.fx.push_back(Real(vb.fx[k]));
      if (!vb.fy.empty()) bd.fy.push_back(Real(vb.fy[k]));
    }
    if (bd.fx.empty() != bd.fy.empty()) {  // one given: the other is 0
      if (bd.fx.empty()) bd.fx.assign(bd.index.size(), Real(0));
      if (bd.fy.empty()) bd.fy.assign(bd.index.size(), Real(0));
    }
    bd.vx_old.assign(bd.index.size(), Real(0));
    bd.vy_old.assign(bd.index.size(), Real(0));
    bd.input_x = vb.input_x;
    bd.input_y = vb.input_y;
    boundaries_.push_back(std::move(bd));
  }
  if (m_.damped()) init_prev();
  table_ = std::make_unique<step_table<elastic_solver>>(stages(), *this, m_.stride, opt_.grain);
  plan_ = ex_.plan(*table_);
}

template <class Real>
elastic_solver<Real>::~elastic_solver() = default;

// g(u^0) into g*_prev: the stiffness-proportional term of the first step
// sees no jump. The bond form keeps g_beta(u^0), the damping model's force
// (its p into damp_p), in its full tiles and F(u^0) in the fast ones
// (model::damp_full, marked here again: the betas may have been edited
// since set_rayleigh).
template <class Real>
void elastic_solver<Real>::init_prev() {
  const auto nv = m_.neighbours();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const force_view<Real> g{m_.gx_prev.data(), m_.gy_prev.data(), m_.gt_prev.data()};
  const isa k = opt_.kernels;
  const bool bond = m_.bond_damped();
  if (bond) m_.compute_bond_tiles();
  const auto mg = bond ? m_.damping_material() : mv;
  Real* p = m_.p.data();
  Real* pb = bond ? m_.damp_p.data() : p;
  const std::uint8_t* full = bond ? m_.damping().full : nullptr;
  ex_.parallel_for(m_.stride, opt_.grain, [&](std::size_t b, std::size_t e) {
    pressure_pass<Real>(k, nv, mg, sv, pc, pb, b, e);
    if (bond) pressure_pass<Real>(k, nv, mv, sv, pc, p, b, e);
  });
  ex_.parallel_for(m_.stride, opt_.grain, [&](std::size_t b, std::size_t e) {
    if (!bond) {
      force_pass<Real>(k, nv, mv, sv, pc, p, g, b, e);
      return;
    }
    for_damping_tiles(full, b, e, [&](damping_tile t, std::size_t b1, std::size_t e1) {
      if (t == tile_full)
        force_pass<Real>(k, nv, mg, sv, pc, pb, g, b1, e1);
      else
        force_pass<Real>(k, nv, mv, sv, pc, p, g, b1, e1);
    });
  });
}

template <class Real>
void elastic_solver<Real>::bond_chunk(std::size_t b, std::size_t e) {
  const auto nv = m_.neighbours();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  Real* p = m_.p.data();
  const force_view<Real> f = m_.forces();
  const isa k = opt_.kernels;
  if (m_.bond_damped())
    bond_damped_pass<Real>(k, nv, mv, sv, pc, p, f, m_.damping(), b, e);
  else
    bond_pass<Real>(k, nv, mv, sv, pc, p, f, b, e);
}

template <class Real>
void elastic_solver<Real>::save_boundaries() {
  const velocity_view<Real> vv = m_.velocities();
  for (boundary_data& bd : boundaries_) boundary_save<Real>(bd.view(), vv);
}

template <class Real>
void elastic_solver<Real>::integrate_chunk(std::size_t b, std::size_t e) {
  const auto nv = m_.neighbours();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  const step_params<Real> sp{Real(dt_)};
  // the elastic part of f from the bond pass is completed in place: every
  // block reads and writes only its own entries
  const force_view<Real> f = m_.forces();
  const Real* p = m_.p.data();
  const isa k = opt_.kernels;
  if (m_.bond_damped())
    pressure_force_integrate_bond_damped_pass<Real>(k, nv, mv, sv, pc, p, f, m_.damping(), vv, out,
                                                    sp, b, e);
  else if (m_.damped())
    pressure_force_integrate_damped_pass<Real>(k, nv, mv, sv, pc, p, f, m_.damping(), vv, out, sp, b, e);
  else
    pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, p, f, vv, out, sp, f, b, e);
}

// dashpots and 2E input at t_n (the state's time), on the centred velocity
template <class Real>
void elastic_solver<Real>::apply_boundaries() {
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  const step_params<Real> sp{Real(dt_)};
  const Real* alpha = m_.damped() ? m_.damp_alpha.data() : nullptr;
  for (boundary_data& bd : boundaries_) {
    const Real ex = bd.input_x ? Real(bd.input_x->velocity(time_)) : Real(0);
    const Real ey = bd.input_y ? Real(bd.input_y->velocity(time_)) : Real(0);
    boundary_apply<Real>(bd.view(), mv, alpha, sv, vv, out, sp, ex, ey);
  }
}

template <class Real>
void elastic_solver<Real>::swap() {
  m_.swap_state();
  ++steps_;
  time_ = double(steps_) * dt_;
}

template <class Real>
void elastic_solver<Real>::step(std::size_t count) {
  for (std::size_t s = 0; s < count; ++s) plan_->run();
}

template class elastic_solver<float>;
template class elastic_solver<double>;

}  // namespace mpsquake
