// mpsquake/diagnostics.hpp: conserved quantities and state fingerprints.
#pragma once
#include <cstdint>

#include "mpsquake/contacts.hpp"
#include "mpsquake/failure.hpp"
#include "mpsquake/model.hpp"

namespace mpsquake {

struct momentum {
  double px = 0, py = 0;  ///< linear momentum sum m v
  double lz = 0;          ///< angular momentum about the origin: sum m r x v + I omega
};

/// Momentum of the state (u at the current level, the stored velocities).
template <class Real>
momentum total_momentum(const model<Real>& m);

struct energy {
  double kinetic = 0;    ///< 1/2 sum m v.v + I omega^2 with the stored velocities
  double bond = 0;       ///< 1/2 sum over bonds K |u_ij|^2 (normal + shear)
  double pressure = 0;   ///< sum V p_i^2 / (2 lambda_i)
  double total() const { return kinetic + bond + pressure; }
};

/// Energy of the current state; velocities (vx, vy, om) are taken as given
/// (pass the synchronous velocity for a leapfrog state, see tests).
template <class Real>
energy total_energy(const model<Real>& m, const Real* vx, const Real* vy, const Real* om);

/// Virial stress of each particle, sigma_i = 1/(2V) sum_j r_ij (x) f_ij
/// (tension positive), symmetric part: writes sxx, syy, sxy (Pa). Needs the
/// pressure of the current state in m.p (run a pressure pass first).
template <class Real>
void virial_stress(const model<Real>& m, double* sxx, double* syy, double* sxy);

/// The same for a scene with failure: the intact bonds of the bond state
/// `bs` (slot k of particle i at nv.at(k, i); slips are in its r0) and the
/// contacts `cv` (compression only, the shear capped at sigma_n tan(phi_ij)
/// with tanphi per particle), each as the failure and contact kernels
/// compute them. Walls are external and not included. Needs m.p of the
/// current state (failure_pressure_pass).
template <class Real>
void virial_stress(const model<Real>& m, const neighbour_view<Real>& nv,
                   const bond_state_view<Real>& bs, const contact_view<Real>& cv,
                   const Real* tanphi, double* sxx, double* syy, double* sxy);

/// 64-bit FNV-1a hash of the state (u, theta, v, omega), in identity order.
template <class Real>
std::uint64_t state_hash(const model<Real>& m);

}  // namespace mpsquake
