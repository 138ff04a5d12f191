// mpsquake/model.hpp: the particle and bond storage of one body, and its
// generation on a square lattice.
//
// Storage is a structure of arrays, every array `stride` long (the particle
// count padded to max_lanes) and 64-byte aligned. Particles are kept in row
// order (or the Morton order of their cells: particle_order); `id` is a
// stable identity that survives
// re-sorting (index_of_id is its reverse map), and the neighbour table is
// permuted with the particles, so bonds and their state follow.
//
// The state is double-buffered: the force pass reads time level n from
// buffer `cur` and writes n+1 into the other; swap_state() flips them.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mpsquake/aligned_vector.hpp"
#include "mpsquake/permutation.hpp"
#include "mpsquake/views.hpp"

namespace mpsquake {

/// Elastic constants of one material (SI units: kg/m3, Pa).
struct material {
  std::string name;
  double rho = 0;
  double mu = 0;
  double lambda = 0;
  double damping = 0;  ///< Rayleigh damping ratio h (0.05 = 5 %), Eqs. 25-30
  /// Micro strength of the bonds (Eqs. 31-37), used only by scenes with
  /// failure: cohesion c (Pa; also the tensile strength) and friction angle
  /// phi (degrees). A bond takes the means of its two particles' values.
  double cohesion = 0;
  double friction_deg = 0;

