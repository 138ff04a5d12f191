// mpsquake/solver.hpp: the elastic time stepper of the simulation layer.
//
// One step is a fixed task graph, built once per solver (docs/step-graph.md):
//
//   [bond]      reads u^n, theta^n (state buffer cur); writes p and the
//       |       elastic pair force and torque into f (m.fx, fy, tq)
//   [pressure force + integrate]  reads u^n, p, f, v^{n-1/2}; completes f^n
//       |       in place, writes v^{n+1/2}, u^{n+1}, theta^{n+1} (buffer cur^1)
//   [swap]      cur ^= 1, t += dt
//
// Each node is a parallel loop over particle blocks of `grain` particles.
// With a tbb_executor the nodes are oneTBB flow-graph continue_nodes; with
// any other executor (a host solver's) the same nodes run in order, each
// through executor::parallel_for. Both give bitwise the same state.
#pragma once
#include <cstddef>
#include <memory>

#include "mpsquake/executor.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/timestep.hpp"

namespace mpsquake {

struct solver_options {
  isa kernels = best_isa();
  std::size_t grain = 1024;  ///< particles per task (a multiple of max_lanes)
  bool store_forces = true;  ///< (always: the restoring force of each step ends in m.fx, fy, tq)
};

template <class Real>
class elastic_solver {
 public:
  /// Checks dt against `limit` (see estimate_stable_dt) and refuses a step
  /// above it with std::invalid_argument.
  elastic_solver(model<Real>& m, double dt, const dt_estimate& limit, executor& ex,
                 solver_options opt = {});
  ~elastic_solver();
  elastic_solver(const elastic_solver&) = delete;
  elastic_solver& operator=(const elastic_solver&) = delete;

  void step(std::size_t count = 1);
  double time() const noexcept { return time_; }
  std::size_t steps() const noexcept { return steps_; }
  double dt() const noexcept { return dt_; }
  model<Real>& body() noexcept { return m_; }

 private:
  void run_pressure();
  void run_force();
  struct graph;
  model<Real>& m_;
  executor& ex_;
  solver_options opt_;
  double dt_;
  double time_ = 0;
  std::size_t steps_ = 0;
  std::unique_ptr<graph> graph_;
};

}  // namespace mpsquake
