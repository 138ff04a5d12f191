// kernels/failure_body.hpp: the failure kernels, written once for any lane
// pack P (see failure.hpp for the physics).
//
// P = scalar_pack<Real> gives the scalar reference twin (failure_scalar.cpp),
// P = simd_pack<Real, Arch> the xsimd version of one instruction set
// (failure_simd.hpp). The source is the same, so the operation order is the
// same; with fma contraction off the two are bitwise equal. Branches are
// selects: every lane computes the slip and break candidates and keeps them
// by mask.
#pragma once
#include <cstddef>
#include <type_traits>

#include "mpsquake/failure.hpp"
#include "pair_terms.hpp"

namespace mpsquake::detail {

template <class Real, class P>
struct failure_body {
  using B = typename P::B;
  using I = typename P::I;
  static constexpr std::size_t W = P::W;

  struct kin {
    I j;
    std::ptrdiff_t j0;  // >= 0: the neighbours are j0 .. j0 + W - 1 (a run), else gathered
    B ex, ey, rx, ry, rr, w, inv_r0, r0x, r0y;
    bond_rotation<B> q;  // h = 1 - cos, sn = sin of theta_ij (pair_terms.hpp)
  };

  // neighbour data of a slot: one contiguous load on a run (nv.runs), else a
  // gather; data movement only, the same values either way
  static inline B fetch(const Real* a, const kin& b) {
    return b.j0 >= 0 ? P::load_run(a + b.j0) : P::gather(a, b.j);
  }

  // u_ij = r_ij - R(theta_ij) r0 with r_ij = sep + (u_j - u_i) (pair_terms.hpp,
  // the slipped form: for r0 = sep the elastic kernels' u bit for bit).
  // off: slot k of the batch at i, nv.at(k, i) (either layout of the view);
  // Lat: sep and inv_r0 from the per-slot constants (bs.slot_*)
  template <bool Lat>
  static inline kin kinematics(const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                               const state_view<Real>& s, const B& uxi, const B& uyi,
                               const B& qsi, const B& qci, std::size_t i, int k,
                               std::size_t off, Real pc_re) {
    kin b;
    b.j = P::load_index(nv.j + off);
    b.j0 = -1;
    if (nv.runs) {
      const std::int32_t r = nv.runs[(i / max_lanes) * std::size_t(nv.slots) + std::size_t(k)];
      if (r >= 0) b.j0 = std::ptrdiff_t(r) + std::ptrdiff_t(i % max_lanes);
    }
    const B dux = fetch(s.ux, b) - uxi;
    const B duy = fetch(s.uy, b) - uyi;
    b.q = rotation_of(qsi, qci, fetch(s.qs, b), fetch(s.qc, b));
    B sx, sy;
    if constexpr (Lat) {
      sx = P::set1(bs.slot_sepx[k]);
      sy = P::set1(bs.slot_sepy[k]);
      b.inv_r0 = P::set1(bs.slot_inv_r0[k]);
    } else {
      sx = P::load(bs.sepx + off);
      sy = P::load(bs.sepy + off);
      b.inv_r0 = P::load(bs.inv_r0 + off);
    }
    if (bs.changed && bs.changed[(i / max_lanes) * std::size_t(nv.slots) + std::size_t(k)] == 0) {
      // as built (see bond_state_view::changed): r0 = sep, w from 1/|r0|
      // exactly as bond_state::from_model computes it
      b.r0x = sx;
      b.r0y = sy;
      const B w0 = P::set1(pc_re) * b.inv_r0 - P::set1(Real(1));
      b.w = P::select(w0 > P::set1(Real(0)), w0, P::set1(Real(0)));
    } else {
      b.r0x = P::load(bs.r0x + off);
      b.r0y = P::load(bs.r0y + off);
      b.w = P::load(bs.w + off);
    }
    b.rx = sx + dux;
    b.ry = sy + duy;
    strain_of(dux, duy, sx, sy, b.r0x, b.r0y, b.q, b.ex, b.ey);
    b.rr = b.rx * b.rx + b.ry * b.ry;
    return b;
  }

