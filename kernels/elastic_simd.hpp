// kernels/elastic_simd.hpp: the elastic kernels on xsimd batches.
//
// Layout and lanes: lane l of a batch is particle i0 + l of the Morton order;
// per-particle data and the slot-major neighbour tables (slot k of particle i
// at k * stride + i) are loaded aligned, the neighbour's data is gathered by
// index. The tables are full lists, so a batch writes only its own particles:
// no scatter, no colouring, no atomics, and any partition of the particle
// range gives bitwise the same result.
//
// Padding: slots beyond a particle's bond count point at the particle itself
// with |r0| = re, so w = 0 exactly and the slot adds +0 to every sum; padding
// particles have inv_m = inv_i = 0 and never move.
//
// The operation order matches elastic_scalar.cpp one for one (Eqs. 1-16, see
// there); with fma contraction off and the lane-independent sin/cos of
// sincos.hpp, every kernel equals the scalar twin bit for bit.
//
// Included by exactly one translation unit per instruction set, each compiled
// with that set's flags; every function is a template on the architecture,
// so instantiations for different sets never collide.
#pragma once
#include <cstddef>
#include <xsimd/xsimd.hpp>

#include "kernel_table.hpp"
#include "sincos.hpp"

namespace mpsquake::detail {

template <class Real, class Arch>
struct elastic_simd {
  using B = xsimd::batch<Real, Arch>;
  using I = xsimd::batch<index_t<Real>, Arch>;
  static constexpr std::size_t W = B::size;
  static_assert(max_lanes % W == 0, "padding must be a multiple of the batch width");

  struct own {
    B ux, uy, qs, qc;
  };
  struct kin {
    B ex, ey, rx, ry, rr, w, inv_r0;
    I j;
  };

  static inline own load_own(const state_view<Real>& s, std::size_t i) {
    return {B::load_aligned(s.ux + i), B::load_aligned(s.uy + i), B::load_aligned(s.qs + i),
            B::load_aligned(s.qc + i)};
  }

  static inline kin kinematics(const neighbour_view<Real>& nv, const state_view<Real>& s,
                               const own& o, const B& re, std::size_t off) {
    const B two(Real(2));
    const B one(Real(1));
    kin b;
    b.j = I::load_aligned(nv.j + off);
    const B dux = B::gather(s.ux, b.j) - o.ux;
    const B duy = B::gather(s.uy, b.j) - o.uy;
    const B qsj = B::gather(s.qs, b.j);
    const B qcj = B::gather(s.qc, b.j);
    const B sig = o.qs * qcj + o.qc * qsj;
    const B gam = o.qc * qcj - o.qs * qsj;
    const B h = two * (sig * sig);
    const B sn = two * (sig * gam);
    const B r0x = B::load_aligned(nv.r0x + off);
    const B r0y = B::load_aligned(nv.r0y + off);
    b.rx = r0x + dux;
    b.ry = r0y + duy;
    b.ex = (dux + h * r0x) + sn * r0y;
    b.ey = (duy - sn * r0x) + h * r0y;
    b.rr = b.rx * b.rx + b.ry * b.ry;
    b.inv_r0 = B::load_aligned(nv.inv_r0 + off);
    b.w = xsimd::max(re * b.inv_r0 - one, B(Real(0)));
    return b;
  }

  static void pressure(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                       const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                       std::size_t begin, std::size_t end) {
    const B re(pc.re);
    const B kp(pc.k_pressure);
    for (std::size_t i = begin; i < end; i += W) {
      const own o = load_own(s, i);
      B acc(Real(0));
      for (int k = 0; k < nv.slots; ++k) {
        const kin b = kinematics(nv, s, o, re, std::size_t(k) * nv.stride + i);
        const B c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
        acc = acc + (b.w * c) * b.inv_r0;
      }
      const B pi = -(B::load_aligned(mv.lam + i) * kp) * acc;
      pi.store_aligned(p + i);
    }
  }

