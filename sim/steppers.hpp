// sim/steppers.hpp: the two stepper adapters of the run loop
// (sim/simulation.cpp): how a scene becomes a kernel-library stepper. The
// elastic one builds the lattice, the base boundary and an elastic_solver;
// the one with failure builds the scene body (materials, table, container)
// and a failure_solver with its walls, frame motion and gravity. Each gives
// the loop the same few calls: build, step, counts, stress, broken_pairs.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdint>
#include <memory>
#include <sstream>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/failure_solver.hpp"
#include "mpsquake/solver.hpp"
#include "biaxial_driver.hpp"
#include "run_internal.hpp"
#include "simulation_impl.hpp"

namespace mpsquake::detail {

using clock_type = std::chrono::steady_clock;
inline double since(clock_type::time_point a) {
  return std::chrono::duration<double>(clock_type::now() - a).count();
}

/// Per-step counts of a stepper (zero for the elastic one).
struct stepper_counts {
  std::int64_t broken = 0, slipping = 0, contacts = 0, contacts_formed = 0;
};

// --- the elastic stepper: lattice, base boundary, elastic_solver ----------
template <class Real>
struct elastic_stepper {
  model<Real> m;
  std::unique_ptr<elastic_solver<Real>> sol;
  std::vector<double> sxx, syy, sxy;

  /// Returns the steps per receiver sample.
  int build(const scene& sc, run_result& res, executor& ex, const simulation_options& opt) {
    const auto t_setup = clock_type::now();
    m = build_lattice<Real>(sc.lattice);
    m.set_rayleigh(sc.f1_hz, sc.f2_hz, sc.damping_form);
    res.lattice_seconds = since(t_setup);
    std::vector<viscous_boundary> bounds;
    if (sc.base != base_kind::free) {
      const std::vector<std::int32_t> ids = base_row(m);
      res.boundary_particles = ids.size();
      if (sc.base == base_kind::fixed) {
        for (std::int32_t pid : ids) m.fix(std::size_t(m.index_of_id[std::size_t(pid)]));
      } else {
        if (sc.base_medium < 0 || std::size_t(sc.base_medium) >= m.materials.size())
          throw std::invalid_argument("base: viscous base needs the material of the medium below");
        const material& below = m.materials[std::size_t(sc.base_medium)];
        viscous_boundary vb;
        vb.ids = ids;
        vb.rate_x = below.vs() / m.D;  // tangential
        vb.rate_y = below.vp() / m.D;  // normal
        vb.medium_rho = below.rho;     // the force is D rho V of the medium below
        vb.input_x = sc.input_x;
        vb.input_y = sc.input_y;
        bounds.push_back(std::move(vb));
      }
    }
    const auto t_dt = clock_type::now();
    res.limit = estimate_stable_dt(m, {}, &ex);
    res.dt_seconds = since(t_dt);
    const int per_sample =
        int(std::ceil(sc.sample_dt / (sc.dt_factor * res.limit.dt_limit) - 1e-9));
    res.dt = sc.sample_dt / std::max(per_sample, 1);
    solver_options so;
    so.kernels = opt.kernels;
    sol = std::make_unique<elastic_solver<Real>>(m, res.dt, res.limit, ex, so, std::move(bounds));
    return std::max(per_sample, 1);
  }
  // Every check_interval steps the state must be finite (the stepper with
  // failure checks the same in failure_solver::check_state): a blow-up stops
  // the run with the particle and the time instead of running on in NaN.
  static constexpr std::size_t check_interval = 64;
  void step() {
    sol->step();
    if (sol->steps() % check_interval == 0) check_finite();
  }
  void check_finite() const {
    const auto s = m.state();
    for (std::size_t i = 0; i < m.n; ++i) {
      if (std::isfinite(double(s.ux[i])) && std::isfinite(double(s.uy[i])) &&
          std::isfinite(double(s.th[i])) && std::isfinite(double(m.vx[i])) &&
          std::isfinite(double(m.vy[i])))
        continue;
      std::ostringstream o;
      o << "the state is no longer finite at step " << sol->steps() << " (t = " << sol->time()
        << " s): particle " << m.id[i] << " at (" << m.x0[i] << ", " << m.y0[i]
        << "); the time step " << sol->dt() << " s or the input may be too large (run.dt_factor)";
      throw instability_error(o.str());
    }
  }
  double solver_time() const { return sol->time(); }
  std::size_t solver_steps() const { return sol->steps(); }
  stepper_counts counts() const { return {}; }
  void stress(isa k, std::span<double> sx, std::span<double> sy, std::span<double> sxy_) {
    pressure_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), m.p.data(), 0,
                        m.stride);
    virial_stress(m, sx.data(), sy.data(), sxy_.data());
  }
  std::vector<std::pair<std::int32_t, std::int32_t>> broken_pairs() const { return {}; }
};

