// kernels/elastic_body.hpp: the elastic kernels (kernels.hpp), written once
// for any lane pack P (lane_pack.hpp): P = scalar_pack<Real> is the scalar
// reference twin (elastic_scalar.cpp), P = simd_pack<Real, Arch> the kernel
// of one instruction set (elastic_<isa>.cpp). One source, so the operation
// order is the same; with fma contraction off and the lane-independent
// sin/cos of sincos.hpp every kernel equals its twin bit for bit.
//
// Lanes: lane l of a batch is particle i + l of the model's order (rows or
// Morton); per-particle data and the blocked neighbour tables (slot k of
// particle i at nv.at(k, i)) are loaded aligned, the neighbours' data as a
// contiguous run where the run table has one, else gathered by index. The
// tables are full lists, so a batch writes only its own particles: no
// scatter, no colouring, no atomics, and any partition of the particle range
// gives bitwise the same result.
//
// Padding: slots beyond a particle's bond count point at the particle itself
// with |r0| = re, so w = 0 exactly and the slot adds +0 to every sum; padding
// particles have inv_m = inv_i = 0 and never move.
#pragma once
#include <cstddef>
#include <type_traits>

#include "kernel_table.hpp"
#include "pair_terms.hpp"
#include "sincos.hpp"

#if !defined(MPSQUAKE_ALWAYS_INLINE)
#if defined(__GNUC__)
#define MPSQUAKE_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define MPSQUAKE_ALWAYS_INLINE inline
#endif
#endif

namespace mpsquake::detail {

template <class Real, class P>
struct elastic_body {
  using B = typename P::B;
  using I = typename P::I;
  using S = typename P::S;
  static constexpr std::size_t W = P::W;

  struct own {
    B ux, uy, qs, qc;
  };
  // Bond kinematics of slot k of the batch (Eqs. 1-4, pair_terms.hpp)
  struct kin {
    B ex, ey;  // u_ij, the rigid rotation removed
    B rx, ry;  // r_ij
    B rr;      // |r_ij|^2
    B w;       // weight max(re/|r0| - 1, 0) (Eq. 10)
    B inv_r0;
    I j;                // the lanes' neighbours (a row of the table, or the index)
    std::ptrdiff_t j0;  // >= 0: neighbours are j0 .. j0 + W - 1 (contiguous), else gathered
  };

  // neighbour data of a slot: one contiguous load when the run table says the
  // lanes' neighbours are consecutive (Run, b.j0 >= 0), else a gather (the
  // same values). The kernels test b.j0 once per slot and run the slot's body
  // for one case or the other, so that a run is all contiguous loads.
  template <bool Run>
  MPSQUAKE_ALWAYS_INLINE static B fetch(const Real* a, const kin& b) {
    if constexpr (Run)
      return P::load_run(a + b.j0);
    else
      return P::gather(a, b.j);
  }

  MPSQUAKE_ALWAYS_INLINE static own load_own(const state_view<Real>& s, std::size_t i) {
    return {P::load(s.ux + i), P::load(s.uy + i), P::load(s.qs + i), P::load(s.qc + i)};
  }

  // Where slot k of the batch at i finds its neighbours: a contiguous run
  // (j0 >= 0, from the run table) or the indices for a gather.
  MPSQUAKE_ALWAYS_INLINE static void locate(const neighbour_view<Real>& nv, int k, std::size_t i,
                                            kin& b) {
    b.j0 = -1;
    if (nv.runs) {
      const std::int32_t r = nv.runs[(i / max_lanes) * std::size_t(nv.slots) + std::size_t(k)];
      if (r >= 0) b.j0 = std::ptrdiff_t(r) + std::ptrdiff_t(i % max_lanes);
    }
    b.j = P::load_index(nv.j + nv.at(k, i));
  }

