// kernels/elastic_scalar.cpp: the scalar reference twins of the elastic
// kernels. Plain loops, one particle at a time, in exactly the operation
// order of elastic_simd.hpp (the build disables fma contraction; sin/cos come
// from sincos.hpp for both), so the SIMD kernels reproduce these results bit
// for bit. Read this file first: it is the specification in code.
#include <cmath>

#include "kernel_table.hpp"
#include "sincos.hpp"

namespace mpsquake::detail {
namespace {

// Bond kinematics of slot k of particle i (Eqs. 1-4), written so that the
// same bond seen from j gives bitwise -u, -r and the same rr, w:
//   r_ij = r0 + (u_j - u_i)
//   theta_ij = (theta_i + theta_j) / 2; with a = sin(theta/4), b = cos(theta/4)
//   sin(theta_ij/2) = a_i b_j + b_i a_j, cos(theta_ij/2) = b_i b_j - a_i a_j
//   1 - cos(theta_ij) = 2 sin^2(theta_ij/2),  sin(theta_ij) = 2 sin cos (theta_ij/2)
//   u_ij = r_ij - R(theta_ij) r0 = du + (1 - cos) r0 + sin J^T r0
template <class Real>
struct bond_kin {
  Real ex, ey;  // u_ij, rigid rotation removed
  Real rx, ry;  // r_ij
  Real rr;      // |r_ij|^2
  Real w;       // weight re/|r0| - 1
  Real inv_r0;
};

// Weight of slot k (Eq. 10): w = max(re/|r0| - 1, 0), so general padding
// slots (just outside re) weigh 0; also 0 for a missing neighbour of the
// lattice layout (a slot pointing at its own particle).
template <class Real>
inline Real weight(const neighbour_view<Real>& nv, const pair_coeffs<Real>& pc, Real inv_r0,
                   std::size_t i, std::size_t j) {
  const Real w0 = pc.re * inv_r0 - Real(1);
  Real w = w0 > Real(0) ? w0 : Real(0);
  if (nv.lattice_r0x != nullptr && j == i) w = Real(0);
  return w;
}

template <class Real>
inline bond_kin<Real> kinematics(const neighbour_view<Real>& nv, const state_view<Real>& s,
                                 const pair_coeffs<Real>& pc, std::size_t i, int k,
                                 std::size_t j) {
  const std::size_t off = nv.at(k, i);
  const bool lattice = nv.lattice_r0x != nullptr;
  bond_kin<Real> b;
  const Real dux = s.ux[j] - s.ux[i];
  const Real duy = s.uy[j] - s.uy[i];
  const Real sig = s.qs[i] * s.qc[j] + s.qc[i] * s.qs[j];
  const Real gam = s.qc[i] * s.qc[j] - s.qs[i] * s.qs[j];
  const Real s2 = sig + sig;  // (2 sig) sig == 2 (sig sig) bitwise: scaling by 2 is exact
  const Real h = s2 * sig;
  const Real sn = s2 * gam;
  const Real r0x = lattice ? nv.lattice_r0x[k] : nv.r0x[off];
  const Real r0y = lattice ? nv.lattice_r0y[k] : nv.r0y[off];
  b.rx = r0x + dux;
  b.ry = r0y + duy;
  b.ex = (dux + h * r0x) + sn * r0y;
  b.ey = (duy - sn * r0x) + h * r0y;
  b.rr = b.rx * b.rx + b.ry * b.ry;
  b.inv_r0 = lattice ? nv.lattice_inv_r0[k] : nv.inv_r0[off];
  b.w = weight(nv, pc, b.inv_r0, i, j);
  return b;
}

template <class Real>
void pressure(const neighbour_view<Real>& nv, const material_view<Real>& mv,
              const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
              std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    Real acc = 0;
    for (int k = 0; k < nv.slots; ++k) {
      const std::size_t j = std::size_t(nv.j[nv.at(k, i)]);
      const bond_kin<Real> b = kinematics(nv, s, pc, i, k, j);
      const Real c = (b.ex * b.rx + b.ey * b.ry) / std::sqrt(b.rr);  // c_ij (Eq. 5)
      acc = acc + (b.w * c) * b.inv_r0;
    }
    p[i] = (Real(0) - mv.lam[i] * pc.k_pressure) * acc;  // Eq. 13; 0 - x as xsimd negates
  }
}

// Restoring force and torque of particle i (Eqs. 8, 9, 12, 16 as in the spec).
template <class Real>
inline void pair_sum(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                     const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                     std::size_t i, Real& fx, Real& fy, Real& tq) {
  const Real half = Real(0.5);
  const Real kh = pc.k_normal * half;  // (k_n / 2) (mu_i + mu_j) == k_n ((mu_i + mu_j) / 2) bitwise
  fx = 0;
  fy = 0;
  tq = 0;
  for (int k = 0; k < nv.slots; ++k) {
    const std::size_t j = std::size_t(nv.j[nv.at(k, i)]);
    const bond_kin<Real> b = kinematics(nv, s, pc, i, k, j);
    const Real kn = ((kh * (mv.mu[i] + mv.mu[j])) * b.w) * (b.inv_r0 * b.inv_r0);
    const Real kp = ((pc.k_pressure_force * b.w) * (p[i] + p[j])) / b.rr;
    fx = fx + (kn * b.ex - kp * b.rx);
    fy = fy + (kn * b.ey - kp * b.ry);
    tq = tq + kn * (b.rx * b.ey - b.ry * b.ex);
  }
  tq = half * tq;
}

template <class Real>
void force(const neighbour_view<Real>& nv, const material_view<Real>& mv,
           const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
           const force_view<Real>& out, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    Real fx, fy, tq;
    pair_sum(nv, mv, s, pc, p, i, fx, fy, tq);
    out.fx[i] = fx;
    out.fy[i] = fy;
    out.tq[i] = tq;
  }
}

