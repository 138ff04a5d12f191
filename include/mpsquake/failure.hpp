// mpsquake/failure.hpp: the failure kernels (method spec "Failure", Eqs. 31-37).
//
// A scene with failure keeps, per neighbour slot of the model's full list
// (slot k of particle i at nv.at(k, i), the blocked layout of the model's
// own table; see bond_state), the bond's state:
//   sep  = X_j - X_i        the reference separation (fixed);
//   r0   = the bond's rest vector, in the frame of the particles' rotation
//          offsets: u_ij = r_ij - R(theta_ij) r0_ij with theta_ij the mean
//          of the two particles' rotations (the offsets theta_i^ij, theta_j^ij
//          enter only through their mean, so they are folded into r0:
//          r0 = R(-(theta_i^ij + theta_j^ij)/2) r0_paper). Starts equal to
//          sep; a slip moves it (Eqs. 34-35, the exact return below);
//   w    = the weight w_ij (Eq. 10); 0 once broken (and for an empty slot);
//   inv_r0 = 1 / |sep| (the bond's length scale; not changed by a slip).
// With r0 = sep and w > 0 everywhere the kernels give bitwise the forces of
// force_pass (kernels.hpp): the same operations in the same order.
//
// Both ends of a bond evaluate it with bitwise opposite vectors (r_ji = -r_ij,
// u_ji = -u_ij) and equal scalars (c, sigma^n, tau), so both make the same
// decision and keep r0_ji = -r0_ij exactly; no end ever writes the other's
// slot, so the kernels run on any partition of the particles, lock-free, with
// the same result.
//
// failure_force_pass, per slot with w > 0:
//   sigma^n = (p_i + p_j)/2 - 2 mu_ij c_ij / |r0|           (compression +, Eq. 32)
//   broken  if sigma^n < -c_ij                              (Eq. 37): w = 0 for good
//   tau     = 2 mu_ij |u^s| / |r0|,  tau_max = c_ij + max(sigma^n, 0) tan(phi_ij)  (Eqs. 31, 33)
//   slip    if tau > tau_max: r0 += (1 - tau_max/tau) R^T u^s, so that the
//           recomputed u^s is scaled by tau_max / tau (the shear returned
//           exactly onto the cap); the force of this step uses the returned u.
// then the pair force (normal + shear + pressure, Eqs. 8, 9, 12) and the
// torque (Eqs. 14-16) of the updated bond, plus a body force m (ax, ay).
// The pressure p of this step (failure_pressure_pass) counts the bonds intact
// at its start: a bond that breaks in this step stops counting in p from the
// next step on.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mpsquake/aligned_vector.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/views.hpp"