  // Reference vector and 1/|r0| of slot k: per-slot constants (lattice
  // layout) or per-slot arrays (general layout).
  template <bool Lattice>
  MPSQUAKE_ALWAYS_INLINE static void reference(const neighbour_view<Real>& nv, int k,
                                               std::size_t i, B& r0x, B& r0y, B& inv_r0) {
    if constexpr (Lattice) {
      r0x = P::set1(nv.lattice_r0x[k]);
      r0y = P::set1(nv.lattice_r0y[k]);
      inv_r0 = P::set1(nv.lattice_inv_r0[k]);
    } else {
      const std::size_t off = nv.at(k, i);
      r0x = P::load(nv.r0x + off);
      r0y = P::load(nv.r0y + off);
      inv_r0 = P::load(nv.inv_r0 + off);
    }
  }

  // Weight w = max(re/|r0| - 1, 0) (Eq. 10), so general padding slots (just
  // outside re) weigh 0; also 0 for a missing neighbour of the lattice layout
  // (a slot pointing at its own particle; a contiguous run never does).
  template <bool Lattice, bool Run>
  MPSQUAKE_ALWAYS_INLINE static B weight(const kin& b, const B& re, const B& inv_r0, const S& self) {
    B w = P::max(re * inv_r0 - P::set1(Real(1)), P::set1(Real(0)));
    if constexpr (Lattice && !Run) w = P::zero_where_self(w, b.j, self);
    return w;
  }

  // The surface correction (F, neighbour_view::factor): the pair weight
  // f_ij w (Eqs. 8, 9), i's pressure weight a_ij w (Eq. 13) and the pressure
  // force's a_ij p_i + a_ji p_j (Eq. 12) of slot k. Without F: w, w and
  // p_i + p_j, the uncorrected terms (and the same bits where the factors
  // are 1).
  template <bool F>
  MPSQUAKE_ALWAYS_INLINE static B pair_w(const neighbour_view<Real>& nv, int k, std::size_t i, const B& w) {
    if constexpr (F)
      return w * P::load(nv.factor + nv.at(k, i));
    else
      return w;
  }
  template <bool F>
  MPSQUAKE_ALWAYS_INLINE static B press_w(const neighbour_view<Real>& nv, int k, std::size_t i, const B& w) {
    if constexpr (F)
      return w * P::load(nv.pfactor + nv.at(k, i));
    else
      return w;
  }
  template <bool F>
  MPSQUAKE_ALWAYS_INLINE static B press_sum(const neighbour_view<Real>& nv, int k, std::size_t i,
                                            const B& pi, const B& pj) {
    if constexpr (F)
      return pi * P::load(nv.pfactor + nv.at(k, i)) + pj * P::load(nv.pfactor_j + nv.at(k, i));
    else
      return pi + pj;
  }

  // Runs fn(L, F, b, e) with the layout (lattice or general) and the surface
  // factors (used or not) as compile-time constants, chosen once per call.
  // With factors, the range is cut at the groups of max_lanes particles
  // where neighbour_view::skin changes: groups whose factors are all 1 run
  // the uncorrected body (the same bits: w 1 = w, p_i 1 + p_j 1 = p_i + p_j),
  // the skin's the corrected one. Any partition of the range gives bitwise
  // the same result (the kernels write only their own particles).
  template <class Fn>
  MPSQUAKE_ALWAYS_INLINE static void by_layout(const neighbour_view<Real>& nv, std::size_t begin,
                                               std::size_t end, Fn&& fn) {
    using T = std::true_type;
    using N = std::false_type;
    auto run = [&](auto L) {
      if (!nv.factor) {
        fn(L, N{}, begin, end);
        return;
      }
      if (!nv.skin) {
        fn(L, T{}, begin, end);
        return;
      }
      std::size_t b = begin;
      while (b < end) {
        const bool sk = nv.skin[b / max_lanes] != 0;
        std::size_t e = (b / max_lanes + 1) * max_lanes;
        while (e < end && (nv.skin[e / max_lanes] != 0) == sk) e += max_lanes;
        e = e < end ? e : end;
        if (sk)
          fn(L, T{}, b, e);
        else
          fn(L, N{}, b, e);
        b = e;
      }
    };
    if (nv.lattice_r0x)
      run(T{});
    else
      run(N{});
  }

