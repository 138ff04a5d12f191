// kernels/elastic_avx512.cpp: the elastic kernels instantiated for avx512 (compiled
// with that instruction set's flags; see kernels/CMakeLists.txt).
#include "elastic_simd.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> avx512_table() {
  return elastic_simd<Real, xsimd::avx512bw>::table();
}
template kernel_table<float> avx512_table<float>();
template kernel_table<double> avx512_table<double>();
}  // namespace mpsquake::detail
