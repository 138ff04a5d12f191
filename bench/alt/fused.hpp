// bench/alt/fused.hpp: prototype of a restructured FULL-list step that
// evaluates the bond kinematics once per step instead of twice (benchmark
// code, double precision). Still no scatter: bitwise deterministic for any
// thread count, like the library.
//
// The pressure term of the force is central, -k_pf (p_i + p_j) (w / rr) r, so
// it adds nothing to the torque; only its scalar factor p_i + p_j needs the
// neighbours' pressure. Hence:
//   pass A (per particle, all slots):  kinematics of every slot once ->
//       p_i (Eq. 13), elastic force Fe_i = sum K u_ij, torque t_i, and per slot
//       the vector g_ij = (k_pf w / rr) r_ij, stored slot-major;
//   pass B (per particle, all slots):  f_i = Fe_i - sum (p_i + p_j) g_ij
//       (one gather of p_j per slot), then the leapfrog of the library.
// Variants: kn_slot  stores K_ij = k_n mu_ij w / |r0|^2 per slot (a stream
//                    instead of the gather of mu_j and 4 multiplications);
//           packed   (AVX-512 only) the state (ux, uy, qs, qc) also kept as one
//                    32-byte record per particle, so a slot's neighbour state is
//                    8 aligned 256-bit loads + a 4x8 transpose, not 4 gathers;
//           i32      (AVX-512 only) int32 neighbour indices (vgatherdpd).
#pragma once
#include <memory>

#include <mpsquake/executor.hpp>
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>

namespace mpsbench {

struct fused_options {
  bool kn_slot = false;
  bool packed = false;
  bool i32 = false;
};

class fused_solver {
 public:
  fused_solver(mpsquake::model<double>& m, double dt, mpsquake::executor& ex, mpsquake::isa which,
               fused_options opt);
  ~fused_solver();
  fused_solver(const fused_solver&) = delete;
  fused_solver& operator=(const fused_solver&) = delete;
  void step();
  /// p into m.p, restoring force into m.fx, fy, tq (no integration).
  void evaluate();
  static bool supported(mpsquake::isa which, fused_options opt) noexcept;
  struct data;

 private:
  mpsquake::model<double>& m_;
  double dt_;
  mpsquake::executor& ex_;
  std::unique_ptr<data> d_;
};

}  // namespace mpsbench
