// kernels/elastic_simd.hpp: the elastic kernels on xsimd batches.
//
// Layout and lanes: lane l of a batch is particle i0 + l of the model's order
// (rows or Morton); per-particle data and the blocked neighbour tables (slot
// k of particle i at nv.at(k, i)) are loaded aligned, the neighbour's data is
// loaded as a contiguous run where the run table has one, else gathered by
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
#include <type_traits>
#include <xsimd/xsimd.hpp>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "kernel_table.hpp"
#include "sincos.hpp"

#if defined(__GNUC__)
#define MPSQUAKE_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define MPSQUAKE_ALWAYS_INLINE inline
#endif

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
    const index_t<Real>* jp;  // the slot's row of the neighbour table at this batch
    std::ptrdiff_t j0;  // >= 0: neighbours are j0 .. j0 + W - 1 (contiguous), else gathered
  };

  // neighbour data of slot k: one contiguous load when the run table says the
  // lanes' neighbours are consecutive, else a gather
  MPSQUAKE_ALWAYS_INLINE static B fetch(const Real* a, const kin& b) {
    return b.j0 >= 0 ? B::load_unaligned(a + b.j0) : gather(a, b.jp);
  }

  // Gather of a[j[l]] for the W lanes, j read from the neighbour table: W
  // scalar loads assembled into a batch, not the hardware gather. On the
  // 2-core EPYC of bench/results (Zen 4) vgatherqpd zmm takes 4.7-7.5 ns for
  // 8 L1-resident doubles, the scalar loads 2.5-2.8 ns (16 floats: 6.7 vs
  // 4.9 ns; AVX2, 8 floats: 4.4 vs 2.2 ns), and the elastic step runs 1.2 to
  // 1.5 times faster (bench/results/epyc-2c-avx512/2026-12-16-elastic-step/elastic_step_2026-12-16.md). Data
  // movement only: the same values as any gather.
  MPSQUAKE_ALWAYS_INLINE static B gather(const Real* a, const index_t<Real>* j) {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<Arch, xsimd::avx512bw>) {
      if constexpr (sizeof(Real) == 8)
        return B(_mm512_set_pd(a[j[7]], a[j[6]], a[j[5]], a[j[4]], a[j[3]], a[j[2]], a[j[1]], a[j[0]]));
      else
        return B(_mm512_set_ps(a[j[15]], a[j[14]], a[j[13]], a[j[12]], a[j[11]], a[j[10]], a[j[9]],
                               a[j[8]], a[j[7]], a[j[6]], a[j[5]], a[j[4]], a[j[3]], a[j[2]], a[j[1]],
                               a[j[0]]));
    }
#endif
#if defined(__AVX2__)
    if constexpr (std::is_same_v<Arch, xsimd::fma3<xsimd::avx2>>) {
      if constexpr (sizeof(Real) == 8)
        return B(_mm256_set_pd(a[j[3]], a[j[2]], a[j[1]], a[j[0]]));
      else
        return B(_mm256_set_ps(a[j[7]], a[j[6]], a[j[5]], a[j[4]], a[j[3]], a[j[2]], a[j[1]], a[j[0]]));
    }
