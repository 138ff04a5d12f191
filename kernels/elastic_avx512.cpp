// kernels/elastic_avx512.cpp: the elastic kernels (elastic_body.hpp) for avx512,
// compiled with that instruction set's flags (kernels/CMakeLists.txt).
#include "lane_pack_simd.hpp"
#include "elastic_body.hpp"

namespace mpsquake::detail {
template <class Real>
kernel_table<Real> avx512_table() {
  return elastic_body<Real, simd_pack<Real, xsimd::avx512bw>>::table();
}
template kernel_table<float> avx512_table<float>();
template kernel_table<double> avx512_table<double>();
}  // namespace mpsquake::detail
