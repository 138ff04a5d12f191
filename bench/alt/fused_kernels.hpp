// bench/alt/fused_kernels.hpp: xsimd kernels of the fused full-list
// prototype (see fused.hpp). One TU per instruction set; the packed and i32
// variants use AVX-512 intrinsics and exist only in the AVX-512 TU.
//
// Per slot, the library's kinematics (kernels/elastic_scalar.cpp, same
// operations in the same order), then
//   pass A:  pacc += (w c) inv_r0,  c = (e.r) / sqrt(rr)
//            K = ((k_n mu_ij) w) inv_r0^2;  Fe += K e;  t += (K/2) (r x e)
//            g = ((k_pf w) / rr) r  -> stored per slot
//   pass B:  Fp += (p_i + p_j) g;   f = Fe - Fp;   leapfrog as the library.
// The per-bond pressure force is rounded differently from the library's
// ((k_pf w)(p_i + p_j)) / rr r, so results agree to round-off, not bitwise.
#pragma once
#include <cstddef>
#include <cstdint>
#include <xsimd/xsimd.hpp>

#include "sincos.hpp"  // the library integrator's lane-independent sin/cos (kernels/)
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "fused_table.hpp"

namespace mpsbench::detail {

using namespace mpsquake;

template <class Arch, bool KnSlot, bool Packed, bool I32>
struct fused_simd {
  using B = xsimd::batch<double, Arch>;
  using I = xsimd::batch<std::int64_t, Arch>;
  static constexpr std::size_t W = B::size;
  static constexpr bool narrow = Packed || I32;  // int32 indices
#if defined(__AVX512F__)
  static_assert(!narrow || W == 8, "packed / i32 variants are AVX-512 only");
  struct i32x8 {
    __m256i v;
  };
  using idx_t = std::conditional_t<narrow, i32x8, I>;
#else
  static_assert(!narrow, "packed / i32 variants are AVX-512 only");
  using idx_t = I;
#endif

  static inline idx_t load_idx(const fused_view& v, std::size_t off) {
#if defined(__AVX512F__)
    if constexpr (narrow)
      return idx_t{_mm256_load_si256(reinterpret_cast<const __m256i*>(v.j32 + off))};
    else
#endif
      return I::load_aligned(v.j + off);
  }
  static inline B gather(const double* a, const idx_t& k) {
#if defined(__AVX512F__)
    if constexpr (narrow)
      return B(_mm512_i32gather_pd(k.v, a, 8));
    else
#endif
      return B::gather(a, k);
  }

  struct nbr {
    B ux, uy, qs, qc;
  };
  static inline nbr neighbour(const fused_view& v, const state_view<double>& s, const idx_t& k,
                              std::size_t off) {
#if defined(__AVX512F__)
    if constexpr (Packed) {
      const std::int32_t* jj = v.j32 + off;
      const double* P = v.packed;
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
      (void)k;
      return {B(_mm512_permutex2var_pd(t0, lo, t2)), B(_mm512_permutex2var_pd(t1, lo, t3)),
              B(_mm512_permutex2var_pd(t0, hi, t2)), B(_mm512_permutex2var_pd(t1, hi, t3))};
    } else
#endif
    {
      (void)v;
      (void)off;
      return {gather(s.ux, k), gather(s.uy, k), gather(s.qs, k), gather(s.qc, k)};
    }
  }

