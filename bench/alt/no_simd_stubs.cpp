// bench/alt/no_simd_stubs.cpp: builds without x86 SIMD have no prototype
// kernels; isa_available(avx2 / avx512) is false there, so these are never
// called (the prototypes' supported() says no).
#include <stdexcept>

#include "fused_table.hpp"
#include "halflist_table.hpp"

namespace mpsbench::detail {
alt_table avx2_alt_table() { throw std::logic_error("no SIMD prototype kernels in this build"); }
alt_table avx512_alt_table() { throw std::logic_error("no SIMD prototype kernels in this build"); }
fused_table avx2_fused_table(unsigned) { throw std::logic_error("no SIMD prototype kernels in this build"); }
fused_table avx512_fused_table(unsigned) { throw std::logic_error("no SIMD prototype kernels in this build"); }
}  // namespace mpsbench::detail

#include "layout_table.hpp"
namespace mpsbench::detail {
layout_table avx2_layout_table(int, int) { throw std::logic_error("no SIMD prototype kernels in this build"); }
layout_table avx512_layout_table(int, int) { throw std::logic_error("no SIMD prototype kernels in this build"); }
}  // namespace mpsbench::detail
