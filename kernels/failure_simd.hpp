// kernels/failure_simd.hpp: the lane pack of the xsimd failure kernels.
// Included by one translation unit per instruction set (failure_<isa>.cpp),
// compiled with that set's flags.
#pragma once
#include <utility>
#include <xsimd/xsimd.hpp>

#include "failure_body.hpp"

namespace mpsquake::detail {

template <class Real, class Arch>
struct simd_pack {
  using B = xsimd::batch<Real, Arch>;
  using I = const index_t<Real>*;  // the lanes' row of the neighbour table
  using M = typename B::batch_bool_type;
  static constexpr std::size_t W = B::size;
  static_assert(max_lanes % W == 0, "padding must be a multiple of the batch width");
  static B set1(Real v) { return B(v); }
  static B load(const Real* a) { return B::load_aligned(a); }
  static void store(Real* a, const B& v) { v.store_aligned(a); }
  static B load_run(const Real* a) { return B::load_unaligned(a); }
  static I load_index(const index_t<Real>* a) { return a; }
  // W scalar loads assembled into a batch, not the hardware gather (slower
  // on Zen 4: see gather() in elastic_simd.hpp); the same values
  template <std::size_t... L>
  static B gather_lanes(const Real* a, I j, std::index_sequence<L...>) {
    alignas(64) const Real v[W] = {a[j[L]]...};
    return B::load_aligned(v);
  }
  static B gather(const Real* a, I j) { return gather_lanes(a, j, std::make_index_sequence<W>{}); }
  static B sqrt(const B& v) { return xsimd::sqrt(v); }
  static B max(const B& a, const B& b) { return xsimd::max(a, b); }
  static B neg(const B& a) { return -a; }
  static B select(const M& m, const B& a, const B& b) { return xsimd::select(m, a, b); }
  static M land(const M& a, const M& b) { return a && b; }
  static M lor(const M& a, const M& b) { return a || b; }
  static M lnot(const M& a) { return !a; }
  static bool any(const M& a) { return xsimd::any(a); }
};

}  // namespace mpsquake::detail

#define MPSQUAKE_FAILURE_ISA(name, arch)                                    \
  namespace mpsquake::detail {                                              \
  template <class Real>                                                     \
  failure_table<Real> failure_##name##_table() {                            \
    return make_failure_table<Real, simd_pack<Real, arch>>();               \
  }                                                                         \
  template failure_table<float> failure_##name##_table<float>();            \
  template failure_table<double> failure_##name##_table<double>();          \
  }