  static inline void pair_sum(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                              const state_view<Real>& s, const pair_coeffs<Real>& pc,
                              const Real* p, std::size_t i, B& fx, B& fy, B& tq) {
    const B re(pc.re);
    const B half(Real(0.5));
    const B kn0(pc.k_normal);
    const B kpf(pc.k_pressure_force);
    const own o = load_own(s, i);
    const B mui = B::load_aligned(mv.mu + i);
    const B pi = B::load_aligned(p + i);
    fx = B(Real(0));
    fy = B(Real(0));
    tq = B(Real(0));
    for (int k = 0; k < nv.slots; ++k) {
      const kin b = kinematics(nv, s, o, re, std::size_t(k) * nv.stride + i);
      const B mub = (mui + B::gather(mv.mu, b.j)) * half;
      const B kn = ((kn0 * mub) * b.w) * (b.inv_r0 * b.inv_r0);
      const B kp = ((kpf * b.w) * (pi + B::gather(p, b.j))) / b.rr;
      fx = fx + (kn * b.ex - kp * b.rx);
      fy = fy + (kn * b.ey - kp * b.ry);
      tq = tq + (half * kn) * (b.rx * b.ey - b.ry * b.ex);
    }
  }

  static void force(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                    const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                    const force_view<Real>& out, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; i += W) {
      B fx, fy, tq;
      pair_sum(nv, mv, s, pc, p, i, fx, fy, tq);
      fx.store_aligned(out.fx + i);
      fy.store_aligned(out.fy + i);
      tq.store_aligned(out.tq + i);
    }
  }

  static inline void advance(const material_view<Real>& mv, const state_view<Real>& s,
                             const velocity_view<Real>& v, const state_out<Real>& o,
                             const B& dt, std::size_t i, const B& fx, const B& fy, const B& tq) {
    const B quarter(Real(0.25));
    const B vx = B::load_aligned(v.vx + i) + dt * (fx * B::load_aligned(mv.inv_m + i));
    const B vy = B::load_aligned(v.vy + i) + dt * (fy * B::load_aligned(mv.inv_m + i));
    const B om = B::load_aligned(v.om + i) + dt * (tq * B::load_aligned(mv.inv_i + i));
    vx.store_aligned(v.vx + i);
    vy.store_aligned(v.vy + i);
    om.store_aligned(v.om + i);
    (B::load_aligned(s.ux + i) + dt * vx).store_aligned(o.ux + i);
    (B::load_aligned(s.uy + i) + dt * vy).store_aligned(o.uy + i);
    const B th = B::load_aligned(s.th + i) + dt * om;
    th.store_aligned(o.th + i);
    B sq, cq;
    sincos_generic<Real, B>(
        th * quarter, sq, cq, [](const B& x) { return xsimd::nearbyint(x); },
        [](const auto& cnd, const B& a, const B& b) { return xsimd::select(cnd, a, b); });
    sq.store_aligned(o.qs + i);
    cq.store_aligned(o.qc + i);
  }

  static void integrate(const material_view<Real>& mv, const state_view<Real>& s,
                        const force_view<Real>& f, const velocity_view<Real>& v,
                        const state_out<Real>& o, const step_params<Real>& sp, std::size_t begin,
                        std::size_t end) {
    const B dt(sp.dt);
    for (std::size_t i = begin; i < end; i += W)
      advance(mv, s, v, o, dt, i, B::load_aligned(f.fx + i), B::load_aligned(f.fy + i),
              B::load_aligned(f.tq + i));
  }

  static void force_integrate(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                              const state_view<Real>& s, const pair_coeffs<Real>& pc,
                              const Real* p, const velocity_view<Real>& v,
                              const state_out<Real>& o, const step_params<Real>& sp,
                              const force_view<Real>& store, std::size_t begin, std::size_t end) {
    const B dt(sp.dt);
    for (std::size_t i = begin; i < end; i += W) {
      B fx, fy, tq;
      pair_sum(nv, mv, s, pc, p, i, fx, fy, tq);
      if (store.fx) {
        fx.store_aligned(store.fx + i);
        fy.store_aligned(store.fy + i);
        tq.store_aligned(store.tq + i);
      }
      advance(mv, s, v, o, dt, i, fx, fy, tq);
    }
  }

  static kernel_table<Real> table() {
    return {&pressure, &force, &integrate, &force_integrate};
  }
};

}  // namespace mpsquake::detail
