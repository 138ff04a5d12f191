// bench/alt/layout.hpp: prototype of the library's step (same kernels, same
// operation order, so bitwise the library's results) with another memory
// layout of the neighbour table or software prefetch (benchmark code, double).
//
//  slot-major (library)  entry (k, i) at k * stride + i: every slot of every
//                        table is its own stream, 4 tables x 12 slots = 48
//                        concurrent streams, each stride * 8 bytes apart;
//  blocked (AoSoA)       entry (k, i) at (i / 16) * 16 K + 16 k + i % 16: the
//                        slots of a block of 16 particles are contiguous, so
//                        each table is ONE sequential stream;
//  prefetch              slot-major plus _mm_prefetch of the slot lines
//                        `distance` batches ahead.
// Optionally the fused step of fused.hpp (kinematics once per step, per-slot
// K_ij) on the blocked layout.
#pragma once
#include <memory>

#include <mpsquake/executor.hpp>
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>

namespace mpsbench {

struct layout_options {
  bool blocked = false;
  int prefetch = 0;    ///< batches ahead (0: none); slot-major only
  bool fused = false;  ///< fused two-pass step (blocked only)
  bool kn = true;      ///< fused: K_ij streamed per slot (false: mu_j gathered)
  bool packed = false; ///< fused: neighbour state as 32-byte records (AVX-512)
  bool recip = false;  ///< fused: one sqrt + one division per slot
};

class layout_solver {
 public:
  layout_solver(mpsquake::model<double>& m, double dt, mpsquake::executor& ex, mpsquake::isa which,
                layout_options opt);
  ~layout_solver();
  layout_solver(const layout_solver&) = delete;
  layout_solver& operator=(const layout_solver&) = delete;
  void step();
  void evaluate();  ///< p into m.p, restoring force into m.fx, fy, tq
  static bool supported(mpsquake::isa which, layout_options opt) noexcept;
  struct data;

 private:
  mpsquake::model<double>& m_;
  double dt_;
  mpsquake::executor& ex_;
  layout_options opt_;
  std::unique_ptr<data> d_;
};

}  // namespace mpsbench
