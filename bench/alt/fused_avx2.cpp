// bench/alt/fused_avx2.cpp: fused prototype kernels for AVX2+FMA (no packed / i32).
#include "fused_kernels.hpp"
namespace mpsbench::detail {
fused_table avx2_fused_table(unsigned opt) {
  using A = xsimd::fma3<xsimd::avx2>;
  return (opt & 1u) ? fused_simd<A, true, false, false>::table() : fused_simd<A, false, false, false>::table();
}
}  // namespace mpsbench::detail