  // the kinematics of slot k, b located (locate) with b.j0 >= 0 iff Run
  template <bool Lattice, bool Run>
  MPSQUAKE_ALWAYS_INLINE static void kinematics(const neighbour_view<Real>& nv, const state_view<Real>& s,
                                                const own& o, const B& re, int k, std::size_t i,
                                                const S& self, kin& b) {
    const B dux = fetch<Run>(s.ux, b) - o.ux;
    const B duy = fetch<Run>(s.uy, b) - o.uy;
    const bond_rotation<B> q = rotation_of(o.qs, o.qc, fetch<Run>(s.qs, b), fetch<Run>(s.qc, b));
    B r0x, r0y;
    reference<Lattice>(nv, k, i, r0x, r0y, b.inv_r0);
    b.rx = r0x + dux;
    b.ry = r0y + duy;
    strain_of(dux, duy, r0x, r0y, q, b.ex, b.ey);
    b.rr = b.rx * b.rx + b.ry * b.ry;
    b.w = weight<Lattice, Run>(b, re, b.inv_r0, self);
  }

  // Runs body<Run>() for slot k of the batch at i, located: once for a
  // contiguous run, once for a gather.
  template <class Body>
  MPSQUAKE_ALWAYS_INLINE static void for_slot(const neighbour_view<Real>& nv, int k, std::size_t i,
                                              kin& b, Body&& body) {
    locate(nv, k, i, b);
    if (b.j0 >= 0)
      body(std::true_type{});
    else
      body(std::false_type{});
  }

  // p_i (Eq. 13) from c_ij (Eq. 5); 0 - x as xsimd negates
  template <bool L, bool F>
  static void pressure_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                         const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                         std::size_t begin, std::size_t end) {
    const B re = P::set1(pc.re);
    const B kp = P::set1(pc.k_pressure);
    const S lanes = P::lanes();
    for (std::size_t i = begin; i < end; i += W) {
      const own o = load_own(s, i);
      const S self = P::self(i, lanes);  // lattice layout: own index per lane
      B acc = P::set1(Real(0));
      for (int k = 0; k < nv.slots; ++k) {
        kin b;
        for_slot(nv, k, i, b, [&](auto run) {
          kinematics<L, decltype(run)::value>(nv, s, o, re, k, i, self, b);
          const B c = (b.ex * b.rx + b.ey * b.ry) / P::sqrt(b.rr);
          acc = acc + (press_w<F>(nv, k, i, b.w) * c) * b.inv_r0;
        });
      }
      P::store(p + i, (P::set1(Real(0)) - P::load(mv.lam + i) * kp) * acc);
    }
  }

  // Restoring force and torque of the batch (Eqs. 8, 9, 12, 16):
  // (k_n / 2) (mu_i + mu_j) == k_n ((mu_i + mu_j) / 2) bitwise
  template <bool L, bool F>
  MPSQUAKE_ALWAYS_INLINE static void pair_sum(const neighbour_view<Real>& nv,
                                              const material_view<Real>& mv,
                                              const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                              const Real* p, std::size_t i, const S& lanes, B& fx,
                                              B& fy, B& tq) {
    const B re = P::set1(pc.re);
    const B half = P::set1(Real(0.5));
    const B kh = P::set1(pc.k_normal * Real(0.5));
    const B kpf = P::set1(pc.k_pressure_force);
    const own o = load_own(s, i);
    const S self = P::self(i, lanes);
    const B mui = P::load(mv.mu + i);
    const B pi = P::load(p + i);
    fx = P::set1(Real(0));
    fy = P::set1(Real(0));
    tq = P::set1(Real(0));
    for (int k = 0; k < nv.slots; ++k) {
      kin b;
      for_slot(nv, k, i, b, [&](auto run) {
        constexpr bool R = decltype(run)::value;
        kinematics<L, R>(nv, s, o, re, k, i, self, b);
        const B kn = ((kh * (mui + fetch<R>(mv.mu, b))) * pair_w<F>(nv, k, i, b.w)) * (b.inv_r0 * b.inv_r0);
        const B kp = ((kpf * b.w) * press_sum<F>(nv, k, i, pi, fetch<R>(p, b))) / b.rr;
        fx = fx + (kn * b.ex - kp * b.rx);
        fy = fy + (kn * b.ey - kp * b.ry);
        tq = tq + kn * (b.rx * b.ey - b.ry * b.ex);
      });
    }
    tq = half * tq;
  }

