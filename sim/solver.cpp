// sim/solver.cpp: the elastic step graph.
#include "mpsquake/solver.hpp"

#include <stdexcept>
#include <tbb/flow_graph.h>

namespace mpsquake {

template <class Real>
struct elastic_solver<Real>::graph {
  tbb::flow::graph g;
  tbb::flow::continue_node<tbb::flow::continue_msg> pressure;
  tbb::flow::continue_node<tbb::flow::continue_msg> force;
  explicit graph(elastic_solver& s)
      : pressure(g, [&s](const tbb::flow::continue_msg&) { s.run_pressure(); }),
        force(g, [&s](const tbb::flow::continue_msg&) { s.run_force(); }) {
    tbb::flow::make_edge(pressure, force);
  }
};

template <class Real>
elastic_solver<Real>::elastic_solver(model<Real>& m, double dt, const dt_estimate& limit,
                                     executor& ex, solver_options opt)
    : m_(m), ex_(ex), opt_(opt), dt_(dt) {
  check_time_step(dt, limit);
  if (opt_.grain == 0 || opt_.grain % max_lanes != 0)
    throw std::invalid_argument("solver_options.grain: expected a positive multiple of " +
                                std::to_string(max_lanes));
  if (!isa_available(opt_.kernels))
    throw std::invalid_argument("solver_options.kernels: instruction set not available");
  if (auto* t = dynamic_cast<tbb_executor*>(&ex_)) t->run([&] { graph_ = std::make_unique<graph>(*this); });
}

template <class Real>
elastic_solver<Real>::~elastic_solver() {
  if (graph_)
    if (auto* t = dynamic_cast<tbb_executor*>(&ex_)) t->run([&] { graph_.reset(); });
}

template <class Real>
void elastic_solver<Real>::run_pressure() {
  const auto nv = m_.neighbours();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  Real* p = m_.p.data();
  const force_view<Real> f = m_.forces();
  const isa k = opt_.kernels;
  ex_.parallel_for(m_.stride, opt_.grain, [&](std::size_t b, std::size_t e) {
    bond_pass<Real>(k, nv, mv, sv, pc, p, f, b, e);
  });
}

template <class Real>
void elastic_solver<Real>::run_force() {
  const auto nv = m_.neighbours();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  const step_params<Real> sp{Real(dt_)};
  // the elastic part of f from the bond pass is completed in place: every
  // block reads and writes only its own entries
  const force_view<Real> f = m_.forces();
  const Real* p = m_.p.data();
  const isa k = opt_.kernels;
  ex_.parallel_for(m_.stride, opt_.grain, [&](std::size_t b, std::size_t e) {
    pressure_force_integrate_pass<Real>(k, nv, mv, sv, pc, p, f, vv, out, sp, f, b, e);
  });
}

template <class Real>
void elastic_solver<Real>::step(std::size_t count) {
  auto* t = graph_ ? dynamic_cast<tbb_executor*>(&ex_) : nullptr;
  for (std::size_t s = 0; s < count; ++s) {
    if (t) {
      t->run([&] {
        graph_->pressure.try_put(tbb::flow::continue_msg());
        graph_->g.wait_for_all();
      });
    } else {
      run_pressure();
      run_force();
    }
    m_.swap_state();
    ++steps_;
    time_ = double(steps_) * dt_;
  }
}

template class elastic_solver<float>;
template class elastic_solver<double>;

}  // namespace mpsquake
