// kernels/elastic_sse2.cpp: the elastic kernels instantiated for sse2 (compiled
// with that instruction set's flags; see kernels/CMakeLists.txt).
#include "elastic_simd.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> sse2_table() {
  return elastic_simd<Real, xsimd::sse2>::table();
}
template kernel_table<float> sse2_table<float>();
template kernel_table<double> sse2_table<double>();
}  // namespace mpsquake::detail
