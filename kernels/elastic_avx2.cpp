// kernels/elastic_avx2.cpp: the elastic kernels (elastic_body.hpp) for avx2,
// compiled with that instruction set's flags (kernels/CMakeLists.txt).
#include "lane_pack_simd.hpp"
#include "elastic_body.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> avx2_table() {
  return elastic_body<Real, simd_pack<Real, xsimd::fma3<xsimd::avx2>>>::table();
}
template kernel_table<float> avx2_table<float>();
template kernel_table<double> avx2_table<double>();
}  // namespace mpsquake::detail