#endif
    return B::gather(a, I::load_aligned(j));
  }

  MPSQUAKE_ALWAYS_INLINE static own load_own(const state_view<Real>& s, std::size_t i) {
    return {B::load_aligned(s.ux + i), B::load_aligned(s.uy + i), B::load_aligned(s.qs + i),
            B::load_aligned(s.qc + i)};
  }

  // Where slot k of the batch at i finds its neighbours: a contiguous run
  // (j0 >= 0, from the run table) or the index vector for a gather.
  MPSQUAKE_ALWAYS_INLINE static void locate(const neighbour_view<Real>& nv, int k, std::size_t i,
                                            kin& b) {
    b.j0 = -1;
    if (nv.runs) {
      const std::int32_t r = nv.runs[(i / max_lanes) * std::size_t(nv.slots) + std::size_t(k)];
      if (r >= 0) b.j0 = std::ptrdiff_t(r) + std::ptrdiff_t(i % max_lanes);
    }
    b.jp = nv.j + nv.at(k, i);
  }

  // Reference vector and 1/|r0| of slot k: per-slot constants (lattice
  // layout) or per-slot arrays (general layout).
  template <bool Lattice>
  MPSQUAKE_ALWAYS_INLINE static void reference(const neighbour_view<Real>& nv, int k,
                                               std::size_t i, B& r0x, B& r0y, B& inv_r0) {
    if constexpr (Lattice) {
      r0x = B(nv.lattice_r0x[k]);
      r0y = B(nv.lattice_r0y[k]);
      inv_r0 = B(nv.lattice_inv_r0[k]);
    } else {
      const std::size_t off = nv.at(k, i);
      r0x = B::load_aligned(nv.r0x + off);
      r0y = B::load_aligned(nv.r0y + off);
      inv_r0 = B::load_aligned(nv.inv_r0 + off);
    }
  }

  // Weight w = max(re/|r0| - 1, 0) (Eq. 10), zero for a missing neighbour
  // (lattice layout: a slot pointing at its own particle; a contiguous run
  // never does).
  template <bool Lattice>
  MPSQUAKE_ALWAYS_INLINE static B weight(const kin& b, const B& re,
                                         const B& inv_r0, const I& self) {
    B w = xsimd::max(re * inv_r0 - B(Real(1)), B(Real(0)));
    if constexpr (Lattice) {
      if (b.j0 < 0) {
        const I keep =
            xsimd::select(I::load_aligned(b.jp) == self, I(index_t<Real>(0)), I(index_t<Real>(-1)));
        w = w & xsimd::bitwise_cast<B>(keep);
      }
    }
    return w;
  }

  template <bool Lattice>
  MPSQUAKE_ALWAYS_INLINE static kin kinematics(const neighbour_view<Real>& nv, const state_view<Real>& s,
                               const own& o, const B& re, int k, std::size_t i,
                               const I& self) {
    kin b;
    locate(nv, k, i, b);
    const B dux = fetch(s.ux, b) - o.ux;
    const B duy = fetch(s.uy, b) - o.uy;
    const B qsj = fetch(s.qs, b);
    const B qcj = fetch(s.qc, b);
    const B sig = o.qs * qcj + o.qc * qsj;
    const B gam = o.qc * qcj - o.qs * qsj;
    const B s2 = sig + sig;  // (2 sig) sig == 2 (sig sig) bitwise: scaling by 2 is exact
    const B h = s2 * sig;
    const B sn = s2 * gam;
    B r0x, r0y;
    reference<Lattice>(nv, k, i, r0x, r0y, b.inv_r0);
    b.rx = r0x + dux;
    b.ry = r0y + duy;
    b.ex = (dux + h * r0x) + sn * r0y;
    b.ey = (duy - sn * r0x) + h * r0y;
    b.rr = b.rx * b.rx + b.ry * b.ry;
    b.w = weight<Lattice>(b, re, b.inv_r0, self);
    return b;
  }

  MPSQUAKE_ALWAYS_INLINE static I lane_iota() {
    alignas(64) index_t<Real> v[W];
    for (std::size_t l = 0; l < W; ++l) v[l] = index_t<Real>(l);
    return I::load_aligned(v);
  }

  template <bool L>
  static void pressure_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                         const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                         std::size_t begin, std::size_t end) {
    const B re(pc.re);
    const B kp(pc.k_pressure);
    const I iota = lane_iota();
    for (std::size_t i = begin; i < end; i += W) {
      const own o = load_own(s, i);
      const I self = I(index_t<Real>(i)) + iota;  // lattice layout: own index per lane
      B acc(Real(0));
      for (int k = 0; k < nv.slots; ++k) {
        const kin b = kinematics<L>(nv, s, o, re, k, i, self);
        const B c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
        acc = acc + (b.w * c) * b.inv_r0;
      }
      const B pi = (B(Real(0)) - B::load_aligned(mv.lam + i) * kp) * acc;
      pi.store_aligned(p + i);
    }
  }

  template <bool L>
  MPSQUAKE_ALWAYS_INLINE static void pair_sum(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                              const state_view<Real>& s, const pair_coeffs<Real>& pc,
                              const Real* p, std::size_t i, const I& iota, B& fx, B& fy,
                              B& tq) {
    const B re(pc.re);
    const B half(Real(0.5));
    const B kh(pc.k_normal * Real(0.5));
    const B kpf(pc.k_pressure_force);
    const own o = load_own(s, i);
    const I self = I(index_t<Real>(i)) + iota;
    const B mui = B::load_aligned(mv.mu + i);
    const B pi = B::load_aligned(p + i);
    fx = B(Real(0));
    fy = B(Real(0));
    tq = B(Real(0));
    for (int k = 0; k < nv.slots; ++k) {
      const kin b = kinematics<L>(nv, s, o, re, k, i, self);
      const B kn = ((kh * (mui + fetch(mv.mu, b))) * b.w) * (b.inv_r0 * b.inv_r0);
      const B kp = ((kpf * b.w) * (pi + fetch(p, b))) / b.rr;
      fx = fx + (kn * b.ex - kp * b.rx);
      fy = fy + (kn * b.ey - kp * b.ry);
      tq = tq + kn * (b.rx * b.ey - b.ry * b.ex);
    }
    tq = half * tq;
  }

  template <bool L>
  static void force_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                      const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                      const force_view<Real>& out, std::size_t begin, std::size_t end) {
    const I iota = lane_iota();
    for (std::size_t i = begin; i < end; i += W) {
      B fx, fy, tq;
      pair_sum<L>(nv, mv, s, pc, p, i, iota, fx, fy, tq);
      fx.store_aligned(out.fx + i);
      fy.store_aligned(out.fy + i);
      tq.store_aligned(out.tq + i);
    }
  }

  MPSQUAKE_ALWAYS_INLINE static void advance(const material_view<Real>& mv, const state_view<Real>& s,
                             const velocity_view<Real>& v, const state_out<Real>& o,
                             const B& dt, std::size_t i, const B& fx, const B& fy, const B& tq) {
    const B vx = B::load_aligned(v.vx + i) + dt * (fx * B::load_aligned(mv.inv_m + i));
    const B vy = B::load_aligned(v.vy + i) + dt * (fy * B::load_aligned(mv.inv_m + i));
    const B om = B::load_aligned(v.om + i) + dt * (tq * B::load_aligned(mv.inv_i + i));
    advance_to(s, v, o, dt, i, vx, vy, om);
  }

  // Rayleigh damping, operation for operation as advance_damped in elastic_scalar.cpp
  MPSQUAKE_ALWAYS_INLINE static void advance_damped(const material_view<Real>& mv,
                                                    const state_view<Real>& s,
                                                    const damping_view<Real>& d,
                                                    const velocity_view<Real>& v,
                                                    const state_out<Real>& o, const B& dt,
                                                    std::size_t i, const B& fx, const B& fy,
                                                    const B& tq) {
    const B one(Real(1)), half(Real(0.5));
    const B ha = half * (B::load_aligned(d.alpha + i) * dt);
    const B keep = (one - ha) / (one + ha);
    const B gain = dt / (one + ha);
    const B bdt = B::load_aligned(d.beta + i) / dt;
    const B dx = fx + bdt * (fx - B::load_aligned(d.prev.fx + i));
    const B dy = fy + bdt * (fy - B::load_aligned(d.prev.fy + i));
    const B dq = tq + bdt * (tq - B::load_aligned(d.prev.tq + i));
    fx.store_aligned(d.prev.fx + i);
    fy.store_aligned(d.prev.fy + i);
    tq.store_aligned(d.prev.tq + i);
    const B vx = keep * B::load_aligned(v.vx + i) + gain * (dx * B::load_aligned(mv.inv_m + i));
    const B vy = keep * B::load_aligned(v.vy + i) + gain * (dy * B::load_aligned(mv.inv_m + i));
    const B om = keep * B::load_aligned(v.om + i) + gain * (dq * B::load_aligned(mv.inv_i + i));
    advance_to(s, v, o, dt, i, vx, vy, om);
  }

  MPSQUAKE_ALWAYS_INLINE static void advance_to(const state_view<Real>& s,
                                                const velocity_view<Real>& v,
                                                const state_out<Real>& o, const B& dt,
                                                std::size_t i, const B& vx, const B& vy,
                                                const B& om) {
    const B quarter(Real(0.25));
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

  // the layout is chosen once per call, outside the loops
  static void pressure(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                       const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                       std::size_t b, std::size_t e) {
    nv.lattice_r0x ? pressure_t<true>(nv, mv, s, pc, p, b, e) : pressure_t<false>(nv, mv, s, pc, p, b, e);
  }
  static void force(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                    const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                    const force_view<Real>& out, std::size_t b, std::size_t e) {
    nv.lattice_r0x ? force_t<true>(nv, mv, s, pc, p, out, b, e)
                   : force_t<false>(nv, mv, s, pc, p, out, b, e);
  }

  // ---- the solver's two-pass split (see kernels.hpp: bond_pass and
  // pressure_force_integrate_pass)

  template <bool L>
  static void bond_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                     const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                     const force_view<Real>& f, std::size_t begin, std::size_t end) {
    const B re(pc.re);
    const B kp(pc.k_pressure);
    const B half(Real(0.5));
    const B kh(pc.k_normal * Real(0.5));
    const I iota = lane_iota();
    for (std::size_t i = begin; i < end; i += W) {
      const own o = load_own(s, i);
      const I self = I(index_t<Real>(i)) + iota;
      const B mui = B::load_aligned(mv.mu + i);
      B acc(Real(0)), fx(Real(0)), fy(Real(0)), tq(Real(0));
      for (int k = 0; k < nv.slots; ++k) {
        const kin b = kinematics<L>(nv, s, o, re, k, i, self);
        const B c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
        acc = acc + (b.w * c) * b.inv_r0;
        const B kn = ((kh * (mui + fetch(mv.mu, b))) * b.w) * (b.inv_r0 * b.inv_r0);
        fx = fx + kn * b.ex;
        fy = fy + kn * b.ey;
        tq = tq + kn * (b.rx * b.ey - b.ry * b.ex);
      }
      tq = half * tq;
      ((B(Real(0)) - B::load_aligned(mv.lam + i) * kp) * acc).store_aligned(p + i);
      fx.store_aligned(f.fx + i);
      fy.store_aligned(f.fy + i);
      tq.store_aligned(f.tq + i);
    }
  }

  template <bool L, bool Damped>
  static void pressure_integrate_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                                   const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                   const Real* p, const force_view<Real>& f,
                                   const damping_view<Real>& d,
                                   const velocity_view<Real>& v, const state_out<Real>& o,
                                   const step_params<Real>& sp, const force_view<Real>& store,
                                   std::size_t begin, std::size_t end) {
    const B re(pc.re);
    const B kpf(pc.k_pressure_force);
    const B dt(sp.dt);
    const I iota = lane_iota();
    for (std::size_t i = begin; i < end; i += W) {
      const B uxi = B::load_aligned(s.ux + i), uyi = B::load_aligned(s.uy + i);
      const B pi = B::load_aligned(p + i);
      const I self = I(index_t<Real>(i)) + iota;
      B fx = B::load_aligned(f.fx + i), fy = B::load_aligned(f.fy + i);
      const B tq = B::load_aligned(f.tq + i);
      for (int k = 0; k < nv.slots; ++k) {
        kin b;  // only j, j0 are used here
        locate(nv, k, i, b);
        B r0x, r0y, inv_r0;
        reference<L>(nv, k, i, r0x, r0y, inv_r0);
        const B rx = r0x + (fetch(s.ux, b) - uxi);
        const B ry = r0y + (fetch(s.uy, b) - uyi);
        const B rr = rx * rx + ry * ry;
        const B w = weight<L>(b, re, inv_r0, self);
        const B kp = ((kpf * w) * (pi + fetch(p, b))) / rr;
        fx = fx - kp * rx;
        fy = fy - kp * ry;
      }
      if (store.fx) {
        fx.store_aligned(store.fx + i);
        fy.store_aligned(store.fy + i);
        tq.store_aligned(store.tq + i);
      }
      if constexpr (Damped)
        advance_damped(mv, s, d, v, o, dt, i, fx, fy, tq);
      else
        advance(mv, s, v, o, dt, i, fx, fy, tq);
    }
  }

  static void bond(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                   const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                   const force_view<Real>& f, std::size_t b, std::size_t e) {
    nv.lattice_r0x ? bond_t<true>(nv, mv, s, pc, p, f, b, e) : bond_t<false>(nv, mv, s, pc, p, f, b, e);
  }
  static void pressure_integrate(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                                 const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                 const Real* p, const force_view<Real>& f,
                                 const velocity_view<Real>& v, const state_out<Real>& o,
                                 const step_params<Real>& sp, const force_view<Real>& store,
                                 std::size_t b, std::size_t e) {
    nv.lattice_r0x
        ? pressure_integrate_t<true, false>(nv, mv, s, pc, p, f, {}, v, o, sp, store, b, e)
        : pressure_integrate_t<false, false>(nv, mv, s, pc, p, f, {}, v, o, sp, store, b, e);
  }
  static void pressure_integrate_damped(const neighbour_view<Real>& nv,
                                        const material_view<Real>& mv, const state_view<Real>& s,
                                        const pair_coeffs<Real>& pc, const Real* p,
                                        const force_view<Real>& f, const damping_view<Real>& d,
                                        const velocity_view<Real>& v, const state_out<Real>& o,
                                        const step_params<Real>& sp, std::size_t b,
                                        std::size_t e) {
    nv.lattice_r0x
        ? pressure_integrate_t<true, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, b, e)
        : pressure_integrate_t<false, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, b, e);
  }

  static kernel_table<Real> table() {
    return {&pressure, &force, &integrate, &bond, &pressure_integrate, &pressure_integrate_damped};
  }
};

}  // namespace mpsquake::detail
