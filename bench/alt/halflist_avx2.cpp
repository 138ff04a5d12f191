// bench/alt/halflist_avx2.cpp: half-list prototype kernels for AVX2+FMA.
#include "halflist_kernels.hpp"
namespace mpsbench::detail {
alt_table avx2_alt_table() { return alt_simd<xsimd::fma3<xsimd::avx2>>::table(); }
}  // namespace mpsbench::detail
