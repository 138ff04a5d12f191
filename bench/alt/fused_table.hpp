// bench/alt/fused_table.hpp: views and kernel table of the fused prototype.
#pragma once
#include <cstddef>
#include <cstdint>

#include <mpsquake/views.hpp>

namespace mpsbench::detail {

struct fused_view {
  std::size_t stride = 0;
  int slots = 0;
  const std::int64_t* j = nullptr;   // neighbour index (int64)
  const std::int32_t* j32 = nullptr; // the same, int32 (i32 / packed variants)
  const double* r0x = nullptr;
  const double* r0y = nullptr;
  const double* inv_r0 = nullptr;
  const double* kn = nullptr;        // K_ij per slot (kn_slot variant)
  double* gx = nullptr;              // g_ij per slot, written by pass A
  double* gy = nullptr;
  const double* packed = nullptr;    // state records of level n (packed variant)
  double* packed_out = nullptr;      // state records of level n+1
  double* fex = nullptr;             // elastic force and torque of pass A
  double* fey = nullptr;
  double* tqe = nullptr;
};

struct fused_table {
  std::size_t W = 0;
  void (*pass_a)(const fused_view&, const mpsquake::material_view<double>&,
                 const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                 double* p, std::size_t, std::size_t);
  void (*pass_b)(const fused_view&, const mpsquake::material_view<double>&,
                 const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                 const double* p, const mpsquake::velocity_view<double>&,
                 const mpsquake::state_out<double>&, double dt, std::size_t, std::size_t);
  void (*pass_b_eval)(const fused_view&, const double* p, const mpsquake::force_view<double>&,
                      std::size_t, std::size_t);
};

// opt bits: 1 kn_slot, 2 packed, 4 i32
fused_table avx2_fused_table(unsigned opt);
fused_table avx512_fused_table(unsigned opt);

}  // namespace mpsbench::detail