  // The surface correction (F: nv.factor, pfactor, pfactor_j at the slot's
  // offset), as elastic_body's pair_w, press_w, press_sum: f w, a w and
  // a_ij p_i + a_ji p_j; without F the uncorrected terms.
  template <bool F>
  static inline B fac(const Real* a, std::size_t off, const B& w) {
    if constexpr (F)
      return w * P::load(a + off);
    else
      return w;
  }
  template <bool F>
  static inline B psum(const neighbour_view<Real>& nv, std::size_t off, const B& pi, const B& pj) {
    if constexpr (F)
      return pi * P::load(nv.pfactor + off) + pj * P::load(nv.pfactor_j + off);
    else
      return pi + pj;
  }

  // fn(factors?, b, e) over [begin, end) cut where neighbour_view::skin
  // changes (as elastic_body::by_layout): groups whose factors are all 1 run
  // without them, the same bits.
  template <class Fn>
  static void by_skin(const neighbour_view<Real>& nv, std::size_t begin, std::size_t end, Fn&& fn) {
    if (!nv.factor || !nv.skin) {
      fn(nv.factor != nullptr, begin, end);
      return;
    }
    std::size_t b = begin;
    while (b < end) {
      const bool sk = nv.skin[b / max_lanes] != 0;
      std::size_t e = (b / max_lanes + 1) * max_lanes;
      while (e < end && (nv.skin[e / max_lanes] != 0) == sk) e += max_lanes;
      e = e < end ? e : end;
      fn(sk, b, e);
      b = e;
    }
  }

  template <bool Lat, bool F>
  static void pressure(const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                       const material_view<Real>& mv, const state_view<Real>& s,
                       const pair_coeffs<Real>& pc, Real* p, std::size_t begin, std::size_t end) {
    const B kp = P::set1(pc.k_pressure);
    for (std::size_t i = begin; i < end; i += W) {
      const B uxi = P::load(s.ux + i), uyi = P::load(s.uy + i);
      const B qsi = P::load(s.qs + i), qci = P::load(s.qc + i);
      B acc = P::set1(Real(0));
      const std::size_t base = nv.slot_base(i), step = nv.slot_step();
      for (int k = 0; k < nv.slots; ++k) {
        const std::size_t off = base + std::size_t(k) * step;
        const kin b = kinematics<Lat>(nv, bs, s, uxi, uyi, qsi, qci, i, k, off, pc.re);
        const B c = (b.ex * b.rx + b.ey * b.ry) / P::sqrt(b.rr);
        acc = acc + (fac<F>(nv.pfactor, off, b.w) * c) * b.inv_r0;
      }
      P::store(p + i, (P::set1(Real(0)) - P::load(mv.lam + i) * kp) * acc);
    }
  }