// Leapfrog: v_{n+1/2} = v_{n-1/2} + dt f_n / m;  u_{n+1} = u_n + dt v_{n+1/2}.
template <class Real>
inline void advance_to(const state_view<Real>& s, const velocity_view<Real>& v,
                       const state_out<Real>& o, const step_params<Real>& sp, std::size_t i,
                       Real vx, Real vy, Real om) {
  const Real quarter = Real(0.25);
  v.vx[i] = vx;
  v.vy[i] = vy;
  v.om[i] = om;
  o.ux[i] = s.ux[i] + sp.dt * vx;
  o.uy[i] = s.uy[i] + sp.dt * vy;
  const Real th = s.th[i] + sp.dt * om;
  o.th[i] = th;
  Real sq, cq;
  sincos_scalar(th * quarter, sq, cq);  // lane-independent, as in the SIMD twin
  o.qs[i] = sq;
  o.qc[i] = cq;
}

template <class Real>
inline void advance(const material_view<Real>& mv, const state_view<Real>& s,
                    const velocity_view<Real>& v, const state_out<Real>& o,
                    const step_params<Real>& sp, std::size_t i, Real fx, Real fy, Real tq) {
  const Real vx = v.vx[i] + sp.dt * (fx * mv.inv_m[i]);
  const Real vy = v.vy[i] + sp.dt * (fy * mv.inv_m[i]);
  const Real om = v.om[i] + sp.dt * (tq * mv.inv_i[i]);
  advance_to(s, v, o, sp, i, vx, vy, om);
}

// Rayleigh damping (kernels.hpp, pressure_force_integrate_damped_pass):
// stiffness part from the force difference, mass part on the centred velocity.
template <class Real>
inline void advance_damped(const material_view<Real>& mv, const state_view<Real>& s,
                           const damping_view<Real>& d, const velocity_view<Real>& v,
                           const state_out<Real>& o, const step_params<Real>& sp, std::size_t i,
                           Real fx, Real fy, Real tq) {
  const Real one = Real(1), half = Real(0.5);
  const Real ha = half * (d.alpha[i] * sp.dt);
  const Real keep = (one - ha) / (one + ha);
  const Real gain = sp.dt / (one + ha);
  const Real bdt = d.beta[i] / sp.dt;
  const Real dx = fx + bdt * (fx - d.prev.fx[i]);
  const Real dy = fy + bdt * (fy - d.prev.fy[i]);
  const Real dt_ = tq + bdt * (tq - d.prev.tq[i]);
  d.prev.fx[i] = fx;
  d.prev.fy[i] = fy;
  d.prev.tq[i] = tq;
  const Real vx = keep * v.vx[i] + gain * (dx * mv.inv_m[i]);
  const Real vy = keep * v.vy[i] + gain * (dy * mv.inv_m[i]);
  const Real om = keep * v.om[i] + gain * (dt_ * mv.inv_i[i]);
  advance_to(s, v, o, sp, i, vx, vy, om);
}

template <class Real>
void integrate(const material_view<Real>& mv, const state_view<Real>& s, const force_view<Real>& f,
               const velocity_view<Real>& v, const state_out<Real>& o, const step_params<Real>& sp,
               std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) advance(mv, s, v, o, sp, i, f.fx[i], f.fy[i], f.tq[i]);
}