  template <bool L, bool F>
  static void force_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                      const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                      const force_view<Real>& out, std::size_t begin, std::size_t end) {
    const S lanes = P::lanes();
    for (std::size_t i = begin; i < end; i += W) {
      B fx, fy, tq;
      pair_sum<L, F>(nv, mv, s, pc, p, i, lanes, fx, fy, tq);
      P::store(out.fx + i, fx);
      P::store(out.fy + i, fy);
      P::store(out.tq + i, tq);
    }
  }

  // Leapfrog (Eqs. 17-20): v_{n+1/2} = v_{n-1/2} + dt f_n / m;
  // u_{n+1} = u_n + dt v_{n+1/2}; sin and cos of theta/4 for the next step.
  MPSQUAKE_ALWAYS_INLINE static void advance_to(const state_view<Real>& s,
                                                const velocity_view<Real>& v,
                                                const state_out<Real>& o, const B& dt,
                                                std::size_t i, const B& vx, const B& vy,
                                                const B& om) {
    const B quarter = P::set1(Real(0.25));
    P::store(v.vx + i, vx);
    P::store(v.vy + i, vy);
    P::store(v.om + i, om);
    P::store(o.ux + i, P::load(s.ux + i) + dt * vx);
    P::store(o.uy + i, P::load(s.uy + i) + dt * vy);
    const B th = P::load(s.th + i) + dt * om;
    P::store(o.th + i, th);
    B sq, cq;
    sincos_generic<Real, B>(
        th * quarter, sq, cq, [](const B& x) { return P::nearby(x); },
        [](const auto& cnd, const B& a, const B& b) { return P::select(cnd, a, b); });
    P::store(o.qs + i, sq);
    P::store(o.qc + i, cq);
  }

  MPSQUAKE_ALWAYS_INLINE static void advance(const material_view<Real>& mv, const state_view<Real>& s,
                                             const velocity_view<Real>& v, const state_out<Real>& o,
                                             const B& dt, std::size_t i, const B& fx, const B& fy,
                                             const B& tq) {
    const B vx = P::load(v.vx + i) + dt * (fx * P::load(mv.inv_m + i));
    const B vy = P::load(v.vy + i) + dt * (fy * P::load(mv.inv_m + i));
    const B om = P::load(v.om + i) + dt * (tq * P::load(mv.inv_i + i));
    advance_to(s, v, o, dt, i, vx, vy, om);
  }

  // Rayleigh damping (Eqs. 25-30; kernels.hpp,
  // pressure_force_integrate_damped_pass): the stiffness part from the
  // force difference, the mass part on the centred velocity.
  MPSQUAKE_ALWAYS_INLINE static void advance_damped(const material_view<Real>& mv,
                                                    const state_view<Real>& s,
                                                    const damping_view<Real>& d,
                                                    const velocity_view<Real>& v,
                                                    const state_out<Real>& o, const B& dt,
                                                    std::size_t i, const B& fx, const B& fy,
                                                    const B& tq) {
    const B one = P::set1(Real(1)), half = P::set1(Real(0.5));
    const B ha = half * (P::load(d.alpha + i) * dt);
    const B keep = (one - ha) / (one + ha);
    const B gain = dt / (one + ha);
    const B bdt = P::load(d.beta + i) / dt;
    const B dx = fx + bdt * (fx - P::load(d.prev.fx + i));
    const B dy = fy + bdt * (fy - P::load(d.prev.fy + i));
    const B dq = tq + bdt * (tq - P::load(d.prev.tq + i));
    P::store(d.prev.fx + i, fx);
    P::store(d.prev.fy + i, fy);
    P::store(d.prev.tq + i, tq);
    const B vx = keep * P::load(v.vx + i) + gain * (dx * P::load(mv.inv_m + i));
    const B vy = keep * P::load(v.vy + i) + gain * (dy * P::load(mv.inv_m + i));
    const B om = keep * P::load(v.om + i) + gain * (dq * P::load(mv.inv_i + i));
    advance_to(s, v, o, dt, i, vx, vy, om);
  }

  // The bond form (damping_view): the stiffness part from the difference of
  // g_beta (the damping model's restoring force, gx, gy, gq) between this
  // step and the previous one (d.prev, replaced), F_d = F + (g_beta^n -
  // g_beta^{n-1}) / dt; the mass part as in advance_damped.
  MPSQUAKE_ALWAYS_INLINE static void advance_damped_bond(
      const material_view<Real>& mv, const state_view<Real>& s, const damping_view<Real>& d,
      const velocity_view<Real>& v, const state_out<Real>& o, const B& dt, std::size_t i,
      const B& fx, const B& fy, const B& tq, const B& gx, const B& gy, const B& gq) {
    const B one = P::set1(Real(1)), half = P::set1(Real(0.5));
    const B ha = half * (P::load(d.alpha + i) * dt);
    const B keep = (one - ha) / (one + ha);
    const B gain = dt / (one + ha);
    const B dx = fx + (gx - P::load(d.prev.fx + i)) / dt;
    const B dy = fy + (gy - P::load(d.prev.fy + i)) / dt;
    const B dq = tq + (gq - P::load(d.prev.tq + i)) / dt;
    P::store(d.prev.fx + i, gx);
    P::store(d.prev.fy + i, gy);
    P::store(d.prev.tq + i, gq);
    const B vx = keep * P::load(v.vx + i) + gain * (dx * P::load(mv.inv_m + i));
    const B vy = keep * P::load(v.vy + i) + gain * (dy * P::load(mv.inv_m + i));
    const B om = keep * P::load(v.om + i) + gain * (dq * P::load(mv.inv_i + i));
    advance_to(s, v, o, dt, i, vx, vy, om);
  }

  static void integrate(const material_view<Real>& mv, const state_view<Real>& s,
                        const force_view<Real>& f, const velocity_view<Real>& v,
                        const state_out<Real>& o, const step_params<Real>& sp, std::size_t begin,
                        std::size_t end) {
    const B dt = P::set1(sp.dt);
    for (std::size_t i = begin; i < end; i += W)
      advance(mv, s, v, o, dt, i, P::load(f.fx + i), P::load(f.fy + i), P::load(f.tq + i));
  }

  // the layout is chosen once per call, outside the loops
  static void pressure(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                       const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                       std::size_t b, std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      pressure_t<L.value, F.value>(nv, mv, s, pc, p, b0, e0);
    });
  }
  static void force(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                    const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                    const force_view<Real>& out, std::size_t b, std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      force_t<L.value, F.value>(nv, mv, s, pc, p, out, b0, e0);
    });
  }

  // ---- the solver's two-pass split (kernels.hpp: bond_pass and
  // pressure_force_integrate_pass): pass 1 forms the pressure and the elastic
  // pair force and torque from one evaluation of the bond kinematics; pass 2
  // adds the pressure force, which needs the neighbours' p (only r_ij, no
  // rotation), and integrates.

  // Bd (bond-form damping, damping_view): bd_full: the same bonds also give
  // p_beta and the elastic pair part of g_beta, the damping model's (moduli
  // d.mu, d.lam), into d.p and d.g; bd_p (a fast tile): only p_beta, which
  // the full tiles among the neighbours gather; bd_none: exactly the
  // undamped body. p and f are bitwise the same in all three.
  static constexpr int bd_none = 0, bd_p = 1, bd_full = 2;
  template <bool L, bool F, int Bd = bd_none>
  static void bond_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                     const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                     const force_view<Real>& f, std::size_t begin, std::size_t end,
                     const damping_view<Real>& d = {}) {
    const B re = P::set1(pc.re);
    const B kp = P::set1(pc.k_pressure);
    const B half = P::set1(Real(0.5));
    const B kh = P::set1(pc.k_normal * Real(0.5));
    const S lanes = P::lanes();
    for (std::size_t i = begin; i < end; i += W) {
      const own o = load_own(s, i);
      const S self = P::self(i, lanes);
      const B mui = P::load(mv.mu + i);
      B acc = P::set1(Real(0)), fx = P::set1(Real(0)), fy = P::set1(Real(0)), tq = P::set1(Real(0));
      B mubi{}, gx{}, gy{}, gq{};
      if constexpr (Bd == bd_full) {
        mubi = P::load(d.mu + i);
        gx = gy = gq = P::set1(Real(0));
      }
      for (int k = 0; k < nv.slots; ++k) {
        kin b;
        for_slot(nv, k, i, b, [&](auto run) {
          constexpr bool R = decltype(run)::value;
          kinematics<L, R>(nv, s, o, re, k, i, self, b);
          const B c = (b.ex * b.rx + b.ey * b.ry) / P::sqrt(b.rr);
          acc = acc + (press_w<F>(nv, k, i, b.w) * c) * b.inv_r0;
          const B wp = pair_w<F>(nv, k, i, b.w);
          const B kn = ((kh * (mui + fetch<R>(mv.mu, b))) * wp) * (b.inv_r0 * b.inv_r0);
          const B rxe = b.rx * b.ey - b.ry * b.ex;
          fx = fx + kn * b.ex;
          fy = fy + kn * b.ey;
          tq = tq + kn * rxe;
          if constexpr (Bd == bd_full) {
            const B kb = ((kh * (mubi + fetch<R>(d.mu, b))) * wp) * (b.inv_r0 * b.inv_r0);
            gx = gx + kb * b.ex;
            gy = gy + kb * b.ey;
            gq = gq + kb * rxe;
          }
        });
      }
      tq = half * tq;
      P::store(p + i, (P::set1(Real(0)) - P::load(mv.lam + i) * kp) * acc);
      P::store(f.fx + i, fx);
      P::store(f.fy + i, fy);
      P::store(f.tq + i, tq);
      if constexpr (Bd != bd_none) P::store(d.p + i, (P::set1(Real(0)) - P::load(d.lam + i) * kp) * acc);
      if constexpr (Bd == bd_full) {
        P::store(d.g.fx + i, gx);
        P::store(d.g.fy + i, gy);
        P::store(d.g.tq + i, half * gq);
      }
    }
  }

  template <bool L, bool F, bool Damped, bool Bd = false>
  static void pressure_integrate_t(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                                   const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                   const Real* p, const force_view<Real>& f,
                                   const damping_view<Real>& d, const velocity_view<Real>& v,
                                   const state_out<Real>& o, const step_params<Real>& sp,
                                   const force_view<Real>& store, std::size_t begin,
                                   std::size_t end) {
    const B re = P::set1(pc.re);
    const B kpf = P::set1(pc.k_pressure_force);
    const B dt = P::set1(sp.dt);
    const S lanes = P::lanes();
    for (std::size_t i = begin; i < end; i += W) {
      const B uxi = P::load(s.ux + i), uyi = P::load(s.uy + i);
      const B pi = P::load(p + i);
      const S self = P::self(i, lanes);
      B fx = P::load(f.fx + i), fy = P::load(f.fy + i);
      const B tq = P::load(f.tq + i);
      B pbi{}, gx{}, gy{};
      if constexpr (Bd) {
        pbi = P::load(d.p + i);
        gx = P::load(d.g.fx + i);
        gy = P::load(d.g.fy + i);
      }
      for (int k = 0; k < nv.slots; ++k) {
        kin b;  // only j, j0 are used here
        for_slot(nv, k, i, b, [&](auto run) {
          constexpr bool R = decltype(run)::value;
          B r0x, r0y, inv_r0;
          reference<L>(nv, k, i, r0x, r0y, inv_r0);
          const B rx = r0x + (fetch<R>(s.ux, b) - uxi);
          const B ry = r0y + (fetch<R>(s.uy, b) - uyi);
          const B rr = rx * rx + ry * ry;
          const B w = weight<L, R>(b, re, inv_r0, self);
          const B kp = ((kpf * w) * press_sum<F>(nv, k, i, pi, fetch<R>(p, b))) / rr;
          fx = fx - kp * rx;
          fy = fy - kp * ry;
          if constexpr (Bd) {
            const B kb = ((kpf * w) * press_sum<F>(nv, k, i, pbi, fetch<R>(d.p, b))) / rr;
            gx = gx - kb * rx;
            gy = gy - kb * ry;
          }
        });
      }
      if (store.fx) {
        P::store(store.fx + i, fx);
        P::store(store.fy + i, fy);
        P::store(store.tq + i, tq);
      }
      if constexpr (Bd)
        advance_damped_bond(mv, s, d, v, o, dt, i, fx, fy, tq, gx, gy, P::load(d.g.tq + i));
      else if constexpr (Damped)
        advance_damped(mv, s, d, v, o, dt, i, fx, fy, tq);
      else
        advance(mv, s, v, o, dt, i, fx, fy, tq);
    }
  }

  static void bond(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                   const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                   const force_view<Real>& f, std::size_t b, std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      bond_t<L.value, F.value>(nv, mv, s, pc, p, f, b0, e0);
    });
  }
  static void pressure_integrate(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                                 const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                 const Real* p, const force_view<Real>& f,
                                 const velocity_view<Real>& v, const state_out<Real>& o,
                                 const step_params<Real>& sp, const force_view<Real>& store,
                                 std::size_t b, std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      pressure_integrate_t<L.value, F.value, false>(nv, mv, s, pc, p, f, {}, v, o, sp, store, b0, e0);
    });
  }
  static void pressure_integrate_damped(const neighbour_view<Real>& nv,
                                        const material_view<Real>& mv, const state_view<Real>& s,
                                        const pair_coeffs<Real>& pc, const Real* p,
                                        const force_view<Real>& f, const damping_view<Real>& d,
                                        const velocity_view<Real>& v, const state_out<Real>& o,
                                        const step_params<Real>& sp, std::size_t b,
                                        std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      pressure_integrate_t<L.value, F.value, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, b0, e0);
    });
  }

  // The bond form by tiles (damping_view::full): full tiles the bond form,
  // fast tiles the particle form's arithmetic (and p_beta where a full tile
  // gathers it), equal to it in exact arithmetic there (views.hpp). The
  // tiles are groups of max_lanes, so every instruction set and every
  // partition makes the same choice.
  static void bond_damped(const neighbour_view<Real>& nv, const material_view<Real>& mv,
                          const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                          const force_view<Real>& f, const damping_view<Real>& d, std::size_t b,
                          std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      for_damping_tiles(d.full, b0, e0, [&](damping_tile t, std::size_t b1, std::size_t e1) {
        if (t == tile_full)
          bond_t<L.value, F.value, bd_full>(nv, mv, s, pc, p, f, b1, e1, d);
        else if (t == tile_fast_pbeta)
          bond_t<L.value, F.value, bd_p>(nv, mv, s, pc, p, f, b1, e1, d);
        else
          bond_t<L.value, F.value>(nv, mv, s, pc, p, f, b1, e1);
      });
    });
  }
  static void pressure_integrate_bond_damped(const neighbour_view<Real>& nv,
                                             const material_view<Real>& mv,
                                             const state_view<Real>& s, const pair_coeffs<Real>& pc,
                                             const Real* p, const force_view<Real>& f,
                                             const damping_view<Real>& d,
                                             const velocity_view<Real>& v, const state_out<Real>& o,
                                             const step_params<Real>& sp, std::size_t b,
                                             std::size_t e) {
    by_layout(nv, b, e, [&](auto L, auto F, std::size_t b0, std::size_t e0) {
      for_damping_tiles(d.full, b0, e0, [&](damping_tile t, std::size_t b1, std::size_t e1) {
        if (t == tile_full)  // F_d = F + (g_beta^n - g_beta^{n-1}) / dt, prev: g_beta
          pressure_integrate_t<L.value, F.value, true, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, b1, e1);
        else  // F_d = F + (beta_i / dt)(F^n - F^{n-1}), prev: F
          pressure_integrate_t<L.value, F.value, true>(nv, mv, s, pc, p, f, d, v, o, sp, {}, b1, e1);
      });
    });
  }

  static kernel_table<Real> table() {
    return {&pressure, &force, &integrate, &bond, &pressure_integrate, &pressure_integrate_damped,
            &bond_damped, &pressure_integrate_bond_damped};
  }
};

}  // namespace mpsquake::detail
