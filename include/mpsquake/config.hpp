// mpsquake/config.hpp: build-wide constants and the scalar types of a build.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace mpsquake {

/// Widest SIMD batch any kernel uses: 16 floats in an AVX-512 register.
/// Every particle array is padded to a multiple of this so that kernels run
/// whole batches with no tail branch.
inline constexpr std::size_t max_lanes = 16;

/// Alignment of every array (one cache line, one AVX-512 register).
inline constexpr std::size_t array_alignment = 64;

/// Neighbour indices have the width of the real type, so that one SIMD
/// gather index register matches one data register (xsimd requires it).
template <class Real>
using index_t = std::conditional_t<sizeof(Real) == 8, std::int64_t, std::int32_t>;

/// Spatial dimension (plane strain): the `d` of the paper's Eqs. 8-13.
inline constexpr int dim = 2;

inline constexpr std::size_t pad_count(std::size_t n) {
  return (n + max_lanes - 1) / max_lanes * max_lanes;
}

}  // namespace mpsquake
