// mpsquake/failure_solver.hpp: the time stepper of a scene with failure.
//
// One step is a table of stages (stages(), mpsquake/step_table.hpp,
// docs/step-graph.md); the executor makes its plan (executor::plan): with a
// tbb_executor a oneTBB flow graph whose edges follow from the arrays each
// stage reads and writes, otherwise the stages in order. By default
// (failure_solver_options::fused):
//
//   contact list    only when some particle has moved more than skin/2
//                   since the last build: the Verlet list of never-bonded
//                   pairs (contacts.hpp), maybe a re-sort; the body force
//   fused sweep     per block: p_i over the intact bonds; lagging by the
//                   neighbour reach, break / slip every bond, pair forces of
//                   the updated bonds, body force m (g - a_frame(t_n)); form /
//                   drop / slide contacts, add their forces
//   sweep strips    the same forces and contacts for the particles near the
//                   ends of each task's range (after every pressure)
//   sweep close     the step's flags; the sweep's time split
//   walls           plane-wall contacts (serial)
//   integrate       leapfrog, with the particle-wise Rayleigh damping when
//                   the model is damped (the damped integrate kernel)
//   swap            cur ^= 1, t += dt
//   counts          the counts of the step summed (may overlap integrate)
//
// With fused = false the sweep's three stages are the passes pressure,
// failure + force, contacts.
//
// Moving frame: a rigid container on a shaking table is modelled in the
// table's frame: table and walls are fixed particles, and every particle
// feels the body force -m a_table(t). In this frame displacements are
// relative to the table (what the collapse criterion measures) and the mass-
// proportional damping acts on the velocity relative to the table; absolute
// quantities are the relative ones plus the table's (integrated exactly from
// its motion). The forces depend only on differences of positions, so this
// is the same model as a moving container.
//
// A scene without failure never builds this solver (elastic_solver runs it
// at the elastic speed).
#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mpsquake/contacts.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/failure.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/motion.hpp"
#include "mpsquake/step_table.hpp"
#include "mpsquake/timestep.hpp"

namespace mpsquake {

namespace detail {
class state_archive;
}

/// Thrown when the state stops being finite or bounded: names the step and
/// the particles.
class instability_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct failure_solver_options {
  isa kernels = best_isa();
  std::size_t grain = 1024;
  double skin_over_D = 0.3;             ///< Verlet skin
  double contact_distance_over_D = 1.0; ///< contacts form closer than this
  int contact_capacity = 8;             ///< contact slots per particle
  std::size_t check_interval = 64;      ///< steps between checks of a finite, bounded state
  /// At a Verlet build, re-sort the particles (in the model's order of
  /// their current positions: rows, or Morton cells) when some particle has
  /// moved more than this (in D) since the last sort, so that memory stays
  /// local as the body deforms (0: never). Invisible in the results: every
  /// particle keeps its slots in their order, so the sums are the same bits.
  double resort_over_D = 4.0;
  double max_speed = 0;                 ///< m/s; 0: 100 x the largest Vp
  /// Run the pressure, force and contact passes as one sweep: each task
  /// computes the pressure of its particles block by block and, lagging by
  /// the neighbour reach (bond_state::reach), the forces and contacts of
  /// those whose neighbours all have theirs, while their bond state and
  /// neighbours are still in cache; the particles within the reach of a
  /// task's ends follow after all pressures. Invisible in the results (every
  /// particle's pressure, force and contacts are the same operations on the
  /// same values). The sweep's wall time is split among
  /// failure_timings::pressure, force and contacts in the proportion of the
  /// time its tasks spent in each. false: three passes.
  bool fused = true;
  std::size_t fused_block = 256;  ///< particles per block of the sweep (a multiple of max_lanes)
};

/// Totals over the whole body (each bond / contact counted once).
struct failure_stats {
  std::int64_t broken = 0;          ///< bonds broken so far
  std::int64_t slipping = 0;        ///< bonds that slipped in the last step
  std::int64_t contacts = 0;        ///< contacts now
  std::int64_t contacts_formed = 0; ///< so far
  std::int64_t contact_overflow = 0;///< contact sides not stored for lack of slots, so far
  std::int64_t candidate_builds = 0;///< Verlet list builds
  std::int64_t candidate_pairs = 0; ///< pairs in the current list
  std::int64_t resorts = 0;         ///< re-sorts of the particles
  std::int64_t wall_contacts = 0;   ///< particles touching a wall now
  std::int64_t wall_slipping = 0;   ///< of which sliding along it in the last step
};

/// Wall time spent in each stage of the step so far (s), for the cost report.
struct failure_timings {
  double candidates = 0;  ///< Verlet list builds (and the moved-far-enough check)
  double pressure = 0;
  double force = 0;       ///< failure update + bond forces
  double contacts = 0;    ///< contact formation, forces, drops
  double walls = 0;
  double integrate = 0;
  double counts = 0;      ///< summing the step's counts, the state check
  double total() const { return candidates + pressure + force + contacts + walls + integrate + counts; }
};

/// The arrays of the step with failure, as the stage table names them
/// (failure_solver::array_names()).
enum class failure_array : unsigned {
  order,       ///< the particles' order: a re-sort permutes every per-particle array
  state,       ///< u^n, theta^n: buffer cur
  clock,       ///< buffer index cur, t, the step count (and the frame motion at t)
  candidates,  ///< the Verlet list
  body_force,  ///< the body force of the step
  bonds,       ///< bond state (w, r0, slips) and the neighbour table
  strength,    ///< cohesion, tan(phi)
  material,    ///< mu, lambda, 1/m, 1/I, mass
  p,           ///< pressure
  f,           ///< force and torque
  open,        ///< open bond slots (bits)
  contacts,    ///< contact slots
  counts,      ///< per particle: slipped, broken; contact counts
  flags,       ///< the step's flags: some bond broke, contacts on, open slots, contact slots
  sweep_time,  ///< the fused sweep's clock
  walls,       ///< plane walls and their contacts
  stats,       ///< failure_stats
  v,           ///< velocities
  damping,     ///< alpha, beta (damped models)
  g_prev,      ///< the previous restoring force (damped models)
  next_state,  ///< u^{n+1}, theta^{n+1}: buffer cur^1
};

template <class Real>
class failure_solver {
 public:
  /// The step, stage by stage (docs/step-graph.md): with the fused sweep
  /// (failure_solver_options::fused) or the three passes; the names of the
  /// arrays its stages read and write (indexed by failure_array).
  static std::span<const stage<failure_solver>> stages(bool fused);
  static std::span<const char* const> array_names();

