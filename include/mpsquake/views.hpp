// mpsquake/views.hpp: the non-owning views the kernels work on.
//
// Every kernel is a free function over these views and an index range; the
// views are plain structs of pointers, so a host solver can point them at its
// own arrays (see examples/host_solver.cpp). Layout rules a host must follow:
//
//  * particle arrays have `stride` entries (a multiple of max_lanes) and are
//    aligned to array_alignment; entries past the real particles are padding
//    and must hold inert values: inv_m = inv_i = 0, finite state;
//  * neighbour tables are blocked: the particles in blocks of max_lanes,
//    each block holding its slots one after the other, so that slot k of
//    particle i lives at slot_index(slots, k, i) (see neighbour_view). Every
//    particle has `slots` slots; unused slots point at the particle itself
//    with r0 = (re, 0) and inv_r0 = 1 / re, which gives weight
//    w = re/|r0| - 1 = 0 exactly, hence no force and no NaN;
//  * the table is a full list: bond (i, j) appears in the slots of i with r0
//    and in those of j with -r0 (bitwise negation), so each particle sums its
//    own bonds and no kernel ever writes another particle's data.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mpsquake/config.hpp"

namespace mpsquake {

/// Index of slot k of particle i in a per-slot table of `slots` slots (the
/// blocked layout, an array of structures of arrays): blocks of max_lanes
/// consecutive particles, each holding its slots one after the other,
///   (i / max_lanes) * max_lanes * slots + k * max_lanes + i % max_lanes,
/// so that a batch streams one contiguous run per array instead of one per
/// slot.
inline std::size_t slot_index(int slots, int k, std::size_t i) noexcept {
  return (i / max_lanes) * (max_lanes * std::size_t(slots)) + std::size_t(k) * max_lanes + i % max_lanes;
}

/// Bond topology and reference vectors (Eqs. 1, 10). r0 is the reference
/// vector X_j - X_i (later: the slipped reference, Eq. 34); the current bond
/// vector is r_ij = r0 + (u_j - u_i), formed from small numbers only, so that
/// float keeps its resolution far from the origin.
///
/// Two layouts, chosen once per scene:
///  * general: r0x, r0y, inv_r0 are per-slot arrays (at(k, i)); any
///    bond set (slipped references, contacts, irregular points);
///  * lattice: slot k is lattice direction k for every particle, so the
///    reference vector is a per-slot constant (lattice_r0x[k], ...), and only
///    the neighbour index is streamed (a quarter of the bytes). A missing
///    neighbour is a slot that points at the particle itself; its weight is
///    masked to 0. Set lattice_r0x to select this layout (r0x is then unused).
template <class Real>
struct neighbour_view {
  std::size_t stride = 0;  ///< padded particle count, multiple of max_lanes
  int slots = 0;           ///< neighbour slots per particle
  const index_t<Real>* j = nullptr;
  const Real* r0x = nullptr;
  const Real* r0y = nullptr;
  const Real* inv_r0 = nullptr;  ///< 1 / |r0|
  const Real* lattice_r0x = nullptr;     ///< [slots] lattice layout only
  const Real* lattice_r0y = nullptr;     ///< [slots]
  const Real* lattice_inv_r0 = nullptr;  ///< [slots]
  /// Optional run table [stride / max_lanes][slots]: the first neighbour
  /// index when the max_lanes particles of a group have consecutive
  /// neighbours j0, j0+1, ... in slot k (then loaded contiguously instead of
  /// gathered), else -1. Never set for a slot pointing at its own group.
  const std::int32_t* runs = nullptr;
  /// Optional per-slot factors of the surface correction (blocked layout,
  /// at(k, i); model::bond_factor, ...), all three or none (nullptr: no
  /// correction), 1 in the bulk:
  ///   factor     f_ij = f_ji, the pair term's: K_ij uses f_ij w_ij (Eqs. 8, 9);
  ///   pfactor    a_ij, i's share of the pressure: p_i sums a_ij w_ij c_ij / |r0| (Eq. 13);
  ///   pfactor_j  a_ji (j's own a for this bond): the pressure force uses
  ///              (a_ij p_i + a_ji p_j) w_ij r_ij / |r_ij|^2 (Eq. 12), the
  ///              gradient of the pressure energy sum_i V lambda_i s_i^2 / 2.
  const Real* factor = nullptr;
  const Real* pfactor = nullptr;
  const Real* pfactor_j = nullptr;
  /// Optional with the factors, [stride / max_lanes]: 1 where a group of
  /// max_lanes particles has a factor != 1 in some slot (the skin), 0 where
  /// all are 1: the kernels run such a group without the factors (the same
  /// bits) and read no factor there. nullptr: every group reads them.
  const std::uint8_t* skin = nullptr;
  /// Where slot k of particle i lives: slot_index(slots, k, i), the blocked
  /// layout. j and every per-slot array read with this view (r0x, r0y,
  /// inv_r0, a failure scene's bond state) follow it.
  /// First entry of particle i (slot 0); slot k is at slot_base(i) + k * slot_step().
  std::size_t slot_base(std::size_t i) const noexcept {
    return (i / max_lanes) * (max_lanes * std::size_t(slots)) + i % max_lanes;
  }
  static constexpr std::size_t slot_step() noexcept { return max_lanes; }
  std::size_t at(int k, std::size_t i) const noexcept { return slot_index(slots, k, i); }
  /// The neighbour in slot k of particle i: j[at(k, i)], taken from the run
  /// table where the group's slot is a run (a small table instead of the
  /// index stream; the same value).
  std::size_t neighbour(int k, std::size_t i) const noexcept {
    if (runs) {
      const std::int32_t r = runs[(i / max_lanes) * std::size_t(slots) + std::size_t(k)];
      if (r >= 0) return std::size_t(r) + i % max_lanes;
    }
    return std::size_t(j[at(k, i)]);
  }
};

/// Per-particle constants derived from its material.
template <class Real>
struct material_view {
  const Real* mu = nullptr;      ///< Lame mu (Pa)
  const Real* lam = nullptr;     ///< Lame lambda (Pa)
  const Real* inv_m = nullptr;   ///< 1 / (rho D^2); 0 for a fixed particle
  const Real* inv_i = nullptr;   ///< 1 / (rho D^4 / 6); 0 for a fixed particle
};

/// Kinematic state at one time level. qs, qc hold sin(theta/4), cos(theta/4):
/// the kernels build R(theta_ij) of the mean rotation from them without a
/// per-bond sin/cos and without the cancellation of cos(theta) - 1.
template <class Real>
struct state_view {
  const Real* ux = nullptr;
  const Real* uy = nullptr;
  const Real* th = nullptr;
  const Real* qs = nullptr;
  const Real* qc = nullptr;
};

template <class Real>
struct state_out {
  Real* ux = nullptr;
  Real* uy = nullptr;
  Real* th = nullptr;
  Real* qs = nullptr;
  Real* qc = nullptr;
};

/// Leapfrog velocities (at the half step n - 1/2 on entry, n + 1/2 on exit).
template <class Real>
struct velocity_view {
  Real* vx = nullptr;
  Real* vy = nullptr;
  Real* om = nullptr;
};

/// Restoring force and torque per particle (N/m, N m/m for unit thickness).
template <class Real>
struct force_view {
  Real* fx = nullptr;
  Real* fy = nullptr;
  Real* tq = nullptr;
};

/// Scene constants of the pair terms, Eqs. 8, 9, 12, 13 (V = D^2 the
/// particle volume per unit thickness, n0 the constant number density):
///   K_ij  = k_normal * mu_ij * w_ij / |r0|^2,   k_normal = V 4 d / n0
///   p_i   = -lambda_i * k_pressure * sum_j w_ij c_ij / |r0|,  k_pressure = d / n0
///   f_p   = -k_pressure_force * sum_j (p_i + p_j) w_ij r_ij / |r_ij|^2,  = V d / n0
template <class Real>
struct pair_coeffs {
  Real re = 0;
  Real k_normal = 0;
  Real k_pressure = 0;
  Real k_pressure_force = 0;
};

/// Particle-wise Rayleigh damping (Eqs. 25-30), C = h (a1 M + a2 K):
/// alpha_i = a1 h_i (1/s), beta_i = a2 h_i (s). The stiffness part uses the
/// restoring force g of the previous step (Eq. 29-30): the damped kernels
/// read it from `prev` and replace it with this step's.
///
/// Bond form (model::damping_form == rayleigh_form::bond; null otherwise):
/// the stiffness part is C_K = K_beta, the stiffness matrix of the same MPS
/// model with every particle's moduli scaled by its beta_i (mu = beta_i mu_i,
/// lam = beta_i lam_i), and `prev` holds g_beta of the previous step. The
/// bond pass writes p_beta (into p) and the elastic pair part of g_beta
/// (into g); the integrate pass adds its pressure part and integrates.
///
/// Bond form, fast tiles (`full`, model::damp_full): the particles in tiles
/// of max_lanes (a multiple of every batch width, so every instruction set
/// and any partition of the range cut at the same places). A tile whose
/// particles all have only neighbours of their own beta (full[t] == 0) runs
/// the particle form's arithmetic: there g_beta,i = beta_i g_i in exact
/// arithmetic (the pair term k (beta mu_i + beta mu_j) = beta k (mu_i + mu_j),
/// the pressure force's beta p_i + beta p_j = beta (p_i + p_j), as p_beta,j =
/// beta_j p_j for every j), so F_d = F + (beta_i / dt)(F^n - F^{n-1}) with
/// `prev` holding F^{n-1} there. Tiles with full[t] != 0 (a neighbour of
/// another beta: the band of width re about a jump of h) run the bond form
/// with `prev` holding g_beta^{n-1}. The full tiles gather p_beta of their
/// neighbours, so the bond pass writes p_beta in the full tiles and in the
/// fast tiles holding such a neighbour (tile_fast_pbeta), not elsewhere.
/// full == nullptr: every tile is full.
template <class Real>
struct damping_view {
  const Real* alpha = nullptr;
  const Real* beta = nullptr;
  force_view<Real> prev;
  const Real* mu = nullptr;   ///< bond form: beta_i mu_i
  const Real* lam = nullptr;  ///< bond form: beta_i lam_i
  Real* p = nullptr;          ///< bond form: p of the damping model
  force_view<Real> g;         ///< bond form: g_beta of this step (scratch; full tiles only)
  const std::uint8_t* full = nullptr;  ///< bond form: [stride / max_lanes], a damping_tile each
};

/// The kinds of tile of damping_view::full.
enum damping_tile : std::uint8_t {
  tile_fast = 0,        ///< the particle form's arithmetic, no p_beta
  tile_full = 1,        ///< the bond form
  tile_fast_pbeta = 2,  ///< fast, and p_beta for a full tile's gather
};

/// Runs fn(kind, b, e) on the runs [b, e) of [begin, end) (multiples of
/// max_lanes) whose tiles of max_lanes particles are all of one
/// damping_tile kind (damping_view::full; nullptr: all tile_full), in order.
template <class Fn>
inline void for_damping_tiles(const std::uint8_t* full, std::size_t begin, std::size_t end, Fn&& fn) {
  if (!full) {
    if (begin < end) fn(tile_full, begin, end);
    return;
  }
  std::size_t b = begin;
  while (b < end) {
    const std::uint8_t f = full[b / max_lanes];
    std::size_t e = (b / max_lanes + 1) * max_lanes;
    while (e < end && full[e / max_lanes] == f) e += max_lanes;
    e = e < end ? e : end;
    fn(damping_tile(f), b, e);
    b = e;
  }
}

/// Dashpots with 2E input on a set of boundary particles (Eqs. 21-24): the
/// force D rho V (2 e'(t) - v) per direction, as the acceleration
/// rate * (2 e'(t) - v), rate = V / D; plus an optional constant force per
/// particle (a static reaction held when a fixed base is replaced by the
/// viscous one). Only these particles pay for it (see boundary_pass).
template <class Real>
struct boundary_view {
  std::size_t count = 0;
  const std::int32_t* index = nullptr;  ///< particle indices
  const Real* rate_x = nullptr;         ///< V_x / D (1/s)
  const Real* rate_y = nullptr;         ///< V_y / D (1/s)
  const Real* fx = nullptr;             ///< constant force (N/m); nullptr: none
  const Real* fy = nullptr;
  Real* vx_old = nullptr;               ///< scratch [count]: v^{n-1/2} saved before the step
  Real* vy_old = nullptr;
};

/// Parameters of one leapfrog step.
template <class Real>
struct step_params {
  Real dt = 0;
};

}  // namespace mpsquake
