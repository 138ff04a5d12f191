// kernels/lane_pack_simd.hpp: the lane pack of one xsimd instruction set
// (see lane_pack.hpp). Included by the translation units of one instruction
// set each (elastic_<isa>.cpp, failure_<isa>.cpp), compiled with its flags;
// every function is a template on the architecture, so instantiations for
// different sets never collide.
#pragma once
#include <cstddef>
#include <type_traits>
#include <xsimd/xsimd.hpp>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "lane_pack.hpp"

#if defined(__GNUC__)
#define MPSQUAKE_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define MPSQUAKE_ALWAYS_INLINE inline
#endif

namespace mpsquake::detail {

template <class Real, class Arch>
struct simd_pack {
  using B = xsimd::batch<Real, Arch>;
  using IB = xsimd::batch<index_t<Real>, Arch>;
  using I = const index_t<Real>*;  // the lanes' row of the neighbour table
  using S = IB;                    // the lanes' own indices
  using M = typename B::batch_bool_type;
  static constexpr std::size_t W = B::size;
  static_assert(max_lanes % W == 0, "padding must be a multiple of the batch width");
  MPSQUAKE_ALWAYS_INLINE static B set1(Real v) { return B(v); }
  MPSQUAKE_ALWAYS_INLINE static B load(const Real* a) { return B::load_aligned(a); }
  MPSQUAKE_ALWAYS_INLINE static void store(Real* a, const B& v) { v.store_aligned(a); }
  MPSQUAKE_ALWAYS_INLINE static B load_run(const Real* a) { return B::load_unaligned(a); }
  MPSQUAKE_ALWAYS_INLINE static I load_index(const index_t<Real>* a) { return a; }

  // Gather of a[j[l]] for the W lanes: W scalar loads assembled into a
  // batch, not the hardware gather. On the 2-core EPYC of bench/results
  // (Zen 4) vgatherqpd zmm takes 4.7-7.5 ns for 8 L1-resident doubles, the
  // scalar loads 2.5-2.8 ns (16 floats: 6.7 vs 4.9 ns; AVX2, 8 floats: 4.4 vs
  // 2.2 ns), and the elastic step runs 1.2 to 1.5 times faster
  // (bench/results/epyc-2c-avx512/2026-12-16-elastic-step/elastic_step_2026-12-16.md).
  // Data movement only: the same values as any gather.
  MPSQUAKE_ALWAYS_INLINE static B gather(const Real* a, I j) {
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
    return B::gather(a, IB::load_aligned(j));
  }

  MPSQUAKE_ALWAYS_INLINE static B sqrt(const B& v) { return xsimd::sqrt(v); }
  MPSQUAKE_ALWAYS_INLINE static B max(const B& a, const B& b) { return xsimd::max(a, b); }
  MPSQUAKE_ALWAYS_INLINE static B neg(const B& a) { return -a; }
  MPSQUAKE_ALWAYS_INLINE static B nearby(const B& v) { return xsimd::nearbyint(v); }
  MPSQUAKE_ALWAYS_INLINE static B select(const M& m, const B& a, const B& b) { return xsimd::select(m, a, b); }
  MPSQUAKE_ALWAYS_INLINE static M land(const M& a, const M& b) { return a && b; }
  MPSQUAKE_ALWAYS_INLINE static M lor(const M& a, const M& b) { return a || b; }
  MPSQUAKE_ALWAYS_INLINE static M lnot(const M& a) { return !a; }
  MPSQUAKE_ALWAYS_INLINE static bool any(const M& a) { return xsimd::any(a); }

  MPSQUAKE_ALWAYS_INLINE static S lanes() {
    alignas(64) index_t<Real> v[W];
    for (std::size_t l = 0; l < W; ++l) v[l] = index_t<Real>(l);
    return IB::load_aligned(v);
  }
  MPSQUAKE_ALWAYS_INLINE static S self(std::size_t i, const S& lanes) { return IB(index_t<Real>(i)) + lanes; }
  /// w, or +0 in the lanes whose neighbour is the lane itself
  MPSQUAKE_ALWAYS_INLINE static B zero_where_self(const B& w, I j, const S& self) {
    const IB keep = xsimd::select(IB::load_aligned(j) == self, IB(index_t<Real>(0)), IB(index_t<Real>(-1)));
    return w & xsimd::bitwise_cast<B>(keep);
  }
};

}  // namespace mpsquake::detail
