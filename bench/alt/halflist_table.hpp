// bench/alt/halflist_table.hpp: plain views and the per-instruction-set
// kernel table of the half-list prototypes (see halflist.hpp).
#pragma once
#include <cstddef>
#include <cstdint>

#include <mpsquake/views.hpp>

namespace mpsbench::detail {

/// Colour-sorted half bond list, bond-major; each colour padded to a
/// multiple of 16 with inert bonds (pad particle to itself, w = 0).
struct colour_view {
  const std::int64_t* i = nullptr;
  const std::int64_t* j = nullptr;
  const double* r0x = nullptr;
  const double* r0y = nullptr;
  const double* inv = nullptr;
};

/// Half table, slot-major per particle like the library's neighbour_view;
/// conflict[k * groups + i / W] != 0 when the W lanes of slot k of batch i
/// repeat a j (then the reaction is scattered lane by lane).
struct half_view {
  std::size_t stride = 0;
  int slots = 0;
  std::size_t groups = 0;
  const std::int64_t* j = nullptr;
  const double* r0x = nullptr;
  const double* r0y = nullptr;
  const double* inv = nullptr;
  const std::uint8_t* conflict = nullptr;
  /// lattice layout of the half table: half slot k is one lattice direction
  /// for every particle, r0 a per-slot constant, missing neighbours point at
  /// the pad particle and are masked to w = 0 (nullptr: per-slot arrays)
  const double* lat_r0x = nullptr;
  const double* lat_r0y = nullptr;
  const double* lat_inv = nullptr;
  std::int64_t pad = 0;
};

struct alt_table {
  std::size_t W = 0;
  void (*col_pressure)(const colour_view&, const mpsquake::state_view<double>&,
                       const mpsquake::pair_coeffs<double>&, double* acc, std::size_t, std::size_t);
  void (*col_force)(const colour_view&, const mpsquake::material_view<double>&,
                    const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                    const double* p, const mpsquake::force_view<double>& f, std::size_t,
                    std::size_t);
  void (*half_pressure)(const half_view&, const mpsquake::state_view<double>&,
                        const mpsquake::pair_coeffs<double>&, double* buf, std::size_t,
                        std::size_t);
  void (*half_force)(const half_view&, const mpsquake::material_view<double>&,
                     const mpsquake::state_view<double>&, const mpsquake::pair_coeffs<double>&,
                     const double* p, const mpsquake::force_view<double>& buf, std::size_t,
                     std::size_t);
  void (*finalize_p)(double* const* bufs, unsigned nb, const double* lam, double kp, double* p,
                     std::size_t, std::size_t);
  void (*reduce_f)(const mpsquake::force_view<double>* bufs, unsigned nb,
                   const mpsquake::force_view<double>& out, std::size_t, std::size_t);
  void (*integrate)(const mpsquake::force_view<double>* bufs, unsigned nb,
                    const mpsquake::material_view<double>&, const mpsquake::state_view<double>&,
                    const mpsquake::velocity_view<double>&, const mpsquake::state_out<double>&,
                    double dt, std::size_t, std::size_t);
};

alt_table avx2_alt_table();
alt_table avx512_alt_table();

}  // namespace mpsbench::detail
