// bench/alt/layout_avx512.cpp: layout prototype kernels for AVX-512.
#include "layout_kernels.hpp"
namespace mpsbench::detail {
layout_table avx512_layout_table(int variant, int pf) { return make_layout_table<xsimd::avx512bw>(variant, pf); }
}  // namespace mpsbench::detail
