// kernels/elastic_sse2.cpp: the elastic kernels (elastic_body.hpp) for sse2,
// compiled with that instruction set's flags (kernels/CMakeLists.txt).
#include "lane_pack_simd.hpp"
#include "elastic_body.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> sse2_table() {
  return elastic_body<Real, simd_pack<Real, xsimd::sse2>>::table();
}
template kernel_table<float> sse2_table<float>();
template kernel_table<double> sse2_table<double>();
}  // namespace mpsquake::detail
