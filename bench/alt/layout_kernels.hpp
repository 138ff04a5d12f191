// bench/alt/layout_kernels.hpp: the library's elastic kernels
// (kernels/elastic_simd.hpp, same operations in the same order) with the
// neighbour-table offset generalised to base(i) + k * step, optional software
// prefetch, and the fused two-pass step of fused_kernels.hpp on that layout.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <xsimd/xsimd.hpp>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "sincos.hpp"  // the library integrator's lane-independent sin/cos (kernels/)

#include "layout_table.hpp"

namespace mpsbench::detail {

using namespace mpsquake;

// Kn: K_ij streamed per slot (else mu_j gathered); Packed (AVX-512): the
// neighbour state read as 32-byte records (ux, uy, qs, qc) + a 4x8 transpose
// instead of 4 gathers; Recip: one sqrt and one division per slot
// (t = 1/sqrt(rr), c = (e.r) t, w/rr = w t^2) instead of a sqrt and two
// divisions (rounded differently: round-off agreement only).
template <class Arch, bool Blocked, int PF, bool Fused, bool Kn = true, bool Packed = false,
          bool Recip = false>
struct layout_simd {
  using B = xsimd::batch<double, Arch>;
  using I = xsimd::batch<std::int64_t, Arch>;
  static constexpr std::size_t W = B::size;
  static constexpr std::size_t blk = 16;  // particles per block of the blocked layout

  static inline std::size_t base(const layout_view& v, std::size_t i) {
    if constexpr (Blocked)
      return (i / blk) * blk * std::size_t(v.slots) + i % blk;
    else
      return i;
  }
  static inline std::size_t step(const layout_view& v) {
    if constexpr (Blocked)
      return blk;
    else
      return v.stride;
  }
  static inline void prefetch(const layout_view& v, std::size_t i, std::size_t e) {
    if constexpr (PF > 0 && !Blocked) {
      const std::size_t a = i + std::size_t(PF) * W;
      if (a >= e) return;
      for (int k = 0; k < v.slots; ++k) {
        const std::size_t off = std::size_t(k) * v.stride + a;
        __builtin_prefetch(v.j + off, 0, 3);
        __builtin_prefetch(v.r0x + off, 0, 3);
        __builtin_prefetch(v.r0y + off, 0, 3);
        __builtin_prefetch(v.inv_r0 + off, 0, 3);
        if constexpr (Fused) {
          __builtin_prefetch(v.kn + off, 0, 3);
          __builtin_prefetch(v.gx + off, 1, 3);
          __builtin_prefetch(v.gy + off, 1, 3);
        }
      }
    } else {
      (void)v;
      (void)i;
      (void)e;
    }
  }

  struct own {
    B ux, uy, qs, qc;
  };
  struct kin {
    B ex, ey, rx, ry, rr, w, inv_r0;
    I j;
  };

  static inline own load_own(const state_view<double>& s, std::size_t i) {
    return {B::load_aligned(s.ux + i), B::load_aligned(s.uy + i), B::load_aligned(s.qs + i),
            B::load_aligned(s.qc + i)};
  }