  // The one function over 100 lines in the kernel library, on purpose: the
  // loop over a lane of particles and their slots keeps the bond's
  // kinematics, stresses, the break test, the slip return and the sums in
  // registers in one body, read top to bottom as Eqs. 31-37 of the spec.
  // Code generation of these bodies is fragile: in the elastic kernel a
  // change of its branch structure alone cost the AVX-512 bond pass 20 %
  // (found and undone in 5e0e0f0). Splitting this body into helpers that
  // pass a dozen lanes by reference is that kind of change, for a few lines
  // under the guideline, so it stays whole.
  template <bool Lat, bool Jump, bool F>
  static void force(const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                    const strength_view<Real>& st, const material_view<Real>& mv,
                    const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                    const body_force_view<Real>& body, const failure_counts<Real>& counts,
                    const force_view<Real>& jump, const force_view<Real>& out, std::size_t begin,
                    std::size_t end) {
    const B zero = P::set1(Real(0)), one = P::set1(Real(1)), half = P::set1(Real(0.5));
    const B two = P::set1(Real(2));
    const B kn0 = P::set1(pc.k_normal);
    const B kpf = P::set1(pc.k_pressure_force);
    for (std::size_t i = begin; i < end; i += W) {
      const B uxi = P::load(s.ux + i), uyi = P::load(s.uy + i);
      const B qsi = P::load(s.qs + i), qci = P::load(s.qc + i);
      const B mui = P::load(mv.mu + i);
      const B pi = P::load(p + i);
      const B ci = P::load(st.coh + i), ti = P::load(st.tanphi + i);
      B fx = zero, fy = zero, tq = zero;
      B jx = zero, jy = zero, jt = zero;
      B nslip = zero, nbrk = zero;
      const std::size_t base = nv.slot_base(i), step = nv.slot_step();
      for (int k = 0; k < nv.slots; ++k) {
        const std::size_t off = base + std::size_t(k) * step;
        kin b = kinematics<Lat>(nv, bs, s, uxi, uyi, qsi, qci, i, k, off, pc.re);
        const B pj = fetch(p, b);
        const B mub = (mui + fetch(mv.mu, b)) * half;
        // stresses of the bond (Eqs. 32, 33)
        const B inv_len = one / P::sqrt(b.rr);  // one division for c and the unit vector
        const B c = (b.ex * b.rx + b.ey * b.ry) * inv_len;
        const B nx = b.rx * inv_len, ny = b.ry * inv_len;
        const B usx = b.ex - c * nx, usy = b.ey - c * ny;
        const B sig_n = (pi + pj) * half - ((two * mub) * c) * b.inv_r0;
        const B cij = (ci + fetch(st.coh, b)) * half;
        const B tij = (ti + fetch(st.tanphi, b)) * half;
        const B tau = ((two * mub) * P::sqrt(usx * usx + usy * usy)) * b.inv_r0;
        const B tmax = cij + P::max(sig_n, zero) * tij;
        const auto intact = b.w > zero;
        const auto brk = P::land(intact, sig_n < P::neg(cij));
        const auto slip = P::land(P::land(intact, P::lnot(brk)), tau > tmax);
        // the exact return onto the cap: r0 += (1 - tmax/tau) R^T u^s; computed
        // only when a lane slips (else every select below keeps its second
        // operand: the same values)
        const bool any_slip = P::any(slip);
        B r0x = b.r0x, r0y = b.r0y, ex = b.ex, ey = b.ey;
        if (any_slip) {
          const B scale = P::select(slip, tmax / P::select(slip, tau, one), one);
          const B kk = one - scale;
          B dx, dy;  // R(theta_ij)^T u^s
          unrotate(b.q, one, usx, usy, dx, dy);
          r0x = P::select(slip, b.r0x + kk * dx, b.r0x);
          r0y = P::select(slip, b.r0y + kk * dy, b.r0y);
          ex = P::select(slip, c * nx + scale * usx, b.ex);
          ey = P::select(slip, c * ny + scale * usy, b.ey);
        }
        const B w = P::select(brk, zero, b.w);
        // stored only where a lane slipped or broke: a quiet step writes no
        // bond state (the same values: an unchanged lane keeps its bits)
        const bool any_brk = P::any(brk);
        if (any_slip || any_brk) {
          P::store(bs.r0x + off, r0x);
          P::store(bs.r0y + off, r0y);
          P::store(bs.w + off, w);
          if (bs.changed) bs.changed[(i / max_lanes) * std::size_t(nv.slots) + std::size_t(k)] = 1;
        }
        nslip = nslip + P::select(slip, one, zero);
        nbrk = nbrk + P::select(brk, one, zero);
        // the force of the updated bond (operation order of force_pass)
        // the surface correction scales the stiffness (f, a), not the stresses
        // above: the criterion sees the corrected p and the bond's own strain
        const B kn = ((kn0 * mub) * fac<F>(nv.factor, off, w)) * (b.inv_r0 * b.inv_r0);
        const B kp = ((kpf * w) * psum<F>(nv, off, pi, pj)) / b.rr;
        const B gx = kn * ex - kp * b.rx;
        const B gy = kn * ey - kp * b.ry;
        const B gt = (half * kn) * (b.rx * ey - b.ry * ex);
        fx = fx + gx;
        fy = fy + gy;
        tq = tq + gt;
        if constexpr (Jump) {
          // a break: the force the bond had before it broke (0 elsewhere; a
          // slip needs no correction: the return keeps the force continuous,
          // on the cap, and the damping then sees its tangent change).
          // Without a break in the batch every lane adds the select's zero.
          if (any_brk) {
            const B kn_o = ((kn0 * mub) * fac<F>(nv.factor, off, b.w)) * (b.inv_r0 * b.inv_r0);
            const B kp_o = ((kpf * b.w) * psum<F>(nv, off, pi, pj)) / b.rr;
            jx = jx + P::select(brk, (kn_o * b.ex - kp_o * b.rx) - gx, zero);
            jy = jy + P::select(brk, (kn_o * b.ey - kp_o * b.ry) - gy, zero);
            jt = jt + P::select(brk, (half * kn_o) * (b.rx * b.ey - b.ry * b.ex) - gt, zero);
          } else {
            jx = jx + zero;
            jy = jy + zero;
            jt = jt + zero;
          }
        }
      }
      if (body.m) {
        const B m = P::load(body.m + i);
        fx = fx + m * P::set1(body.ax);
        fy = fy + m * P::set1(body.ay);
      }
      P::store(out.fx + i, fx);
      P::store(out.fy + i, fy);
      P::store(out.tq + i, tq);
      if (counts.slipped) P::store(counts.slipped + i, nslip);
      if (counts.broken) P::store(counts.broken + i, nbrk);
      if constexpr (Jump) {
        B gx0 = P::load(jump.fx + i) - jx, gy0 = P::load(jump.fy + i) - jy;
        if (body.m) {
          const B m = P::load(body.m + i);
          gx0 = gx0 + m * P::set1(body.dax);
          gy0 = gy0 + m * P::set1(body.day);
        }
        P::store(jump.fx + i, gx0);
        P::store(jump.fy + i, gy0);
        P::store(jump.tq + i, P::load(jump.tq + i) - jt);
      }
    }
  }

