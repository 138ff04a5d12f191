// sim/simulation_impl.hpp: the part of a simulation that does not depend on
// the precision (sim/simulation.cpp has the typed part and the run loop,
// sim/simulation_state.cpp the saved states). Internal to the simulation layer.
#pragma once
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "mpsquake/sim/simulation.hpp"
#include "run_internal.hpp"
#include "state_archive.hpp"

namespace mpsquake {

struct simulation::impl {
  scene sc;
  simulation_options opt;
  std::unique_ptr<tbb_executor> own_ex;
  executor* ex = nullptr;
  std::atomic<bool> stop{false};
  run_result res;
  std::unique_ptr<result_writer> out;
  std::size_t n = 0;            ///< the loop's next step index
  std::size_t total = 0;        ///< steps of the run
  std::size_t per_sample = 1;
  std::size_t snap_every = 0;
  bool started = false;         ///< the static stage has run (or was stopped)
  bool static_done = false;     ///< the static stage ran to its end (or there is none)
  bool attachable = true;       ///< attach_output allowed: not stepped since built or restored
  bool over = false;
  bool interrupted = false;
  bool finished = false;
  std::chrono::steady_clock::time_point t0, last;
  double stepping_wall = 0;     ///< wall seconds inside step(), the static stage's not counted
  bool tty = false;

  impl(const scene& s, const simulation_options& o) : sc(s), opt(o), tty(isatty(2) != 0) {}
  virtual ~impl() = default;
  virtual bool step(std::size_t count) = 0;
  virtual void attach_output(std::shared_ptr<result_folder> dir) = 0;
  virtual particle_state_view particles() const = 0;
  virtual void add_force_impulse(std::span<const double> fx, std::span<const double> fy) = 0;
  virtual double solver_time() const = 0;
  virtual std::size_t solver_steps() const = 0;
  /// Saved states: the loop's and the stepper's state, written or read
  /// (sim/simulation_state.cpp; the precision-dependent part in io_typed).
  void io_state(detail::state_archive& a);
  virtual void io_typed(detail::state_archive& a) = 0;
  virtual void io_wall(detail::state_archive& a) = 0;  ///< the typed part's wall-clock figures

  bool stop_requested() const {
    return stop.load(std::memory_order_relaxed) ||
           (opt.stop && opt.stop->load(std::memory_order_relaxed));
  }
  void finish() {
    if (finished) return;
    finished = true;
    res.stats.steps = solver_steps();
    res.stats.simulated_time = solver_time();
    res.stats.wall_seconds = stepping_wall;
    res.stats.particle_steps_per_second =
        stepping_wall > 0 ? double(solver_steps()) * double(res.particles) / stepping_wall : 0;
    res.stats.completed = !interrupted && over;
    if (opt.progress) {
      if (res.failure)
        std::fprintf(stderr,
                     "%s  %s after %zu steps (t = %.4g s) in %.2f s: %.3g particle-steps/s; %lld "
                     "bonds broken, %lld contacts formed%s\n",
                     tty ? "\n" : "", res.stats.completed ? "done" : "stopped", solver_steps(),
                     solver_time(), stepping_wall, res.stats.particle_steps_per_second,
                     (long long)res.broken, (long long)res.contacts_formed,
                     res.collapse.collapse_stage
                         ? (", collapse in stage " + std::to_string(res.collapse.collapse_stage)).c_str()
                         : (res.collapse.stage.empty() ? "" : ", no collapse"));
      else
        std::fprintf(stderr, "%s  %s after %zu steps (t = %.4g s) in %.2f s: %.3g particle-steps/s\n",
                     tty ? "\n" : "", res.stats.completed ? "done" : "interrupted", solver_steps(),
                     solver_time(), stepping_wall, res.stats.particle_steps_per_second);
    }
    if (out) out->finish(res.stats);
  }
};

}  // namespace mpsquake
