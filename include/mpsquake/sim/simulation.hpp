// mpsquake/sim/simulation.hpp: one simulation of a scene, as an object.
//
// A simulation is built from a scene (a file read by load_scene, or a struct
// filled in code): the lattice, the damping, the base boundary or the
// container, the stable step and the stepper (the elastic one, or the one
// with failure, contacts, walls and gravity when the scene asks for them),
// chosen once. Then the caller steps it, looks at it and stops it:
//
//   mpsquake::simulation s(load_scene("cases/wave-slope.toml"));
//   s.attach_output("out/ws");            // optional: receivers.csv, result.h5, result.xmf
//   while (s.step(1000)) inspect(s.particles(), s.receivers());
//   s.finish();
//
// Time runs on a fixed grid: step k of the run is at t = k dt, with
// dt = sample_dt / m for the smallest whole m that keeps dt within
// dt_factor of the stable limit, so every receiver sample falls on a step.
// A scene with gravity first brings the body to rest under it (the static
// stage, at the first call to step); t = 0 is the end of that stage.
//
// The run loop is the same for every scene: per step, the stage ends due
// (collapse report), the receivers before the step (their velocity at
// t - dt/2 and displacement at t), a snapshot when one is due, the step, and
// the receivers after it (acceleration at t by the central difference of
// the half-step velocities). The last step of the run is taken only when its
// sample is due, for that difference.
//
// No global or static mutable state: several simulations may live in one
// process and step at the same time on different threads (each with its own
// executor), each giving the same bits as when alone.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "mpsquake/executor.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"

namespace mpsquake {

struct simulation_options {
  unsigned threads = 0;      ///< workers of the simulation's own oneTBB executor (0: all cores)
  isa kernels = best_isa();  ///< capped at what the CPU has
  /// A host's executor (not owned; it must outlive the simulation): the
  /// simulation then runs its parallel loops through it and `threads` is
  /// ignored.
  executor* host = nullptr;
  /// When set (e.g. by a signal handler), step() returns after the current
  /// step, also during the static stage.
  const std::atomic<bool>* stop = nullptr;
  bool progress = false;          ///< progress lines on stderr
  double progress_interval = 2.0; ///< wall seconds between progress lines
  /// Scenes with failure only, for testing the instability handling: the
  /// time step is multiplied by this after the stable-step check (1: off).
  double unchecked_dt_scale = 1.0;
  /// Refuse, before building anything, a scene whose estimated memory or
  /// step count does not fit (mpsquake/sim/run_estimate.hpp, machine_limits):
  /// a scene_error with the estimate and the key that drives it.
  bool check_limits = true;
};

/// Read views of the particle state, in storage order (which a scene with
/// failure may change as it re-sorts; `id` gives each particle's identity).
/// Valid until the next step.
struct particle_state_view {
  std::size_t n = 0;  ///< particles
  bool single = false;  ///< true: the float arrays are set, else the double ones
  const std::int32_t* id = nullptr;
  const std::int32_t* material = nullptr;
  const double* x0 = nullptr;
  const double* y0 = nullptr;
  // the state, in the scene's precision
  const double *ux = nullptr, *uy = nullptr, *theta = nullptr, *vx = nullptr, *vy = nullptr;
  const float *ux_f = nullptr, *uy_f = nullptr, *theta_f = nullptr, *vx_f = nullptr, *vy_f = nullptr;
};

class simulation {
 public:
  /// Builds everything (lattice, boundary, stable step, stepper). Throws
  /// std::invalid_argument on a scene it cannot run.
  explicit simulation(const scene& sc, const simulation_options& opt = {});
  ~simulation();
  simulation(simulation&&) noexcept;
  simulation& operator=(simulation&&) noexcept;
  simulation(const simulation&) = delete;
  simulation& operator=(const simulation&) = delete;

  /// Writes the result files into `dir` from now on (docs/result-files.md).
  /// Allowed before the first step, and on a restored simulation before its
  /// first step (the files then hold what comes after the restore).
  /// The directory is taken with result_folder::acquire(dir, false): refused
  /// when another run writes there or holds its files there.
  void attach_output(const std::filesystem::path& dir);
  /// The same into a directory already taken (result_folder::acquire).
  void attach_output(std::shared_ptr<result_folder> folder);

  /// Saves the whole state between steps (before the first step, after the
  /// static stage: any time step() is not running) into `file`: the scene
  /// and every array, counter and report the run goes on from
  /// (docs/result-files.md, "Saved states"). Written to a temporary file
  /// beside `file` and renamed over it, so `file` is never left half
  /// written. Throws std::runtime_error naming the file on an I/O error,
  /// std::logic_error when the static stage was stopped part way, and
  /// std::invalid_argument when a scene's motion is of a class without a
  /// motion_record (one built in code from the caller's own class).
  void save(const std::filesystem::path& file) const;
  /// A simulation from a saved state: stepped on, it gives bitwise what the
  /// saved one would have given had it never stopped. Needs nothing but the
  /// file: the scene is in it. From `opt`, the threads, host executor, stop
  /// flag and progress are used; the kernels and unchecked_dt_scale are
  /// those of the saved run (the bits depend on them; std::runtime_error if
  /// this CPU lacks the kernels). A run saved after it was stopped (stop
  /// flag, request_stop) goes on; one saved finished or unstable stays over.
  /// Output is not reopened: call attach_output for a new directory. Throws
  /// std::runtime_error naming the file and what is wrong for a file that
  /// is not a saved state, truncated or corrupt, or from another version.
  static simulation restore(const std::filesystem::path& file, const simulation_options& opt = {});

  /// Advances up to `count` steps of the run (the static stage first, at
  /// the first call). Returns false once the run is over: finished, stopped
  /// by the stop flag or request_stop(), or unstable (see unstable()).
  bool step(std::size_t count = 1);
  /// Steps until time() >= t (on the step grid) or the run is over; false
  /// when the run is over.
  bool run_until(double t);
  /// Steps to the scene's duration.
  bool run() { return run_until(duration()); }
  /// Ends the run: final statistics into the result files, which are
  /// closed. Called by the destructor if not called before.
  void finish();

  /// Stops the run after the current step (safe from another thread).
  void request_stop() noexcept;

  double time() const noexcept;      ///< s, of the run (0 at the end of the static stage)
  std::size_t steps() const noexcept;  ///< of the run's loop (the static stage's not counted)
  std::size_t total_steps() const noexcept;  ///< of the whole run
  double dt() const noexcept;
  double duration() const noexcept;
  bool over() const noexcept;       ///< finished, stopped or unstable
  bool completed() const noexcept;  ///< ran to the end
  const std::string& unstable() const noexcept;  ///< the instability message, "" if none

  particle_state_view particles() const;
  /// Coupling with a host's forces (the C API's external force, sim/capi):
  /// adds dt f_i / m_i to the velocity v^{n-1/2} of each particle i, in the
  /// storage order of particles() (fx, fy of length particles().n, N per
  /// unit thickness), before the next step: a kick, the same as adding f to
  /// that step's force up to round-off. A clamped or rigid particle (1/m = 0)
  /// does not move. Never called by the run loop itself, so a run that does
  /// not call it is bitwise what it was. std::invalid_argument on a length
  /// mismatch.
  void add_force_impulse(std::span<const double> fx, std::span<const double> fy);
  const receiver_history& receivers() const noexcept;
  const collapse_report& stages() const noexcept;
  /// The run's figures so far (the same as run_scene returns at the end).
  const run_result& result() const noexcept;
  const scene& scene_spec() const noexcept;

  struct impl;

 private:
  std::unique_ptr<impl> p_;
};

}  // namespace mpsquake