  static void force_dispatch(const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                             const strength_view<Real>& st, const material_view<Real>& mv,
                             const state_view<Real>& s, const pair_coeffs<Real>& pc,
                             const Real* p, const body_force_view<Real>& body,
                             const failure_counts<Real>& counts, const force_view<Real>& jump,
                             const force_view<Real>& out, std::size_t begin, std::size_t end) {
    const bool lat = bs.slot_sepx != nullptr;
    using T = std::true_type;
    using N = std::false_type;
    by_skin(nv, begin, end, [&](bool fac, std::size_t b0, std::size_t e0) {
      auto go = [&](auto L, auto J, auto F) {
        force<L.value, J.value, F.value>(nv, bs, st, mv, s, pc, p, body, counts, jump, out, b0, e0);
      };
      if (fac) {
        if (jump.fx) {
          if (lat) go(T{}, T{}, T{}); else go(N{}, T{}, T{});
        } else {
          if (lat) go(T{}, N{}, T{}); else go(N{}, N{}, T{});
        }
      } else if (jump.fx) {
        if (lat) go(T{}, T{}, N{}); else go(N{}, T{}, N{});
      } else {
        if (lat) go(T{}, N{}, N{}); else go(N{}, N{}, N{});
      }
    });
  }

  static void pressure_dispatch(const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                                const material_view<Real>& mv, const state_view<Real>& s,
                                const pair_coeffs<Real>& pc, Real* p, std::size_t begin,
                                std::size_t end) {
    by_skin(nv, begin, end, [&](bool fac, std::size_t b0, std::size_t e0) {
      if (fac) {
        if (bs.slot_sepx)
          pressure<true, true>(nv, bs, mv, s, pc, p, b0, e0);
        else
          pressure<false, true>(nv, bs, mv, s, pc, p, b0, e0);
      } else if (bs.slot_sepx) {
        pressure<true, false>(nv, bs, mv, s, pc, p, b0, e0);
      } else {
        pressure<false, false>(nv, bs, mv, s, pc, p, b0, e0);
      }
    });
  }
};

template <class Real>
struct failure_table {
  void (*pressure)(const neighbour_view<Real>&, const bond_state_view<Real>&,
                   const material_view<Real>&, const state_view<Real>&, const pair_coeffs<Real>&,
                   Real*, std::size_t, std::size_t) = nullptr;
  void (*force)(const neighbour_view<Real>&, const bond_state_view<Real>&,
                const strength_view<Real>&, const material_view<Real>&, const state_view<Real>&,
                const pair_coeffs<Real>&, const Real*, const body_force_view<Real>&,
                const failure_counts<Real>&, const force_view<Real>&, const force_view<Real>&,
                std::size_t, std::size_t) = nullptr;
};

template <class Real, class P>
failure_table<Real> make_failure_table() {
  return {&failure_body<Real, P>::pressure_dispatch, &failure_body<Real, P>::force_dispatch};
}

template <class Real> failure_table<Real> failure_scalar_table();
template <class Real> failure_table<Real> failure_sse2_table();
template <class Real> failure_table<Real> failure_avx2_table();
template <class Real> failure_table<Real> failure_avx512_table();

}  // namespace mpsquake::detail
