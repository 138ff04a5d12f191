// mpsquake/sim/run_estimate.hpp: what a run will cost, known before anything
// is built: particles, steps, peak memory, the size of its result files.
//
// estimate_run works from the scene alone (the domain's area over D^2, the
// closed-form stable step), so that a scene that cannot fit the machine is
// refused in milliseconds, with the estimate and the key that drives it,
// instead of ending in std::bad_alloc or a full disk after minutes. Given the
// step the solver chose (dt > 0) it is exact in the steps and the output.
// The memory figure is the measured peak per particle (3.3 kB at 67 k to
// 270 k particles on the wave slope and the centrifuge case, most of it the
// Lanczos basis of the stable-step estimate) with a margin; see
// bench/results/epyc-2c-avx512/2026-12-22-run-estimate/.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "mpsquake/sim/scene.hpp"

namespace mpsquake {

struct run_estimate {
  double particles = 0;     ///< body, table and walls
  double dt = 0;            ///< s: the step used for `steps` (closed form, or the solver's)
  bool dt_exact = false;    ///< dt is the solver's (else an upper-bound guess of the steps)
  double steps = 0;         ///< time steps of the dynamic stage
  double particle_steps = 0;
  double samples = 0;       ///< receiver samples
  double snapshots = 0;     ///< snapshots of the particle fields
  double memory_bytes = 0;  ///< peak resident memory
  double output_bytes = 0;  ///< result.h5 + receivers.csv
  /// One line: "estimate: 67540 particles, 2.8e4 steps (1.9e9 particle-steps),
  /// memory 0.24 GB, output 0.8 GB (snapshots 41 x 67540 particles)".
  std::string describe() const;
};

/// The estimate from the scene alone (dt = 0) or for the solver's step dt.
run_estimate estimate_run(const scene& sc, double dt = 0);

/// Limits a run must fit (0: the machine's: physical memory, the free space
/// where the results go).
struct run_limits {
  double memory_bytes = 0;
  double output_bytes = 0;
  /// Above these a run cannot end: 1e14 particle-steps is two months at the
  /// 2e7 particle-steps/s of this 2-core machine, 1e11 steps a day of the
  /// smallest scene's 1e6 steps/s.
  double particle_steps = 1e14;
  double steps = 1e11;
};

/// The machine's limits: 90 % of the physical memory, the free space of the
/// file system holding `out` (or its nearest existing parent; unlimited when
/// `out` is empty).
run_limits machine_limits(const std::filesystem::path& out);

/// Throws scene_error when the run does not fit: the message gives the
/// estimate, the limit and the scene key that drives it (lattice.D,
/// run.duration_s, output.sample_dt_s, output.snapshot_dt_s). The time
/// limits use the step guess; a real run only ever takes fewer steps.
void check_fits(const run_estimate& e, const scene& sc, const run_limits& lim);

}  // namespace mpsquake
