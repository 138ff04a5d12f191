// mpsquake/contacts.hpp: new contacts (method spec "Failure", last item).
//
// Two particles with no intact bond that come closer than the contact
// distance (D) form a contact: at that moment its rest vector is the current
// separation (in the frame of the mean rotation, as a bond's r0, see
// failure.hpp), so it starts unstrained. A contact carries the normal
// (compression only) and shear terms of Eqs. 8-9 with mu_ij, no cohesion
// (tau_max = sigma^n tan(phi_ij), the shear returned exactly onto it as for a
// bond) and no pressure term. While extended (c_ij > 0) it carries no force;
// it is dropped when the particles are no longer closer than the contact
// distance. This is DEM's contact.
//
// Storage: per particle a fixed number of contact slots (slot-major: slot q
// of particle i at q * stride + i), each particle holding its own side of
// every contact, so that every kernel writes only the entries of its own
// particles. Both ends compute bitwise opposite vectors and equal scalars,
// so they form, slip and drop a contact together.
//
// Detection looks at two kinds of pair, and only at particles where a contact
// can form:
//  - broken bonds (and the never-bonded slots of a frictional wall, w = 0 from
//    the start): read from the particle's own bond slots;
//  - pairs that were never bonded (more than re apart at the start): a Verlet
//    list of such pairs closer than D + skin, built from cell lists over the
//    current positions sorted by the Morton key of their cell. The grid is
//    sized to the bounding box of the particles at each build (no fixed
//    domain box that a particle could leave), and the list is rebuilt only
//    when some particle has moved more than skin/2 since the last build. In
//    an intact lattice no never-bonded pair is within D + skin (re > 2 D), so
//    the list is empty and costs nothing per step.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsquake/aligned_vector.hpp"
#include "mpsquake/failure.hpp"
#include "mpsquake/permutation.hpp"
#include "mpsquake/views.hpp"

