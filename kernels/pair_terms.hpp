// kernels/pair_terms.hpp: the terms of a bond that every kernel shares
// (method spec "Kinematics of a bond", Eqs. 1-4, and the rotation a slip
// applies to r0, Eq. 34). Written once for V = a Real (the scalar twins,
// contacts, diagnostics) or an xsimd batch (the SIMD kernels): the same
// operations in the same order everywhere, so every kernel sees bitwise the
// same bond.
//
// The mean rotation of a bond, theta_ij = (theta_i + theta_j) / 2, comes from
// the particles' a = sin(theta/4), b = cos(theta/4) (no trigonometry per
// bond, no cancellation in 1 - cos):
//   sin(theta_ij/2) = a_i b_j + b_i a_j,  cos(theta_ij/2) = b_i b_j - a_i a_j
//   h  = 1 - cos(theta_ij) = 2 sin^2(theta_ij/2)
//   sn = sin(theta_ij)     = 2 sin(theta_ij/2) cos(theta_ij/2)
// and the bond's strain vector, the rigid rotation removed, is
//   u_ij = r_ij - R(theta_ij) r0 = du + h r0 + sn J^T r0      (r_ij = r0 + du)
// or, for a bond whose rest vector r0 has moved from its reference
// separation sep by slips (r_ij = sep + du),
//   u_ij = (du + (sep - r0)) + h r0 + sn J^T r0,
// which for r0 = sep is the first form bit for bit (sep - r0 = 0).
// The same bond seen from j gives bitwise -u, -r and the same h, sn.
#pragma once

namespace mpsquake::detail {

template <class V>
struct bond_rotation {
  V h;   ///< 1 - cos(theta_ij)
  V sn;  ///< sin(theta_ij)
};

/// h and sn of the bond (i, j) from the particles' sin and cos of theta/4.
template <class V>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline bond_rotation<V> rotation_of(const V& qsi, const V& qci, const V& qsj, const V& qcj) {
  const V sig = qsi * qcj + qci * qsj;
  const V gam = qci * qcj - qsi * qsj;
  const V s2 = sig + sig;  // (2 sig) sig == 2 (sig sig) bitwise: scaling by 2 is exact
  return {s2 * sig, s2 * gam};
}

/// u_ij = du + h r0 + sn J^T r0 (rest vector = reference separation).
template <class V>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void strain_of(const V& dux, const V& duy, const V& r0x, const V& r0y,
                      const bond_rotation<V>& q, V& ex, V& ey) {
  ex = (dux + q.h * r0x) + q.sn * r0y;
  ey = (duy - q.sn * r0x) + q.h * r0y;
}

/// u_ij = (du + (sep - r0)) + h r0 + sn J^T r0 (a rest vector moved by slips).
template <class V>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void strain_of(const V& dux, const V& duy, const V& sepx, const V& sepy, const V& r0x,
                      const V& r0y, const bond_rotation<V>& q, V& ex, V& ey) {
  ex = ((dux + (sepx - r0x)) + q.h * r0x) + q.sn * r0y;
  ey = ((duy + (sepy - r0y)) - q.sn * r0x) + q.h * r0y;
}

/// R(theta_ij)^T (x, y) = (cos x + sin y, cos y - sin x): a vector of the
/// current frame back into the frame of the rest vectors (a slip's r0
/// update, a new contact's rest vector).
template <class V>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void unrotate(const bond_rotation<V>& q, const V& one, const V& x, const V& y, V& ox, V& oy) {
  const V cs = one - q.h;  // cos(theta_ij)
  ox = cs * x + q.sn * y;
  oy = cs * y - q.sn * x;
}

}  // namespace mpsquake::detail
