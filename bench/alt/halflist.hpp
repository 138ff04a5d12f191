// bench/alt/halflist.hpp: prototypes of the two scatter-based alternatives to
// the library's redundant full neighbour list, on a HALF bond list (each bond
// (i, j) stored and evaluated once, Newton's third law gives the reaction).
// Benchmark-only code: double precision, xsimd AVX2 or AVX-512.
//
//  colour          greedy edge colouring of the half list: within one colour
//                  no two bonds share a particle, so one colour runs as a
//                  parallel loop over bonds, SIMD over 4/8 bonds at a time,
//                  gathering both ends and scattering (gather + add + scatter)
//                  to both ends without atomics. One barrier per colour.
//                  Each particle sums its bonds in colour order, whatever the
//                  thread count: bitwise deterministic for ANY thread count
//                  (but not bitwise equal to the full list: another order).
//
//  worker_buffers  half list kept slot-major per particle (the bonds whose
//                  reference vector points into the upper half plane, sorted by
//                  angle: 6 slots in the interior of the square lattice), SIMD
//                  over particles as in the library; the own-side sum stays in
//                  registers, the reaction on j is scatter-added into the
//                  buffer of the PART (a fixed, contiguous particle range),
//                  buffers summed in part order 0..P-1 in the integration pass.
//                  Deterministic for a fixed number of parts P (here P = the
//                  thread count), but the round-off changes with P.
//
//  worker_buffers_lattice  the same with the library's lattice layout: half
//                  slot k is one of the 6 upper lattice directions for every
//                  particle, r0 a per-slot constant, only j streamed (needs a
//                  model with lattice_layout).
//
// Same formulas, same operation order per bond as kernels/elastic_scalar.cpp;
// the per-bond terms are bitwise those of the full list (the mirrored bond
// gives the exact negation), only the order of the per-particle sums differs.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <mpsquake/aligned_vector.hpp>
#include <mpsquake/executor.hpp>
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>

namespace mpsbench {

enum class alt_kind { colour, worker_buffers, worker_buffers_lattice };

struct alt_stats {
  std::size_t bonds = 0;            ///< half-list bonds (= model.bond_count())
  std::size_t colours = 0;          ///< colour: number of colours
  std::size_t padded_bonds = 0;     ///< colour: bonds incl. per-colour padding
  int half_slots = 0;               ///< worker_buffers: slots of the half table
  std::size_t groups = 0;           ///< worker_buffers: (batch, slot) groups
  std::size_t conflict_groups = 0;  ///< worker_buffers: groups with a repeated j (scalar scatter)
};

/// Bond data of the alternatives, built once from the model (its bonds,
/// current order). The kernels are the xsimd ones of `which` (avx2 or avx512).
class alt_solver {
 public:
  alt_solver(mpsquake::model<double>& m, double dt, alt_kind kind, unsigned parts,
             mpsquake::executor& ex, mpsquake::isa which);
  ~alt_solver();
  alt_solver(const alt_solver&) = delete;
  alt_solver& operator=(const alt_solver&) = delete;

  /// One leapfrog step: pressure, force, integrate (writes state cur^1, swaps).
  void step();
  /// Pressure into m.p and restoring force into m.fx, fy, tq of the current
  /// state, no integration (for the self-check against the library).
  void evaluate();
  const alt_stats& stats() const noexcept { return st_; }
  static bool supported(mpsquake::isa which) noexcept;

  struct data;

 private:
  void pressure_phase();
  void force_phase();
  mpsquake::model<double>& m_;
  double dt_;
  alt_kind kind_;
  unsigned parts_;
  mpsquake::executor& ex_;
  alt_stats st_;
  std::unique_ptr<data> d_;
};

std::string alt_name(alt_kind k);

}  // namespace mpsbench