  struct nbr {
    B ux, uy, qs, qc;
  };
  static inline nbr neighbour(const layout_view& nv, const state_view<double>& s, const I& j,
                              std::size_t off) {
#if defined(__AVX512F__)
    if constexpr (Packed) {
      static_assert(W == 8, "packed: AVX-512 double only");
      const std::int64_t* jj = nv.j + off;
      const double* P = nv.packed;
      auto rec = [&](int l) { return _mm256_load_pd(P + 4 * std::size_t(jj[l])); };
      const __m512d z0 = _mm512_insertf64x4(_mm512_castpd256_pd512(rec(0)), rec(4), 1);
      const __m512d z1 = _mm512_insertf64x4(_mm512_castpd256_pd512(rec(1)), rec(5), 1);
      const __m512d z2 = _mm512_insertf64x4(_mm512_castpd256_pd512(rec(2)), rec(6), 1);
      const __m512d z3 = _mm512_insertf64x4(_mm512_castpd256_pd512(rec(3)), rec(7), 1);
      const __m512d t0 = _mm512_unpacklo_pd(z0, z1);  // x0 x1 s0 s1 | x4 x5 s4 s5
      const __m512d t1 = _mm512_unpackhi_pd(z0, z1);  // y0 y1 c0 c1 | y4 y5 c4 c5
      const __m512d t2 = _mm512_unpacklo_pd(z2, z3);  // x2 x3 s2 s3 | x6 x7 s6 s7
      const __m512d t3 = _mm512_unpackhi_pd(z2, z3);
      const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
      const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
      (void)s;
      (void)j;
      return {B(_mm512_permutex2var_pd(t0, lo, t2)), B(_mm512_permutex2var_pd(t1, lo, t3)),
              B(_mm512_permutex2var_pd(t0, hi, t2)), B(_mm512_permutex2var_pd(t1, hi, t3))};
    } else
#endif
    {
      static_assert(!Packed, "packed: AVX-512 only");
      (void)nv;
      (void)off;
      return {B::gather(s.ux, j), B::gather(s.uy, j), B::gather(s.qs, j), B::gather(s.qc, j)};
    }
  }

  static inline kin kinematics(const layout_view& nv, const state_view<double>& s, const own& o,
                               const B& re, std::size_t off) {
    const B two(2.0);
    const B one(1.0);
    kin b;
    b.j = I::load_aligned(nv.j + off);
    const nbr n = neighbour(nv, s, b.j, off);
    const B dux = n.ux - o.ux;
    const B duy = n.uy - o.uy;
    const B qsj = n.qs;
    const B qcj = n.qc;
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
    b.w = xsimd::max(re * b.inv_r0 - one, B(0.0));
    return b;
  }

  // ------------------------------------------------ library math (not fused)
  static void pressure_lib(const layout_view& nv, const material_view<double>& mv,
                           const state_view<double>& s, const pair_coeffs<double>& pc, double* p,
                           std::size_t begin, std::size_t end) {
    const B re(pc.re);
    const B kp(pc.k_pressure);
    const std::size_t st = step(nv);
    for (std::size_t i = begin; i < end; i += W) {
      prefetch(nv, i, end);
      const own o = load_own(s, i);
      const std::size_t b0 = base(nv, i);
      B acc(0.0);
      for (int k = 0; k < nv.slots; ++k) {
        const kin b = kinematics(nv, s, o, re, b0 + std::size_t(k) * st);
        const B c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
        acc = acc + (b.w * c) * b.inv_r0;
      }
      const B pi = -(B::load_aligned(mv.lam + i) * kp) * acc;
      pi.store_aligned(p + i);
    }
  }

  static inline void pair_sum(const layout_view& nv, const material_view<double>& mv,
                              const state_view<double>& s, const pair_coeffs<double>& pc,
                              const double* p, std::size_t i, std::size_t end, B& fx, B& fy, B& tq) {
    const B re(pc.re);
    const B half(0.5);
    const B kn0(pc.k_normal);
    const B kpf(pc.k_pressure_force);
    prefetch(nv, i, end);
    const own o = load_own(s, i);
    const B mui = B::load_aligned(mv.mu + i);
    const B pi = B::load_aligned(p + i);
    const std::size_t b0 = base(nv, i), st = step(nv);
    fx = B(0.0);
    fy = B(0.0);
    tq = B(0.0);
    for (int k = 0; k < nv.slots; ++k) {
      const kin b = kinematics(nv, s, o, re, b0 + std::size_t(k) * st);
      const B mub = (mui + B::gather(mv.mu, b.j)) * half;
      const B kn = ((kn0 * mub) * b.w) * (b.inv_r0 * b.inv_r0);
      const B kp = ((kpf * b.w) * (pi + B::gather(p, b.j))) / b.rr;
      fx = fx + (kn * b.ex - kp * b.rx);
      fy = fy + (kn * b.ey - kp * b.ry);
      tq = tq + (half * kn) * (b.rx * b.ey - b.ry * b.ex);
    }
  }