// The solver's split: pass 1 forms the pressure and the elastic pair force
// and torque from one evaluation of the bond kinematics; pass 2 adds the
// pressure force, which needs the neighbours' p (only r_ij, no rotation).
template <class Real>
void bond(const neighbour_view<Real>& nv, const material_view<Real>& mv, const state_view<Real>& s,
          const pair_coeffs<Real>& pc, Real* p, const force_view<Real>& f, std::size_t begin,
          std::size_t end) {
  const Real half = Real(0.5);
  const Real kh = pc.k_normal * half;  // (k_n / 2) (mu_i + mu_j) == k_n ((mu_i + mu_j) / 2) bitwise
  for (std::size_t i = begin; i < end; ++i) {
    Real acc = 0, fx = 0, fy = 0, tq = 0;
    for (int k = 0; k < nv.slots; ++k) {
      const std::size_t j = std::size_t(nv.j[nv.at(k, i)]);
      const bond_kin<Real> b = kinematics(nv, s, pc, i, k, j);
      const Real c = (b.ex * b.rx + b.ey * b.ry) / std::sqrt(b.rr);
      acc = acc + (b.w * c) * b.inv_r0;
      const Real kn = ((kh * (mv.mu[i] + mv.mu[j])) * b.w) * (b.inv_r0 * b.inv_r0);
      fx = fx + kn * b.ex;
      fy = fy + kn * b.ey;
      tq = tq + kn * (b.rx * b.ey - b.ry * b.ex);
    }
    tq = half * tq;
    p[i] = (Real(0) - mv.lam[i] * pc.k_pressure) * acc;
    f.fx[i] = fx;
    f.fy[i] = fy;
    f.tq[i] = tq;
  }
}

template <class Real, bool Damped>
void pressure_integrate_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                          const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                          const force_view<Real>& f, const damping_view<Real>& d,
                          const velocity_view<Real>& v, const state_out<Real>& o,
                          const step_params<Real>& sp, const force_view<Real>& store,
                          std::size_t begin, std::size_t end) {
  const bool lattice = nv.lattice_r0x != nullptr;
  for (std::size_t i = begin; i < end; ++i) {
    Real fx = f.fx[i], fy = f.fy[i];
    const Real tq = f.tq[i];
    for (int k = 0; k < nv.slots; ++k) {
      const std::size_t off = nv.at(k, i);
      const std::size_t j = std::size_t(nv.j[off]);
      const Real r0x = lattice ? nv.lattice_r0x[k] : nv.r0x[off];
      const Real r0y = lattice ? nv.lattice_r0y[k] : nv.r0y[off];
      const Real inv_r0 = lattice ? nv.lattice_inv_r0[k] : nv.inv_r0[off];
      const Real rx = r0x + (s.ux[j] - s.ux[i]);
      const Real ry = r0y + (s.uy[j] - s.uy[i]);
      const Real rr = rx * rx + ry * ry;
      const Real w = weight(nv, pc, inv_r0, i, j);
      const Real kp = ((pc.k_pressure_force * w) * (p[i] + p[j])) / rr;
      fx = fx - kp * rx;
      fy = fy - kp * ry;
    }
    if (store.fx) {
      store.fx[i] = fx;
      store.fy[i] = fy;
      store.tq[i] = tq;
    }
    if constexpr (Damped)
      advance_damped(mv, s, d, v, o, sp, i, fx, fy, tq);
    else
      advance(mv, s, v, o, sp, i, fx, fy, tq);
  }
}

template <class Real>
void pressure_integrate(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                        const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                        const force_view<Real>& f, const velocity_view<Real>& v,
                        const state_out<Real>& o, const step_params<Real>& sp,
                        const force_view<Real>& store, std::size_t begin, std::size_t end) {
  pressure_integrate_t<Real, false>(nv, mv, s, pc, p, f, {}, v, o, sp, store, begin, end);
}

template <class Real>
void pressure_integrate_damped(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                               const state_view<Real>& s, const pair_coeffs<Real>& pc,
                               const Real* p, const force_view<Real>& f,
                               const damping_view<Real>& d, const velocity_view<Real>& v,
                               const state_out<Real>& o, const step_params<Real>& sp,
                               std::size_t begin, std::size_t end) {
  pressure_integrate_t<Real, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, begin, end);
}

}  // namespace

template <class Real>
kernel_table<Real> scalar_table() {
  return {&pressure<Real>, &force<Real>, &integrate<Real>, &bond<Real>, &pressure_integrate<Real>,
          &pressure_integrate_damped<Real>};
}
template kernel_table<float> scalar_table<float>();
template kernel_table<double> scalar_table<double>();

}  // namespace mpsquake::detail