// --- the stepper with failure, contacts, walls and gravity ---------------
template <class Real>
struct failure_stepper {
  scene_body<Real> body;
  std::unique_ptr<failure_solver<Real>> sol;
  std::unique_ptr<biaxial_driver<Real>> biaxial;  ///< a biaxial scene's loading and measurements
  std::filesystem::path out_dir;                  ///< the result folder (biaxial.csv), if any

  /// Returns the steps per receiver sample.
  int build(const scene& sc, run_result& res, executor& ex, const simulation_options& opt) {
    const auto t_setup = clock_type::now();
    body = build_scene_body<Real>(sc);
    model<Real>& m = body.m;
    res.lattice_seconds = since(t_setup);
    res.failure = true;
    res.boundary_particles = body.table_particles;
    const auto t_dt = clock_type::now();
    res.limit = estimate_stable_dt(m, {}, &ex);
    res.dt_seconds = since(t_dt);
    const int per_sample =
        std::max(1, int(std::ceil(sc.sample_dt / (sc.dt_factor * res.limit.dt_limit) - 1e-9)));
    // (unchecked_dt_scale: tests of the instability handling only)
    res.dt = sc.sample_dt / per_sample * opt.unchecked_dt_scale;
    dt_estimate checked_limit = res.limit;
    checked_limit.dt_limit *= opt.unchecked_dt_scale;
    failure_solver_options fo;
    fo.kernels = opt.kernels;
    fo.skin_over_D = sc.failure.skin_over_D;
    sol = std::make_unique<failure_solver<Real>>(m, res.dt, checked_limit, ex, fo);
    if (!sc.failure.enabled) sol->disable_failure();
    double wall_phi = 0;
    for (const material& mt : sc.lattice.materials) wall_phi = std::max(wall_phi, mt.friction_deg);
    if (sc.container.enabled) {
      sol->add_wall(body.xmin, 0, 1, 0, wall_phi);
      sol->add_wall(body.xmax, 0, -1, 0, wall_phi);
      sol->set_frame_motion(sc.container.table_x);
    }
    sol->set_gravity(0, -sc.gravity.g);
    if (sc.biaxial.enabled) {
      biaxial = std::make_unique<biaxial_driver<Real>>();
      biaxial->build(sc, body, *sol, std::size_t(per_sample), opt.kernels);
    }
    return per_sample;
  }
  void step() {
    sol->step();
    if (biaxial) biaxial->after_step();
  }
  /// A biaxial test that has ended early (past its peak, biaxial.peak_drop).
  bool done() const { return biaxial && biaxial->done; }
  /// At the end of the run: a biaxial scene's figures into res.biaxial and
  /// biaxial.csv into the result folder.
  void finish(run_result& res, bool progress) {
    if (!biaxial) return;
    res.biaxial = biaxial->result();
    if (!out_dir.empty()) biaxial->write_csv(out_dir / "biaxial.csv");
    if (progress) {
      const biaxial_result& b = res.biaxial;
      std::fprintf(stderr,
                   "biaxial: sigma3 = %.6g kPa  q_peak = %.6g kPa at axial strain %.4g  initial "
                   "modulus %.6g MPa  max kinetic / work (axial stage) %.3g, up to the peak %.3g\n",
                   b.sigma3 / 1e3, b.q_peak / 1e3, b.strain_at_peak, b.initial_modulus / 1e6,
                   b.max_kinetic_over_work, b.max_kinetic_over_work_to_peak);
    }
  }
  double solver_time() const { return sol->time(); }
  std::size_t solver_steps() const { return sol->steps(); }
  stepper_counts counts() const {
    const failure_stats& s = sol->stats();
    return {s.broken, s.slipping, s.contacts, s.contacts_formed};
  }
  void stress(isa k, std::span<double> sx, std::span<double> sy, std::span<double> sxy_) {
    model<Real>& m = body.m;
    failure_pressure_pass<Real>(k, sol->bond_neighbours(), sol->bonds(), m.material_data(), m.state(),
                                m.coeffs(), m.p.data(), 0, m.stride);
    sol->virial_stress(sx.data(), sy.data(), sxy_.data());
  }
  std::vector<std::pair<std::int32_t, std::int32_t>> broken_pairs() const {
    return sol->broken_pairs();
  }
};

}  // namespace mpsquake::detail
