// bench/alt/layout_avx2.cpp: layout prototype kernels for AVX2+FMA.
#include "layout_kernels.hpp"
namespace mpsbench::detail {
layout_table avx2_layout_table(int variant, int pf) { return make_layout_table<xsimd::fma3<xsimd::avx2>>(variant, pf); }
}  // namespace mpsbench::detail