namespace mpsquake {

/// Per-slot bond state of a scene with failure (see above). All arrays have
/// slots * stride entries, slot k of particle i at nv.at(k, i) of the
/// neighbour view the kernels are given with it.
template <class Real>
struct bond_state_view {
  Real* r0x = nullptr;  ///< rest vector (changed by a slip)
  Real* r0y = nullptr;
  const Real* sepx = nullptr;  ///< X_j - X_i
  const Real* sepy = nullptr;
  Real* w = nullptr;           ///< weight; 0: broken or empty
  const Real* inv_r0 = nullptr;
  /// Lattice layout (slot k = lattice direction k for every particle): sep
  /// and inv_r0 of slot k as per-slot constants, [slots] each, read instead
  /// of the per-slot arrays above (the same values: three streams fewer).
  /// nullptr: the per-slot arrays.
  const Real* slot_sepx = nullptr;
  const Real* slot_sepy = nullptr;
  const Real* slot_inv_r0 = nullptr;
  /// Optional, [stride / max_lanes][slots]: 0 where the max_lanes bonds of a
  /// group in slot k are as built (r0 = sep, w = max(re inv_r0 - 1, 0)) and
  /// their neighbours are a run (neighbour_view::runs); the kernels then take
  /// r0 and w from sep and inv_r0 instead of loading them (the same values).
  /// The force pass sets the entry to 1 when it changes a bond of the group.
  /// nullptr: always loaded.
  std::uint8_t* changed = nullptr;
};

/// The storage behind a bond_state_view, made from a model's neighbour
/// table (either layout of the reference vectors): r0 = sep = the reference
/// vector, w the weight exactly as the elastic kernels compute it;
/// `w_initial` keeps the weights at the start (a broken bond: w_initial > 0,
/// w = 0).
///
/// Slot k of particle i is stored where the model's table has it
/// (slot_index). `j` holds the model's neighbour indices (the failure solver
/// permutes them when it re-sorts), and neighbours(m) gives the view to run
/// the failure kernels with: the model's view with j replaced, its per-slot
/// reference arrays (r0x, r0y, inv_r0) cleared, since the failure kernels
/// take the geometry from this state.
template <class Real>
struct bond_state {
  int slots = 0;
  avector<index_t<Real>> j;
  /// The run table of j (neighbour_view::runs): rebuild it (compute_runs)
  /// whenever j changes.
  avector<std::int32_t> runs;
  /// The largest |j - i| over the slots that do not point at their own
  /// particle: how far in index a particle's neighbours reach.
  std::size_t reach = 0;
  /// Rebuilds runs and reach.
  void compute_runs();
  /// bond_state_view::changed; rebuild it (compute_changed) after changing
  /// r0, w or j outside the kernels (from_model builds it).
  avector<std::uint8_t> changed;
  void compute_changed(const model<Real>& m);
  avector<Real> r0x, r0y, sepx, sepy, w, inv_r0, w_initial;
  /// The model's lattice vectors and their 1 / |r0| when it has the lattice
  /// layout ([slots]; else empty): view() hands them to the kernels.
  avector<Real> lat_sepx, lat_sepy, lat_inv_r0;
  static bond_state from_model(const model<Real>& m);
  bond_state_view<Real> view() {
    bond_state_view<Real> v{r0x.data(), r0y.data(), sepx.data(), sepy.data(), w.data(), inv_r0.data()};
    if (!lat_sepx.empty()) {
      v.slot_sepx = lat_sepx.data();
      v.slot_sepy = lat_sepy.data();
      v.slot_inv_r0 = lat_inv_r0.data();
    }
    if (!changed.empty()) v.changed = changed.data();
    return v;
  }
  neighbour_view<Real> neighbours(const model<Real>& m) const;
};

/// Per-particle strength arrays of a model's materials (cohesion, tan(phi)).
template <class Real>
struct strength_arrays {
  avector<Real> coh, tanphi;
  static strength_arrays from_model(const model<Real>& m);
};

/// Per-particle micro strength: cohesion c (Pa) and tan(phi).
template <class Real>
struct strength_view {
  const Real* coh = nullptr;
  const Real* tanphi = nullptr;
};

/// Per-particle counts of the step, as Real (exact integers): slots that
/// slipped / broke in this step (each bond counts at both ends).
template <class Real>
struct failure_counts {
  Real* slipped = nullptr;
  Real* broken = nullptr;
};

/// Body force per particle: f += m_i (ax, ay) with m_i = mass (0 for a
/// fixed particle), e.g. gravity minus the table acceleration.
template <class Real>
struct body_force_view {
  const Real* m = nullptr;  ///< nullptr: no body force
  Real ax = 0;
  Real ay = 0;
  /// Change of (ax, ay) since the previous step. With `jump` given, m (dax,
  /// day) is added to it, so that the stiffness-proportional damping, which
  /// differences the force of two steps, does not see the body force change.
  Real dax = 0;
  Real day = 0;
};

/// p_i over the intact bonds (Eq. 13), as pressure_pass.
template <class Real>
void failure_pressure_pass(isa, const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                           const material_view<Real>&, const state_view<Real>&,
                           const pair_coeffs<Real>&, Real* p, std::size_t begin, std::size_t end);

/// The failure update of every slot (break, slip) and the forces of the
/// updated bonds into `out` (overwritten), plus the body force; counts per
/// particle into `counts`. If `jump` has non-null pointers, the force that
/// the bonds breaking in this step carried (before the break) is subtracted
/// from it: `jump` is the previous-step force of the stiffness-proportional
/// damping (Eq. 30), which would otherwise see the whole force of a broken
/// bond vanish in one step as a velocity (a kick of beta / dt times that
/// force). A slip needs no such correction: the return keeps the force
/// continuous (on the cap), and the damping sees its tangent change, as
/// Rayleigh damping with the tangent stiffness.
template <class Real>
void failure_force_pass(isa, const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                        const strength_view<Real>& st, const material_view<Real>&,
                        const state_view<Real>&, const pair_coeffs<Real>&, const Real* p,
                        const body_force_view<Real>& body, const failure_counts<Real>& counts,
                        const force_view<Real>& jump, const force_view<Real>& out,
                        std::size_t begin, std::size_t end);

}  // namespace mpsquake
