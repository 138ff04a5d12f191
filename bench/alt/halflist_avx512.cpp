// bench/alt/halflist_avx512.cpp: half-list prototype kernels for AVX-512.
#include "halflist_kernels.hpp"
namespace mpsbench::detail {
alt_table avx512_alt_table() { return alt_simd<xsimd::avx512bw>::table(); }
}  // namespace mpsbench::detail
