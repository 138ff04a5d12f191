// mpsquake/solver.hpp: the elastic stepper (kernel library: the step graph
// over the elastic kernels, for the simulation layer and for host solvers).
//
// One step is a table of stages (stages(), mpsquake/step_table.hpp,
// docs/step-graph.md):
//
//   bond                    reads u^n, theta^n; writes p and the elastic pair
//                           force and torque into f (m.fx, fy, tq)
//   boundary: save          v^{n-1/2} of the boundary particles (if any)
//   pressure force + integrate
//                           completes f^n in place, writes v^{n+1/2},
//                           u^{n+1}, theta^{n+1} (buffer cur^1); the damped
//                           kernel when the model is damped (m.damped())
//   boundary: dashpots      the dashpots and 2E input (boundary particles)
//   swap                    cur ^= 1, t += dt
//
// A scene without damping or boundaries runs exactly the elastic kernels.
// The chunked stages are parallel loops over particle blocks of `grain`
// particles. The executor makes the plan (executor::plan): with a
// tbb_executor a oneTBB flow graph whose edges follow from the arrays each
// stage reads and writes; with any other executor (a host solver's) the
// stages run in order, each through executor::parallel_for. Both give
// bitwise the same state.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mpsquake/executor.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/motion.hpp"
#include "mpsquake/step_table.hpp"
#include "mpsquake/timestep.hpp"

namespace mpsquake {

namespace detail {
class state_archive;
}

struct solver_options {
  isa kernels = best_isa();
  std::size_t grain = 1024;  ///< particles per task (a multiple of max_lanes)
};

/// Dashpots with 2E input (Eqs. 21-24) on a set of particles, e.g. the base
/// row: acceleration rate (2 e'(t) - v) per direction, rate = V / D with V
/// the wave speed of the medium below (Vs tangential, Vp normal).
struct viscous_boundary {
  std::vector<std::int32_t> ids;  ///< particle identities (model::id)
  double rate_x = 0;              ///< V_x / D (1/s)
  double rate_y = 0;              ///< V_y / D (1/s)
  /// Density of the medium below (kg/m3). The dashpot force per unit
  /// thickness is D rho V (method spec, "Viscous boundary") with rho and V
  /// the medium's: as an acceleration of particle i, (rho / rho_i) V / D. A
  /// particle of another density than the medium's gets its rate scaled by
  /// rho / rho_i; 0 takes each particle's own density (the rate as given).
  double medium_rho = 0;
  std::shared_ptr<const motion> input_x;  ///< incident motion (null: none)
  std::shared_ptr<const motion> input_y;
  /// Optional constant force per particle (N/m), in the order of ids: the
  /// static reaction held when a fixed base is replaced by this one.
  std::vector<double> fx, fy;
};

/// The arrays of the elastic step, as the stage table names them
/// (elastic_solver::array_names()).
enum class elastic_array : unsigned {
  neighbours,  ///< the neighbour table and its lattice constants
  state,       ///< u^n, theta^n (and sin/cos(theta/4)): buffer cur
  material,    ///< mu, lambda, 1/m, 1/I
  p,           ///< pressure
  f,           ///< force and torque (fx, fy, tq)
  v,           ///< velocities (vx, vy, omega)
  damping,     ///< alpha, beta per particle (damped models)
  g_prev,      ///< the previous restoring force (damped models)
  boundary,    ///< boundary particles, rates, static forces
  boundary_v,  ///< v^{n-1/2} of the boundary particles
  next_state,  ///< u^{n+1}, theta^{n+1}: buffer cur^1
  clock,       ///< the buffer index cur, t and the step count
};

template <class Real>
class elastic_solver {
 public:
  /// The step, stage by stage (docs/step-graph.md), and the names of the
  /// arrays its stages read and write (indexed by elastic_array).
  static std::span<const stage<elastic_solver>> stages();
  static std::span<const char* const> array_names();

  /// Checks dt against `limit` (see estimate_stable_dt) and refuses a step
  /// above it with std::invalid_argument. A damped model (m.damped()) starts
  /// its stiffness-proportional term from the restoring force of the current
  /// state.
  elastic_solver(model<Real>& m, double dt, const dt_estimate& limit, executor& ex,
                 solver_options opt = {}, std::vector<viscous_boundary> boundaries = {});
  ~elastic_solver();
  elastic_solver(const elastic_solver&) = delete;
  elastic_solver& operator=(const elastic_solver&) = delete;

  void step(std::size_t count = 1);
  double time() const noexcept { return time_; }
  std::size_t steps() const noexcept { return steps_; }
  double dt() const noexcept { return dt_; }
  model<Real>& body() noexcept { return m_; }
  /// Saved states (simulation::save, restore): writes or reads every array
  /// and counter a step reads or changes, into or from a solver built for
  /// the same scene (sim/simulation_state.cpp).
  void io_state(detail::state_archive& a);

 private:
  void init_prev();  // g*_prev from u^0 (damped models)
  // the stages' bodies
  void bond_chunk(std::size_t b, std::size_t e);
  void save_boundaries();
  void integrate_chunk(std::size_t b, std::size_t e);
  void apply_boundaries();
  void swap();
  struct boundary_data {
    avector<std::int32_t> index;
    avector<Real> rate_x, rate_y, fx, fy, vx_old, vy_old;
    std::shared_ptr<const motion> input_x, input_y;
    boundary_view<Real> view();
  };
  std::vector<boundary_data> boundaries_;
  model<Real>& m_;
  executor& ex_;
  solver_options opt_;
  double dt_;
  double time_ = 0;
  std::size_t steps_ = 0;
  std::unique_ptr<step_table<elastic_solver>> table_;
  std::unique_ptr<stage_plan> plan_;  ///< made from table_ by ex_ (destroyed first)
};

}  // namespace mpsquake