  // ------------------------------------------------------ fused (pass A / B)
  static void pass_a(const layout_view& v, const material_view<double>& mv, const state_view<double>& s,
                     const pair_coeffs<double>& pc, double* p, std::size_t begin, std::size_t end) {
    const B re(pc.re), half(0.5), one(1.0), kpf(pc.k_pressure_force), kpr(pc.k_pressure), kn0(pc.k_normal);
    const std::size_t st = step(v);
    for (std::size_t i = begin; i < end; i += W) {
      prefetch(v, i, end);
      const own o = load_own(s, i);
      const B mui = B::load_aligned(mv.mu + i);
      const std::size_t b0 = base(v, i);
      B pacc(0.0), fx(0.0), fy(0.0), tq(0.0);
      for (int k = 0; k < v.slots; ++k) {
        const std::size_t off = b0 + std::size_t(k) * st;
        const kin b = kinematics(v, s, o, re, off);
        B c, q;
        if constexpr (Recip) {
          const B t = one / xsimd::sqrt(b.rr);
          c = (b.ex * b.rx + b.ey * b.ry) * t;
          q = (kpf * b.w) * (t * t);
        } else {
          c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
          q = (kpf * b.w) / b.rr;
        }
        pacc = pacc + (b.w * c) * b.inv_r0;
        B kn;
        if constexpr (Kn)
          kn = B::load_aligned(v.kn + off);
        else
          kn = ((kn0 * ((mui + B::gather(mv.mu, b.j)) * half)) * b.w) * (b.inv_r0 * b.inv_r0);
        fx = fx + kn * b.ex;
        fy = fy + kn * b.ey;
        tq = tq + (half * kn) * (b.rx * b.ey - b.ry * b.ex);
        (q * b.rx).store_aligned(v.gx + off);
        (q * b.ry).store_aligned(v.gy + off);
      }
      (-(B::load_aligned(mv.lam + i) * kpr) * pacc).store_aligned(p + i);
      fx.store_aligned(v.fex + i);
      fy.store_aligned(v.fey + i);
      tq.store_aligned(v.tqe + i);
    }
  }

  static inline void pass_b_sum(const layout_view& v, const double* p, std::size_t i, B& fx, B& fy, B& tq) {
    const B pi = B::load_aligned(p + i);
    const std::size_t b0 = base(v, i), st = step(v);
    B fpx(0.0), fpy(0.0);
    for (int k = 0; k < v.slots; ++k) {
      const std::size_t off = b0 + std::size_t(k) * st;
      const B sp = pi + B::gather(p, I::load_aligned(v.j + off));
      fpx = fpx + sp * B::load_aligned(v.gx + off);
      fpy = fpy + sp * B::load_aligned(v.gy + off);
    }
    fx = B::load_aligned(v.fex + i) - fpx;
    fy = B::load_aligned(v.fey + i) - fpy;
    tq = B::load_aligned(v.tqe + i);
  }

  // ---------------------------------------------------------- entry points
  static void pressure(const layout_view& v, const material_view<double>& mv, const state_view<double>& s,
                       const pair_coeffs<double>& pc, double* p, std::size_t b, std::size_t e) {
    if constexpr (Fused)
      pass_a(v, mv, s, pc, p, b, e);
    else
      pressure_lib(v, mv, s, pc, p, b, e);
  }

  static void force(const layout_view& v, const material_view<double>& mv, const state_view<double>& s,
                    const pair_coeffs<double>& pc, const double* p, const force_view<double>& out,
                    std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; i += W) {
      B fx, fy, tq;
      if constexpr (Fused)
        pass_b_sum(v, p, i, fx, fy, tq);
      else
        pair_sum(v, mv, s, pc, p, i, e, fx, fy, tq);
      fx.store_aligned(out.fx + i);
      fy.store_aligned(out.fy + i);
      tq.store_aligned(out.tq + i);
    }
  }