  /// From the engineering constants of the shared cases: unit weight in
  /// kN/m3 (rho = gamma / 9.81 m/s2), shear modulus G in MPa and Poisson's
  /// ratio; plane strain, lambda = 2 G nu / (1 - 2 nu). Throws on values
  /// outside their physical range.
  static material from_engineering(std::string name, double unit_weight_kn_m3, double shear_mpa,
                                   double poisson);
  double vp() const;  ///< sqrt((lambda + 2 mu) / rho)
  double vs() const;  ///< sqrt(mu / rho)
  double poisson() const;
};

struct point2 {
  double x = 0;
  double y = 0;
};

/// A simple polygon (no holes), vertices in either orientation.
struct polygon {
  std::vector<point2> vertices;
  /// Centre-inside test; points on an edge count as inside.
  bool contains(point2 p) const;
  static polygon rectangle(double x0, double y0, double x1, double y1);
  /// The bounding box of the vertices (+-1e300 inverted when empty).
  struct box {
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  };
  box bounds() const;
  /// The enclosed area (shoelace; the polygon is simple).
  double area() const;
};

/// Where the material index of a lattice point comes from: the last region
/// that contains it, else `default_material`.
struct region {
  polygon shape;
  int material = 0;
};

/// Order of the particles in memory (the index of each particle).
///   rows    row by row: key (round((y - y_min) / D), x), so that a lattice
///           row is stored left to right and the rows one after the other.
///           The max_lanes particles of a batch then have consecutive
///           neighbours in most slots (neighbour_view::runs): the kernels load
///           them contiguously instead of gathering, and every array is read
///           as a few streams (the hardware prefetcher keeps up at any size).
///   morton  the Morton order of cells of cell_over_D (the neighbours of a
///           batch are gathered; a cache-friendly order for gathers).
enum class particle_order { rows, morton };

/// Correction of the stiffness of the bonds near a free surface (scene key
/// lattice.surface_correction): factors per bond slot fixed at set-up from
/// the reference configuration (model::set_surface_correction), all exactly
/// 1 where both ends have a full neighbourhood (n_i = n0), so the bulk keeps
/// its bits. Per slot (i, j): the pair factor f_ij = f_ji (K_ij uses
/// f_ij w_ij, Eqs. 8, 9) and the pressure factors a_ij of i's end (p_i sums
/// a_ij w_ij c_ij / |r0|, Eq. 13) and a_ji (the pressure force
/// (a_ij p_i + a_ji p_j) w_ij r_ij / |r_ij|^2, Eq. 12: the gradient of the
/// pressure energy, equal and opposite):
///   none    no factors: the seed's method, no special treatment (the
///           missing neighbours lower the stiffness near a surface);
///   volume  the volume method of peridynamics (Le and Bobaru 2018) with the
///           MPS number density as the neighbourhood "volume":
///           f = a = 2 n0 / (n_i + n_j), n_i = sum_j w_ij (reference);
///   moment  the moment fit: per particle the symmetric 2x2 tensor H_i with
///           sum_j w_ij (n H_i n) n n^T = (n0 / d) I (n = r0 / |r0|; the
///           bulk moment; H = I in the bulk), a_ij = n H_i n, f_ij =
///           (a_ij + a_ji) / 2. Any homogeneous strain then gives the bulk
///           pressure -lambda tr(eps) at every particle, exactly, and
///           (to the difference of the two ends' H) the bulk pair stress
///           2 mu eps.
/// Failure (Eqs. 31-37) compares the bond's stresses with the strength:
/// sigma^n uses the corrected p (a better estimate of the continuum
/// pressure) and the unscaled bond term 2 mu c / |r0|, tau is unscaled, c and
/// phi are the material's: the factors change the stiffness, not the
/// strength.
enum class surface_correction { none, volume, moment };
/// "none", "volume", "moment"
const char* to_string(surface_correction c) noexcept;

struct lattice_spec {
  double D = 1;            ///< lattice spacing = particle diameter (m)
  double re_over_D = 2.1;  ///< influence radius re / D (2.1: 12 neighbours, 3.1: 28)
  polygon domain;          ///< lattice centres (D/2 + i D + offset_x, D/2 + j D + offset_y) kept inside it
  /// Shift of the lattice (m, |offset| < D): which sites fall on the
  /// domain's edges. A site on an edge is inside.
  double offset_x = 0;
  double offset_y = 0;
  std::vector<material> materials;
  std::vector<region> regions;
  int default_material = 0;
  /// Periodic lengths (0: not periodic). A periodic direction bonds across
  /// the period with the minimum-image reference vector.
  double period_x = 0;
  double period_y = 0;
  /// Order of the particles.
  particle_order order = particle_order::rows;
  /// Cells for the Morton order, in units of D (0: one cell per re).
  double cell_over_D = 0;
  /// Use the lattice layout of the neighbour table when every bond is a
  /// lattice vector (see neighbour_view): a quarter of the bytes per slot.
  bool lattice_layout = true;
  /// The surface correction of the bond stiffness (surface_correction).
  surface_correction surface = surface_correction::none;
};

/// Lattice constant n0 (Eq. 11): sum of w over the neighbours of an interior
/// particle of the perfect square lattice, for re = re_over_D * D.
double lattice_n0(double re_over_D);
/// Number of lattice neighbours within re of an interior particle.
int lattice_neighbours(double re_over_D);

/// Interleaves the bits of (ix, iy): the Morton key of a cell.
std::uint64_t morton_key(std::uint32_t ix, std::uint32_t iy) noexcept;

/// The permutation (new index k holds point perm[k]) that puts the points
/// (x[i], y[i]) row by row: key (llround((y - y_ref) / D), x, y), ties by
/// index (particle_order::rows; the failure solver re-sorts current
/// positions with it).
std::vector<std::int32_t> row_permutation(std::span<const double> x, std::span<const double> y,
                                          double D, double y_ref);
/// The same for the Morton order of cells of size `cell` from the points'
/// lowest corner: key (Morton key, y, x), ties by index; cell indices beyond
/// 2^32 - 3 are clamped (a long run-out folds into the last cells).
std::vector<std::int32_t> morton_permutation(std::span<const double> x, std::span<const double> y,
                                             double cell);

/// The run table of a neighbour table (neighbour_view::runs), either layout
/// of the reference vectors:
/// for each group of max_lanes particles and slot k the first neighbour
/// index when the group's neighbours in slot k are consecutive, else -1.
template <class Real>
avector<std::int32_t> run_table(const neighbour_view<Real>& nv);

/// The stiffness-proportional Rayleigh damping (Eqs. 25-30):
///   particle  C_K = a2 H K (the paper's: the rows of K scaled by h_i);
///   bond      C_K = a2 K[h mu, h lambda], the stiffness matrix of the same
///             model with every particle's moduli scaled by its h.
/// What the bond form does with each term (docs/architecture.md, "The bond
/// form of the stiffness damping"):
///   - a bond's normal + shear term, the gradient of (1/2) k_b |u_ij|^2 with
///     k_b ~ (mu_i + mu_j) / 2, is damped by h_b = (h_i mu_i + h_j mu_j) /
///     (mu_i + mu_j) (each half of the bond by its particle's h; the mean
///     (h_i + h_j) / 2 where mu_i = mu_j);
///   - the pressure term, the gradient of sum_i (V/2) lambda_i s_i^2 with
///     s_i = (d/n0) sum_j w c_ij / |r0| (p_i = -lambda_i s_i, a sum over
///     i's bonds), is damped particle by particle: h_i lambda_i s_i^2, i.e.
///     p_beta,i = beta_i p_i in the same (p_i + p_j) force. (Weighting each
///     bond's share of p and of the force by h_b would be symmetric too but
///     quadratic in h: h^2 K for one h everywhere.)
/// Both are sums of positive semi-definite terms with weights >= 0, so C_K
/// is symmetric and positive semi-definite: it dissipates. For one h
/// everywhere it is a2 h K, the particle form; in the continuum limit it is
/// a complex modulus per particle, as element-wise (FEM) damping, continuous
/// in total stress at a jump of h.
enum class rayleigh_form { particle, bond };

template <class Real>
class model {
 public:
  // --- sizes and constants
  std::size_t n = 0;       ///< particles
  std::size_t stride = 0;  ///< padded particle count
  int slots = 0;           ///< neighbour slots per particle
  double D = 0;
  double re = 0;
  double n0 = 0;
  std::vector<material> materials;