  /// dt is checked against `limit` (std::invalid_argument above it).
  failure_solver(model<Real>& m, double dt, const dt_estimate& limit, executor& ex,
                 failure_solver_options opt = {});
  failure_solver(const failure_solver&) = delete;
  failure_solver& operator=(const failure_solver&) = delete;
  ~failure_solver();

  /// Pairs for which `unbonded(id_i, id_j)` is true start without a bond
  /// (w = 0, not counted as broken); they interact through contacts only,
  /// e.g. a body against a frictional wall.
  void unbond(const std::function<bool(std::int32_t, std::int32_t)>& unbonded);

  /// A rigid frictional plane wall (fixed in the solver's frame): the line
  /// through (px, py) with unit normal (nx, ny) pointing into the body. A
  /// particle whose disc (diameter D) overlaps the wall by delta gets the
  /// normal force K delta along n and a tangential spring K s (s: the
  /// tangential travel of its centre since the contact began), capped at
  /// tan(phi) times the normal force (the spring's anchor then slides
  /// with it); no cohesion, no torque, released when the disc leaves the
  /// wall. K is the stiffness of a bond of length D to a fixed particle
  /// (k_normal mu w(D) / D^2), so a wall is as stiff as the body.
  void add_wall(double px, double py, double nx, double ny, double friction_deg);

  /// An external force: `hook` (empty: none) is called once per step in the
  /// walls stage, after the bond and contact forces and before the
  /// integration, and may add to the model's forces (model::forces(), at the
  /// current indices: a re-sort may have happened at the start of the step,
  /// find particles by identity). The biaxial test's confining traction
  /// (sim/biaxial_driver.hpp). Not saved by io_state.
  void set_force_hook(std::function<void()> hook) { force_hook_ = std::move(hook); }

  /// Makes every bond unbreakable (cohesion 1e30 Pa): a scene with gravity
  /// or a container but without failure.
  void disable_failure();

  /// Gravity (m/s2, as a vector; e.g. (0, -9.81)).
  void set_gravity(double gx, double gy) { gx_ = gx; gy_ = gy; }
  /// Horizontal acceleration of the frame (the shaking table): the body
  /// force -m a(t) of the moving frame. Null: none.
  void set_frame_motion(std::shared_ptr<const motion> ax) { frame_ = std::move(ax); }

  /// Static state under gravity: steps with mass-proportional damping
  /// `alpha` (1/s, no stiffness part) until the kinetic energy is below
  /// `tolerance` times the work done by gravity (checked every 32 steps; 8
  /// checks in a row, after at least `min_time`), or `max_time`; then zero
  /// velocities, t = 0. The frame motion is held off during it.
  /// Returns the simulated time it took. `progress` (may be empty) is
  /// called at each check with (t, kinetic / work) and returns false to
  /// stop the stage there (the state is then left as it is, not at rest).
  double relax(double alpha, double min_time, double max_time, double tolerance,
               const std::function<bool(double, double)>& progress = {});

  void step(std::size_t count = 1);
  double time() const noexcept { return time_; }
  std::size_t steps() const noexcept { return steps_; }
  double dt() const noexcept { return dt_; }
  model<Real>& body() noexcept { return m_; }
  const failure_stats& stats() const noexcept { return stats_; }
  const failure_timings& timings() const noexcept { return timings_; }
  /// Restores the timings (saved states).
  void set_timings(const failure_timings& t) noexcept { timings_ = t; }
  /// Saved states (simulation::save, restore): writes or reads every array
  /// and counter a step reads or changes, into or from a solver built for
  /// the same scene (sim/simulation_state.cpp).
  void io_state(detail::state_archive& a);

