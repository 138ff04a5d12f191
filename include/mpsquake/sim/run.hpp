// mpsquake/sim/run.hpp: running a scene (the core of `mpsquake run`).
//
// run_scene builds the lattice of a scene, its damping and base boundary,
// estimates the stable step, and steps to scene.duration, sampling the
// receivers every scene.sample_dt and the particle fields every
// scene.snapshot_dt. The time step is dt = sample_dt / k with the smallest
// integer k that keeps dt <= dt_factor x dt_limit, so every sample falls on
// a step. Receiver acceleration at t_n is (v^{n+1/2} - v^{n-1/2}) / dt, the
// velocity the mean of the two half steps, the displacement u^n.
#pragma once
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/sim/biaxial.hpp"
#include "mpsquake/sim/output.hpp"
#include "mpsquake/sim/result_folder.hpp"
#include "mpsquake/sim/scene.hpp"
#include "mpsquake/timestep.hpp"

namespace mpsquake {

struct run_options {
  unsigned threads = 0;                  ///< 0: all cores
  isa kernels = best_isa();
  std::filesystem::path out;             ///< result directory; empty: no files
  /// Replace the files of an earlier run in `out` (result_folder::acquire);
  /// without it such a directory is refused.
  bool overwrite = false;
  /// A directory already taken (result_folder::acquire, e.g. by the program
  /// before any work): used instead of `out` when set.
  std::shared_ptr<result_folder> folder;
  bool progress = false;                 ///< progress lines on stderr
  double progress_interval = 2.0;        ///< wall seconds between progress lines
  const std::atomic<bool>* stop = nullptr;  ///< when set (e.g. by a signal), stop after the step
  /// Scenes with failure only, for testing the instability handling: the
  /// time step is multiplied by this after the stable-step check (1: off).
  double unchecked_dt_scale = 1.0;
  /// Refuse a scene that does not fit before building it: memory, steps, and
  /// the size of its results against the free space at `out`
  /// (mpsquake/sim/run_estimate.hpp).
  bool check_limits = true;
};

struct receiver_history {
  std::vector<std::string> names;
  std::vector<point2> at;      ///< positions of the particles used
  std::vector<std::size_t> particle;  ///< their identities (the centre of a receiver with a radius)
  /// How the records were decimated: "none (the value at each sample)" or the
  /// low-pass filter (output.receiver_filter; sim/receiver_filter.hpp).
  std::string filter;
  std::vector<double> t;       ///< sample times
  /// [sample][receiver][x, y]: acceleration (m/s2), velocity (m/s), displacement (m)
  std::vector<double> acc, vel, disp;
  double ax(std::size_t s, std::size_t r) const { return acc[(s * names.size() + r) * 2]; }
  double ay(std::size_t s, std::size_t r) const { return acc[(s * names.size() + r) * 2 + 1]; }
};

struct run_result {
  receiver_history receivers;
  run_stats stats;
  dt_estimate limit;
  double dt = 0;
  std::size_t particles = 0;
  std::size_t boundary_particles = 0;
  bool damped = false;
  std::string kernels;
  double setup_seconds = 0;    ///< lattice, step estimate, before the first step
  double lattice_seconds = 0;  ///< of setup_seconds: building the particles and bonds
  double dt_seconds = 0;       ///< of setup_seconds: the stable-step estimate
  // scenes with failure, gravity or a container (the failure stepper of sim/simulation.cpp)
  bool failure = false;        ///< ran the failure step
  double static_time = 0;      ///< simulated time of the static stage under gravity (s)
  std::int64_t static_broken = 0;  ///< bonds broken during the static stage
  collapse_report collapse;    ///< per-stage report (stages of the table motion)
  std::int64_t broken = 0;     ///< bonds broken at the end
  std::int64_t contacts = 0;   ///< contacts at the end
  std::int64_t contacts_formed = 0;
  std::string unstable;        ///< the instability message if the run stopped unstable
  /// Reference midpoints (x0, y0) of the bonds broken by the end of the
  /// collapse stage (all bonds broken at the end if there was no collapse).
  std::vector<point2> broken_midpoints;
  /// A biaxial scene ([biaxial]): the peak deviator, its strain, sigma3, the
  /// initial modulus (enabled = false otherwise).
  biaxial_result biaxial;
};

/// The particles of a scene with failure, gravity or a container, as
/// run_scene builds them: the scene's lattice sites (general layout) and,
/// with a container, two rows of rigid table particles below the domain's
/// bottom edge reaching two columns past the walls (the bottom material's
/// elastic constants, bonds that never slip or break, fixed); a fixed base
/// without a container; Rayleigh damping set.
template <class Real>
struct scene_body {
  model<Real> m;
  std::size_t table_particles = 0;    ///< identities >= body_particles
  std::size_t body_particles = 0;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;  ///< the domain's bounding box
};
template <class Real>
scene_body<Real> build_scene_body(const scene& sc);

/// Runs the scene. Throws std::invalid_argument / std::runtime_error with a
/// clear message on a bad scene or an output failure.
run_result run_scene(const scene& sc, const run_options& opt = {});

/// The identities of the particles of the bottom row (the base boundary).
template <class Real>
std::vector<std::int32_t> base_row(const model<Real>& m);

/// The identity of the surface particle nearest (x, y): a particle with
/// fewer bonds than an interior one; throws if none lies within 2 re.
template <class Real>
std::int32_t nearest_surface_particle(const model<Real>& m, double x, double y);

}  // namespace mpsquake
