// kernels/failure_simd.hpp: the xsimd failure kernels: failure_body.hpp over
// simd_pack (lane_pack_simd.hpp).
// Included by one translation unit per instruction set (failure_<isa>.cpp),
// compiled with that set's flags.
#pragma once
#include "lane_pack_simd.hpp"
#include "failure_body.hpp"

#define MPSQUAKE_FAILURE_ISA(name, arch)                                    \
  namespace mpsquake::detail {                                              \
  template <class Real>                                                     \
  failure_table<Real> failure_##name##_table() {                            \
    return make_failure_table<Real, simd_pack<Real, arch>>();               \
  }                                                                         \
  template failure_table<float> failure_##name##_table<float>();            \
  template failure_table<double> failure_##name##_table<double>();          \
  }
