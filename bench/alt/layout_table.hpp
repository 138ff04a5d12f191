// bench/alt/layout_table.hpp: views and kernel table of the layout prototype.
#pragma once
#include <cstddef>
#include <cstdint>

#include <mpsquake/views.hpp>

namespace mpsbench::detail {

/// Neighbour table in either layout: entry (k, i) at base(i) + k * step,
/// base(i) = i, step = stride (slot-major) or base(i) = (i/16) 16 K + i % 16,
/// step = 16 (blocked).
struct layout_view {
  std::size_t stride = 0;
  int slots = 0;
  bool blocked = false;
  const std::int64_t* j = nullptr;
  const double* r0x = nullptr;
  const double* r0y = nullptr;
  const double* inv_r0 = nullptr;
  const double* kn = nullptr;  // fused: K_ij
  double* gx = nullptr;        // fused: g_ij
  double* gy = nullptr;
  const double* packed = nullptr;  // packed: state records of level n
  double* packed_out = nullptr;    // packed: state records of level n+1
  double* fex = nullptr;       // fused: elastic force, torque
  double* fey = nullptr;
  double* tqe = nullptr;
};

struct layout_table {
  void (*pressure)(const layout_view&, const mpsquake::material_view<double>&,
                   const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                   double* p, std::size_t, std::size_t);
  void (*force)(const layout_view&, const mpsquake::material_view<double>&,
                const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                const double* p, const mpsquake::force_view<double>&, std::size_t, std::size_t);
  void (*force_integrate)(const layout_view&, const mpsquake::material_view<double>&,
                          const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                          const double* p, const mpsquake::velocity_view<double>&,
                          const mpsquake::state_out<double>&, double dt, std::size_t, std::size_t);
};

/// variant: 0 slot-major, 1 slot-major + prefetch, 2 blocked, 3 blocked fused (K_ij per slot),
/// 4 = 3 + recip, 5 = blocked fused, mu gathered, recip; AVX-512 only: 6 = 3 + packed,
/// 7 = 3 + packed + recip, 8 = 5 + packed
layout_table avx2_layout_table(int variant, int prefetch);
layout_table avx512_layout_table(int variant, int prefetch);

}  // namespace mpsbench::detail