  /// Re-sorts the particles now (see failure_solver_options::resort_over_D).
  void resort_now() { resort(); }

  /// The broken bonds, as pairs of particle indices (i < j).
  std::vector<std::pair<std::int32_t, std::int32_t>> broken_pairs() const;
  /// Kinetic energy (translation + rotation) at the last half step (J/m).
  double kinetic_energy() const;
  /// Throws instability_error if a particle's state is not finite or moves
  /// faster than the bound.
  void check_state() const;

  /// Virial stress of each particle (Pa, index order, n entries each) from
  /// the forces of its intact bonds and its contacts at the current state,
  /// sigma_i = sum_j r_ij (x) f_ij / (2 D^2), as virial_stress for an intact
  /// body. The pressures m.p must be those of the current state
  /// (failure_pressure_pass). Walls are external and not included.
  void virial_stress(double* sxx, double* syy, double* sxy);

  bond_state_view<Real> bonds();
  /// The neighbour view the bond state is laid out in (slot k of particle i
  /// at bond_neighbours().at(k, i), the model's blocked layout).
  neighbour_view<Real> bond_neighbours() const { return bonds_.neighbours(m_); }
  contact_view<Real> contacts();
  strength_view<Real> strength() const;

 private:
  // the stages' bodies (kernels/failure_step.cpp)
  void candidates();
  void pressure_chunk(std::size_t b, std::size_t e);
  void force_chunk(std::size_t b, std::size_t e);
  bool contacts_begin();
  void contacts_chunk(std::size_t b, std::size_t e);
  bool sweep_begin();
  void sweep_chunk(std::size_t b, std::size_t e);
  void strips_chunk(std::size_t b, std::size_t e);
  void sweep_close();
  void walls();  ///< wall_pass over every wall (serial), its counts into stats_
  void integrate_chunk(std::size_t b, std::size_t e);
  void swap();
  void count_step();
  struct step_views;               ///< the views every stage reads (kernels/failure_step.cpp)
  /// The force pass over [b, e) and the open slots of the particles whose bonds broke
  void force_range(const step_views& v, std::size_t b, std::size_t e, std::atomic<bool>& broke);
  step_views views_now();
  body_force_view<Real> body_;    ///< body force of the step (the contact-list stage)
  void rebuild_candidates_if_needed();
  void resort();
  avector<Real> ux_sort_, uy_sort_;  ///< displacements at the last sort
  std::function<void()> force_hook_;  ///< set_force_hook
  std::vector<plane_wall> walls_;  ///< wall contacts (contacts.hpp, wall_pass)
  model<Real>& m_;
  executor& ex_;
  failure_solver_options opt_;
  double dt_;
  double time_ = 0;
  std::size_t steps_ = 0;
  double gx_ = 0, gy_ = 0;
  double body_ax_ = 0, body_ay_ = 0;  ///< body acceleration of the previous step
  std::shared_ptr<const motion> frame_;
  failure_stats stats_;
  failure_timings timings_;
  double max_speed_ = 0;
  // bond state and neighbour indices, in the model's blocked layout
  mpsquake::bond_state<Real> bonds_;
  // per particle
  avector<Real> coh_, tanphi_, mass_, slipped_, broken_;
  avector<std::int32_t> real_, fixed_;
  /// The open bond slots of each particle (mark_open_slots): rebuilt for a
  /// particle whose bond broke, and for all after unbond and a re-sort
  avector<std::uint64_t> open_bits_;
  void compute_open_bits();
  std::atomic<bool> broke_{false};  ///< some bond broke in this step's force pass
  bool contacts_on_ = false;        ///< fused: the contact pass runs everywhere in this step
  /// fused: the sweep's start, and its tasks' time in pressure, force and
  /// contacts (ns, summed over the threads)
  std::chrono::steady_clock::time_point sweep_t0_;
  std::atomic<std::int64_t> sweep_ns_[3] = {};
  contact_geometry<Real> contact_geom() const;
  bool any_open_ = false;         ///< some particle has an open slot
  bool ccounts_written_ = false;  ///< the contact pass has run since ccounts_ was zeroed
  std::int64_t contact_slots_ = 0;  ///< contact slots in use after the last step (both ends)
  // contacts
  avector<std::int32_t> cj_, ccount_, ccounts_;
  avector<Real> cr0x_, cr0y_, cinv_r0_, cw_;
  contact_candidates cand_;
  avector<Real> ux_build_, uy_build_;
  bool have_build_ = false;
  std::unique_ptr<step_table<failure_solver>> table_;
  std::unique_ptr<stage_plan> plan_;  ///< made from table_ by ex_ (destroyed first)
};

}  // namespace mpsquake