namespace mpsquake {

template <class Real>
struct contact_view {
  int capacity = 0;         ///< contact slots per particle
  std::size_t stride = 0;   ///< = the model's stride
  std::int32_t* j = nullptr;  ///< [capacity * stride] partner index, -1 empty
  Real* r0x = nullptr;        ///< rest vector (rotation frame of the bonds)
  Real* r0y = nullptr;
  Real* inv_r0 = nullptr;     ///< 1 / |r| at formation
  Real* w = nullptr;          ///< weight at formation (Eq. 10)
  std::int32_t* count = nullptr;  ///< [stride] used slots (slots 0 .. count-1)
};

/// Candidate pairs of the Verlet list, CSR: partners of particle i are
/// j[start[i] .. start[i+1]), sorted.
struct contact_candidates {
  std::vector<std::int32_t> start;
  std::vector<std::int32_t> j;
  std::size_t pairs() const { return j.size() / 2; }
};

/// Positions and bond slots needed by detection.
template <class Real>
struct contact_geometry {
  const double* x0 = nullptr;  ///< reference positions (double)
  const double* y0 = nullptr;
  const std::int32_t* real = nullptr;  ///< [stride] 1 for a real, movable-or-fixed particle, 0 padding
  const std::int32_t* fixed = nullptr; ///< [stride] 1 for a fixed (rigid) particle
  /// The open bond slots (mark_open_slots), [open_slot_words(slots) * stride];
  /// nullptr: no contact forms from a bond slot
  const std::uint64_t* open_bits = nullptr;
  Real contact_distance = 0;           ///< D
  Real re = 0;                         ///< influence radius (the weight of a contact)
};

/// The open bond slots of a particle as a bit set: slot k is open when its
/// bond is broken or was never made (w = 0) and it is not empty (j != i).
/// Slot k of particle i is bit k % 64 of bits[(k / 64) * stride + i]; a
/// particle has open_slot_words(slots) words. The contact pass looks for new
/// contacts in the open slots only, so it reads neither the weights nor the
/// slots of the intact bonds.
constexpr int open_slot_words(int slots) noexcept { return (slots + 63) / 64; }

/// Sets the words of particle i from the weights w (in the layout of nv).
template <class Real>
void mark_open_slots(const neighbour_view<Real>& nv, const Real* w, std::size_t i,
                     std::uint64_t* bits) noexcept;

/// Builds the Verlet list: never-bonded pairs (no bond slot of i points at
/// j) of real particles, not both fixed, closer than `radius` at the current
/// positions. Throws std::runtime_error naming the particle if a position is
/// not finite.
template <class Real>
contact_candidates build_contact_candidates(const neighbour_view<Real>& nv,
                                            const contact_geometry<Real>& g,
                                            const state_view<Real>& s, std::size_t n,
                                            double radius);

struct contact_counts {
  std::int64_t formed = 0, dropped = 0, slipped = 0, overflow = 0;
};

/// Detection and contact forces for particles [begin, end) (any range; the
/// result does not depend on the partition): forms the contacts of the
/// particle (from its broken bond slots and its candidates), drops the
/// separated ones, returns the sliding ones onto the friction cap and adds
/// the contact forces and torques to `f` (no correction of the damping's
/// previous force is needed: forming, sliding and dropping keep the contact
/// force continuous).
/// Per-particle counts of formed/dropped/slipped/overflowed contact sides go
/// to `counts` (may be null: [4 * stride], in that order). Scalar.
template <class Real>
void contact_pass(const contact_view<Real>& cv, const contact_candidates& cand,
                  const neighbour_view<Real>& nv, const contact_geometry<Real>& g,
                  const strength_view<Real>& st, const material_view<Real>& mv,
                  const state_view<Real>& s, const pair_coeffs<Real>& pc,
                  const force_view<Real>& f, std::int32_t* counts, std::size_t begin,
                  std::size_t end);

// --- Plane walls (a container's sides and floor; kernels/walls.cpp) ---------
//
// A rigid frictional plane wall, fixed in the model's frame: the line
// through (px, py) with unit normal (nx, ny) into the body. A movable
// particle whose disc (diameter D) overlaps it by delta = D/2 - d (d the
// centre's distance from the line) gets the normal force k delta and a
// tangential spring k (a - t) to the anchor a where the contact began,
// capped at tan(phi) times the normal force (the anchor slides along with
// the particle when the cap is reached, as a bond's r0 in a slip). k is the
// stiffness of a bond of length D to a fixed particle, k_normal mu_i w(D) /
// D^2, so a wall is as stiff as the body.
struct plane_wall {
  double px = 0, py = 0, nx = 0, ny = 1, tanphi = 0;
  std::vector<std::int32_t> near;    ///< candidates (index), from the last wall_candidates
  std::vector<std::int32_t> active;  ///< in contact now, sorted
  std::vector<double> anchor;        ///< tangential anchor of each active contact
  std::int64_t slipping = 0;
};

struct wall_counts {
  std::int64_t contacts = 0;  ///< particles touching a wall now
  std::int64_t slipping = 0;  ///< of which sliding along it in this step
};

/// The wall's candidates: the movable real particles (real[i] && !fixed[i])
/// among the first n whose centre is within D/2 + skin of the line.
template <class Real>
void wall_candidates(plane_wall& wl, const contact_geometry<Real>& g, const state_view<Real>& s,
                     std::size_t n, double D, double skin);

/// Adds the wall contact forces of every wall to f and updates each wall's
/// contacts and anchors. Serial, walls in order and particles in candidate
/// order: the result does not depend on the thread count.
template <class Real>
wall_counts wall_pass(std::span<plane_wall> walls, const double* x0, const double* y0,
                      const state_view<Real>& s, const Real* mu, double k_normal, double D,
                      double re, const force_view<Real>& f);

/// The wall's contacts (and their anchors) under the indices of a re-sort,
/// kept sorted.
void wall_rename(plane_wall& wl, const particle_permutation& p);

}  // namespace mpsquake
