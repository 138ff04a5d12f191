// kernels/elastic_avx2.cpp: the elastic kernels instantiated for avx2 (compiled
// with that instruction set's flags; see kernels/CMakeLists.txt).
#include "elastic_simd.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> avx2_table() {
  return elastic_simd<Real, xsimd::fma3<xsimd::avx2>>::table();
}
template kernel_table<float> avx2_table<float>();
template kernel_table<double> avx2_table<double>();
}  // namespace mpsquake::detail
