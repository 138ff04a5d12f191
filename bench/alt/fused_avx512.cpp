// bench/alt/fused_avx512.cpp: fused prototype kernels for AVX-512 (all variants).
#include "fused_kernels.hpp"
namespace mpsbench::detail {
fused_table avx512_fused_table(unsigned opt) {
  using A = xsimd::avx512bw;
  switch (opt & 7u) {
    case 0: return fused_simd<A, false, false, false>::table();
    case 1: return fused_simd<A, true, false, false>::table();
    case 2: return fused_simd<A, false, true, true>::table();
    case 3: return fused_simd<A, true, true, true>::table();
    case 4: return fused_simd<A, false, false, true>::table();
    case 5: return fused_simd<A, true, false, true>::table();
    case 6: return fused_simd<A, false, true, true>::table();
    default: return fused_simd<A, true, true, true>::table();
  }
}
}  // namespace mpsbench::detail