  // --- identity and geometry (not read by the kernels)
  avector<double> x0, y0;        ///< reference positions X
  avector<std::int32_t> id;      ///< stable identity of the particle at each index
  avector<std::int32_t> mat;     ///< material index
  avector<std::int32_t> nbonds;  ///< real (non-padding) slots per particle
  std::vector<std::int32_t> index_of_id;

  // --- per-particle constants
  avector<Real> inv_m, inv_i, mu, lam;

  // --- kinematic state, double-buffered, and leapfrog velocities
  std::array<avector<Real>, 2> ux, uy, th, qs, qc;
  int cur = 0;
  avector<Real> vx, vy, om;

  // --- per-step outputs
  avector<Real> p;           ///< pressure of the last pressure pass
  avector<Real> fx, fy, tq;  ///< restoring force of the last force pass (if stored; a damped
                             ///< model keeps the complete one in gx_prev, gy_prev, gt_prev)

  // --- particle-wise Rayleigh damping (Eqs. 25-30); empty arrays when no
  // material is damped (the solver then runs the undamped kernels)
  double rayleigh_a1 = 0;  ///< 2 w1 w2 / (w1 + w2), for h = 1 (1/s)
  double rayleigh_a2 = 0;  ///< 2 / (w1 + w2), for h = 1 (s)
  avector<Real> damp_alpha, damp_beta;  ///< a1 h_i, a2 h_i
  avector<Real> gx_prev, gy_prev, gt_prev;  ///< restoring force of the previous step
  /// The form of the stiffness part (rayleigh_form): particle (the paper's
  /// H K) or bond (K_beta, the model with moduli beta_i mu_i, beta_i lam_i).
  rayleigh_form damping_form = rayleigh_form::particle;
  /// bond form only: beta_i mu_i, beta_i lam_i; p_beta and g_beta (scratch)
  avector<Real> damp_mu, damp_lam, damp_p, damp_fx, damp_fy, damp_tq;
  /// bond form only: damping_view::full, [stride / max_lanes], tile_full
  /// for a tile of max_lanes particles with some neighbour of another beta
  /// (the full bond form), tile_fast (or tile_fast_pbeta: it also writes
  /// p_beta for a full tile to gather) for a tile run with the particle
  /// form's arithmetic (exact there, views.hpp); g*_prev then holds
  /// g_beta^{n-1} in the full tiles and F^{n-1} in the fast ones. Made by compute_bond_tiles (from
  /// set_rayleigh, reorder and the elastic solver's set-up).
  avector<std::uint8_t> damp_full;
  /// bond form: every tile full (the reference path of the tests; default
  /// false). Takes effect at the next compute_bond_tiles.
  bool bond_all_full = false;
  void compute_bond_tiles();
  /// The fraction of the tiles holding real particles that are full (bond
  /// form; 0 otherwise).
  double bond_full_fraction() const;
  bool damped() const noexcept { return !damp_alpha.empty(); }
  bool bond_damped() const noexcept { return damped() && damping_form == rayleigh_form::bond; }
  /// Sets a1, a2 from the reference frequencies (Hz) and alpha, beta from
  /// each particle's materials[mat].damping; clears them when every h is 0.
  /// Throws std::invalid_argument unless 0 < f1 < f2 (when damped).
  void set_rayleigh(double f1_hz, double f2_hz, rayleigh_form form = rayleigh_form::particle);
  damping_view<Real> damping();
  /// The damping model of the bond form (moduli beta_i mu_i, beta_i lam_i):
  /// its restoring force is g_beta.
  material_view<Real> damping_material() const;