  static void force_integrate(const layout_view& v, const material_view<double>& mv,
                              const state_view<double>& s, const pair_coeffs<double>& pc,
                              const double* p, const velocity_view<double>& vel,
                              const state_out<double>& o, double dt_, std::size_t b, std::size_t e) {
    const B dt(dt_);
    const B quarter(0.25);
    for (std::size_t i = b; i < e; i += W) {
      B fx, fy, tq;
      if constexpr (Fused)
        pass_b_sum(v, p, i, fx, fy, tq);
      else
        pair_sum(v, mv, s, pc, p, i, e, fx, fy, tq);
      const B vx = B::load_aligned(vel.vx + i) + dt * (fx * B::load_aligned(mv.inv_m + i));
      const B vy = B::load_aligned(vel.vy + i) + dt * (fy * B::load_aligned(mv.inv_m + i));
      const B om = B::load_aligned(vel.om + i) + dt * (tq * B::load_aligned(mv.inv_i + i));
      vx.store_aligned(vel.vx + i);
      vy.store_aligned(vel.vy + i);
      om.store_aligned(vel.om + i);
      const B ux = B::load_aligned(s.ux + i) + dt * vx;
      const B uy = B::load_aligned(s.uy + i) + dt * vy;
      ux.store_aligned(o.ux + i);
      uy.store_aligned(o.uy + i);
      const B th = B::load_aligned(s.th + i) + dt * om;
      th.store_aligned(o.th + i);
      B sq, cq;
      mpsquake::detail::sincos_generic<double, B>(
          th * quarter, sq, cq, [](const B& x) { return xsimd::nearbyint(x); },
          [](const auto& cnd, const B& x, const B& y) { return xsimd::select(cnd, x, y); });
      sq.store_aligned(o.qs + i);
      cq.store_aligned(o.qc + i);
#if defined(__AVX512F__)
      if constexpr (Packed) {  // records (ux, uy, qs, qc) of particles i..i+7
        const __m512d t0 = _mm512_unpacklo_pd(ux, uy);  // x0 y0 x2 y2 | x4 y4 x6 y6
        const __m512d t1 = _mm512_unpackhi_pd(ux, uy);
        const __m512d t2 = _mm512_unpacklo_pd(sq, cq);
        const __m512d t3 = _mm512_unpackhi_pd(sq, cq);
        const __m512i a = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
        const __m512i c = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
        double* out = v.packed_out + 4 * i;
        const __m512d u0 = _mm512_permutex2var_pd(t0, a, t2);  // rec 0 | rec 2
        const __m512d u1 = _mm512_permutex2var_pd(t1, a, t3);  // rec 1 | rec 3
        const __m512d u2 = _mm512_permutex2var_pd(t0, c, t2);  // rec 4 | rec 6
        const __m512d u3 = _mm512_permutex2var_pd(t1, c, t3);  // rec 5 | rec 7
        _mm512_store_pd(out + 0, _mm512_shuffle_f64x2(u0, u1, 0x44));
        _mm512_store_pd(out + 8, _mm512_shuffle_f64x2(u0, u1, 0xEE));
        _mm512_store_pd(out + 16, _mm512_shuffle_f64x2(u2, u3, 0x44));
        _mm512_store_pd(out + 24, _mm512_shuffle_f64x2(u2, u3, 0xEE));
      }
#endif
    }
  }

  static layout_table table() { return {&pressure, &force, &force_integrate}; }
};

template <class Arch>
layout_table make_layout_table(int variant, int pf) {
  switch (variant) {
    case 0: return layout_simd<Arch, false, 0, false>::table();
    case 1:
      switch (pf) {
        case 1: return layout_simd<Arch, false, 1, false>::table();
        case 2: return layout_simd<Arch, false, 2, false>::table();
        case 8: return layout_simd<Arch, false, 8, false>::table();
        default: return layout_simd<Arch, false, 4, false>::table();
      }
    case 2: return layout_simd<Arch, true, 0, false>::table();
    case 3: return layout_simd<Arch, true, 0, true>::table();
    case 4: return layout_simd<Arch, true, 0, true, true, false, true>::table();
    case 5: return layout_simd<Arch, true, 0, true, false, false, true>::table();
#if defined(__AVX512F__)
    case 6: return layout_simd<Arch, true, 0, true, true, true, false>::table();
    case 7: return layout_simd<Arch, true, 0, true, true, true, true>::table();
    case 8: return layout_simd<Arch, true, 0, true, false, true, true>::table();
#endif
    default: throw std::invalid_argument("layout variant not available for this isa");
  }
}

}  // namespace mpsbench::detail