  static void pass_a(const fused_view& v, const material_view<double>& mv, const state_view<double>& s,
                     const pair_coeffs<double>& pc, double* p, std::size_t b, std::size_t e) {
    const B re(pc.re), two(2.0), one(1.0), half(0.5), kn0(pc.k_normal), kpf(pc.k_pressure_force),
        kpr(pc.k_pressure);
    for (std::size_t i = b; i < e; i += W) {
      const B uxi = B::load_aligned(s.ux + i), uyi = B::load_aligned(s.uy + i);
      const B qsi = B::load_aligned(s.qs + i), qci = B::load_aligned(s.qc + i);
      const B mui = B::load_aligned(mv.mu + i);
      B pacc(0.0), fx(0.0), fy(0.0), tq(0.0);
      for (int k = 0; k < v.slots; ++k) {
        const std::size_t off = std::size_t(k) * v.stride + i;
        const idx_t kj = load_idx(v, off);
        const nbr n = neighbour(v, s, kj, off);
        const B dux = n.ux - uxi;
        const B duy = n.uy - uyi;
        const B sig = qsi * n.qc + qci * n.qs;
        const B gam = qci * n.qc - qsi * n.qs;
        const B h = two * (sig * sig);
        const B sn = two * (sig * gam);
        const B r0x = B::load_aligned(v.r0x + off);
        const B r0y = B::load_aligned(v.r0y + off);
        const B rx = r0x + dux;
        const B ry = r0y + duy;
        const B ex = (dux + h * r0x) + sn * r0y;
        const B ey = (duy - sn * r0x) + h * r0y;
        const B rr = rx * rx + ry * ry;
        const B inv_r0 = B::load_aligned(v.inv_r0 + off);
        const B w = xsimd::max(re * inv_r0 - one, B(0.0));
        const B c = (ex * rx + ey * ry) / xsimd::sqrt(rr);
        pacc = pacc + (w * c) * inv_r0;
        B kn;
        if constexpr (KnSlot)
          kn = B::load_aligned(v.kn + off);
        else
          kn = ((kn0 * ((mui + gather(mv.mu, kj)) * half)) * w) * (inv_r0 * inv_r0);
        fx = fx + kn * ex;
        fy = fy + kn * ey;
        tq = tq + (half * kn) * (rx * ey - ry * ex);
        const B q = (kpf * w) / rr;
        (q * rx).store_aligned(v.gx + off);
        (q * ry).store_aligned(v.gy + off);
      }
      (-(B::load_aligned(mv.lam + i) * kpr) * pacc).store_aligned(p + i);
      fx.store_aligned(v.fex + i);
      fy.store_aligned(v.fey + i);
      tq.store_aligned(v.tqe + i);
    }
  }

  static inline void pressure_force(const fused_view& v, const double* p, std::size_t i, B& fpx, B& fpy) {
    const B pi = B::load_aligned(p + i);
    fpx = B(0.0);
    fpy = B(0.0);
    for (int k = 0; k < v.slots; ++k) {
      const std::size_t off = std::size_t(k) * v.stride + i;
      const B sp = pi + gather(p, load_idx(v, off));
      fpx = fpx + sp * B::load_aligned(v.gx + off);
      fpy = fpy + sp * B::load_aligned(v.gy + off);
    }
  }

  static void pass_b_eval(const fused_view& v, const double* p, const force_view<double>& f,
                          std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; i += W) {
      B fpx, fpy;
      pressure_force(v, p, i, fpx, fpy);
      (B::load_aligned(v.fex + i) - fpx).store_aligned(f.fx + i);
      (B::load_aligned(v.fey + i) - fpy).store_aligned(f.fy + i);
      B::load_aligned(v.tqe + i).store_aligned(f.tq + i);
    }
  }

  static void pass_b(const fused_view& v, const material_view<double>& mv, const state_view<double>& s,
                     const pair_coeffs<double>&, const double* p, const velocity_view<double>& vel,
                     const state_out<double>& o, double dt_, std::size_t b, std::size_t e) {
    const B dt(dt_);
    const B quarter(0.25);
    for (std::size_t i = b; i < e; i += W) {
      B fpx, fpy;
      pressure_force(v, p, i, fpx, fpy);
      const B fx = B::load_aligned(v.fex + i) - fpx;
      const B fy = B::load_aligned(v.fey + i) - fpy;
      const B tq = B::load_aligned(v.tqe + i);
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
        const __m512d t1 = _mm512_unpackhi_pd(ux, uy);  // x1 y1 x3 y3 | ...
        const __m512d t2 = _mm512_unpacklo_pd(sq, cq);
        const __m512d t3 = _mm512_unpackhi_pd(sq, cq);
        const __m512i a = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
        const __m512i c = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
        double* out = v.packed_out + 4 * i;
        const __m512d u0 = _mm512_permutex2var_pd(t0, a, t2);  // rec 0 | rec 2
        const __m512d u1 = _mm512_permutex2var_pd(t1, a, t3);  // rec 1 | rec 3
        const __m512d u2 = _mm512_permutex2var_pd(t0, c, t2);  // rec 4 | rec 6
        const __m512d u3 = _mm512_permutex2var_pd(t1, c, t3);  // rec 5 | rec 7
        _mm512_store_pd(out + 0, _mm512_shuffle_f64x2(u0, u1, 0x44));   // rec 0, 1
        _mm512_store_pd(out + 8, _mm512_shuffle_f64x2(u0, u1, 0xEE));   // rec 2, 3
        _mm512_store_pd(out + 16, _mm512_shuffle_f64x2(u2, u3, 0x44));  // rec 4, 5
        _mm512_store_pd(out + 24, _mm512_shuffle_f64x2(u2, u3, 0xEE));  // rec 6, 7
      }
#endif
    }
  }

  static fused_table table() { return {W, &pass_a, &pass_b, &pass_b_eval}; }
};

}  // namespace mpsbench::detail