  // --- neighbour table: entry (k, i) at slot(k, i), blocks of max_lanes
  // particles with their slots together (slot_index). The per-slot arrays
  // are always filled (general layout); with lattice_layout slot k is
  // lattice direction k for every particle and the kernels read its
  // reference vector from lat_r0x[k], ... instead.
  avector<index_t<Real>> nbr;
  avector<Real> r0x, r0y, inv_r0;
  /// Where entry (k, i) of nbr, r0x, r0y, inv_r0 lives.
  std::size_t slot(int k, std::size_t i) const noexcept { return slot_index(slots, k, i); }

  bool lattice_layout = false;
  avector<Real> lat_r0x, lat_r0y, lat_inv_r0;

  /// Per-slot factors of the surface correction (neighbour_view::factor,
  /// pfactor, pfactor_j: f_ij, a_ij, a_ji; the blocked layout of nbr,
  /// permuted with it); empty: none (the kernels then run without them,
  /// bitwise the uncorrected model).
  surface_correction correction = surface_correction::none;
  avector<Real> bond_factor, press_factor, press_factor_j;
  /// neighbour_view::skin of the factors (rebuilt by reorder)
  avector<std::uint8_t> skin_groups;
  void compute_skin();
  /// Computes bond_factor from the reference configuration (the current
  /// bonds' r0 and weights, any layout, order, re, material) for the
  /// correction c (surface_correction); none clears it. Call before any
  /// bond_state is made from the model (the failure state folds the factor
  /// into its weights).
  void set_surface_correction(surface_correction c);

  /// see neighbour_view::runs; kept for any order (rebuilt by reorder)
  avector<std::int32_t> runs;
  /// The particle count (= n).
  std::size_t particles() const noexcept { return n; }
  /// Rebuilds the run table from the neighbour table.
  void compute_runs() { runs = run_table(neighbours_general()); }

  pair_coeffs<Real> coeffs() const;
  /// The view the kernels should use (lattice layout when the model has it).
  neighbour_view<Real> neighbours() const;
  /// The same table in the general layout (per-slot arrays).
  neighbour_view<Real> neighbours_general() const;
  material_view<Real> material_data() const;
  state_view<Real> state() const;
  state_out<Real> next_state();
  velocity_view<Real> velocities();
  force_view<Real> forces();
  void swap_state() noexcept { cur ^= 1; }

  /// Particle i no longer moves (inv_m = inv_i = 0): a clamp.
  void fix(std::size_t i);
  /// Sets u, theta of the current state (keeps the quarter-angle sin/cos in step).
  void set_displacement(std::size_t i, double ux_, double uy_, double th_);
  /// Number of real bonds (each counted once).
  std::size_t bond_count() const;

  /// Re-sorts the particles: new index k holds the particle that was at perm[k].
  /// Every array follows, neighbour indices are remapped, identities kept.
  void reorder(std::span<const std::int32_t> perm);
  /// The same with the permutation built (a caller that moves its own
  /// arrays with it too, as failure_solver's re-sort).
  void reorder(const particle_permutation& p);

  /// Sorts the particles into the Morton order of their cells of size `cell`.
  void morton_sort(double cell);
  /// Sorts the particles row by row (particle_order::rows).
  void row_sort();
  /// The order the model was built in (a re-sort keeps it).
  particle_order order = particle_order::rows;
};

/// Generates the lattice, materials and bonds of `spec`, in spec.order.
/// Throws std::invalid_argument with the offending field on bad input.
/// The lattice sites of a spec: the centres (D/2 + i D, D/2 + j D) inside
/// the domain, row by row, with the material of the last region holding
/// each (else the default) and the site indices (i, j). Validates the spec.
struct lattice_sites {
  std::vector<point2> points;
  std::vector<int> material;
  std::vector<std::array<long, 2>> site;
};
lattice_sites lattice_points(const lattice_spec& spec);

template <class Real>
model<Real> build_lattice(const lattice_spec& spec);

/// Builds a model from explicit points (x, y, material index) with bonds
/// between every pair closer than re = re_over_D * D.
template <class Real>
model<Real> build_from_points(std::span<const point2> points, std::span<const int> material_index,
                              std::vector<material> materials, double D, double re_over_D,
                              double period_x = 0, double period_y = 0, double cell_over_D = 0,
                              bool lattice_layout = true,
                              particle_order order = particle_order::rows);

/// The same model in another precision (the same bonds and order).
template <class To, class From>
model<To> convert(const model<From>& m);

}  // namespace mpsquake
