// mpsquake/verification.hpp: small scenes with exact answers (kernel library:
// they use only the kernels and steppers), shared by the tests, the
// benchmarks, the `mpsquake waves` job and any host checking its embedding.
#pragma once
#include <string>
#include <vector>

#include "mpsquake/executor.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"

namespace mpsquake {

enum class wave_kind { p, s };

struct wave_measurement {
  double particles_per_wavelength = 0;
  double speed = 0;        ///< measured phase speed (m/s)
  double theory = 0;       ///< sqrt((lambda + 2 mu)/rho) or sqrt(mu/rho)
  double rel_error = 0;    ///< speed / theory - 1
  double dt = 0;
  std::size_t steps = 0;
  std::size_t particles = 0;
};

struct wave_options {
  double D = 1;
  double re_over_D = 2.1;
  double dt_factor = 0.5;  ///< dt = factor * estimated limit
  int periods = 4;         ///< standing-wave periods measured
  double amplitude = 1e-6; ///< displacement amplitude / D (linear regime)
  isa kernels = best_isa();
};

/// A standing plane wave (one wavelength, periodic box) of the given kind,
/// run with the elastic solver; the phase speed is 2 pi / T / k from the
/// zero crossings of the modal amplitude.
template <class Real>
wave_measurement measure_plane_wave(const material& mat, wave_kind kind, int ppw,
                                    const wave_options& opt, executor& ex);

}  // namespace mpsquake

// ---------------------------------------------------------------------------
// Appended: lattice dispersion, Rayleigh surface wave, cantilever beam
// (kernels/verification/verification_lattice.cpp, kernels/verification/verification_rayleigh.cpp,
// kernels/verification/verification_cantilever.cpp).
// ---------------------------------------------------------------------------
#include <array>
#include <cstddef>
#include <functional>

namespace mpsquake {

/// Period of a sampled oscillation from its zero crossings (linear
/// interpolation between samples dt apart): 2 (t_last - t_first) /
/// (crossings - 1). Throws std::runtime_error with fewer than 3 crossings.
/// `crossings`, if given, receives the number of crossings used.
double period_from_zero_crossings(const std::vector<double>& signal, double dt,
                                  std::size_t* crossings = nullptr);

/// Phase speed of the plane-wave mode that measure_plane_wave excites, for the
/// linearised discrete lattice (same box, same kernels): the mode's
/// eigenfrequency omega_h from the kernels' restoring force on the Fourier
/// mode (P: u_x sin kx; S: the acoustic root of the coupled (u_y sin kx,
/// theta cos kx) pair), then, if dt > 0, the leapfrog frequency
/// (2/dt) asin(omega_h dt / 2). Speed = omega / k. An independent check that
/// the measured period is the intended mode's.
template <class Real>
double lattice_plane_wave_speed(const material& mat, wave_kind kind, int ppw,
                                const wave_options& opt, double dt = 0);

/// Initial field (u_x, u_y, theta) of a mode at the reference point (x, depth),
/// depth = distance below the free surface (>= 0).
using mode_field = std::function<std::array<double, 3>(double x, double depth)>;

struct rayleigh_options {
  double D = 1;
  double re_over_D = 2.1;
  double dt_factor = 0.5;           ///< dt = factor * estimated limit
  int periods = 3;                  ///< standing-wave periods run (about)
  int wavelengths = 1;              ///< block width in wavelengths (periodic in x)
  double depth_wavelengths = 3;     ///< block depth / wavelength
  int fixed_rows = 0;               ///< bottom rows fixed (0: ceil(re / D))
  double amplitude = 1e-6;          ///< scale of the mode field, in units of D
  surface_correction surface = surface_correction::none;  ///< lattice_spec::surface
  isa kernels = best_isa();
};

struct rayleigh_measurement {
  double particles_per_wavelength = 0;
  double speed = 0;          ///< lambda / T, T from the surface modal amplitude
  double speed_full = 0;     ///< the same from the projection on the whole mode field
  double period = 0;
  double dt = 0;
  double depth = 0;          ///< block depth (m), free surface at y = depth
  std::size_t crossings = 0;
  std::size_t steps = 0;
  std::size_t particles = 0;
  std::vector<double> surface_amplitude;  ///< modal amplitude at every step (mode units)
};

/// A standing Rayleigh wave in a half-space block: lattice in
/// [0, wavelengths * ppw * D] x [0, depth], periodic in x, the bottom
/// `fixed_rows` rows fixed, free top surface at y = depth (no special
/// treatment of the surface particles). Initial displacement `mode` (scaled by
/// amplitude * D; it should be the Rayleigh standing mode with u_y ~ cos kx,
/// k = 2 pi / (ppw D)), zero velocity. The period comes from the zero
/// crossings of the modal amplitude projected on the surface pattern (the
/// mode field at the top-row particles).
template <class Real>
rayleigh_measurement measure_rayleigh_wave(const material& mat, int ppw, const mode_field& mode,
                                           const rayleigh_options& opt, executor& ex);

struct cantilever_options {
  double D = 1;
  double re_over_D = 2.1;
  int depth_particles = 10;        ///< H / D
  double length_over_depth = 10;   ///< L / H (L from the clamp face x = 0 to the free end)
  int clamp_columns = 3;           ///< fixed columns in x in [-clamp_columns D, 0)
  double dt_factor = 0.9;
  int periods = 3;                 ///< periods run (about)
  double amplitude = 1e-6;         ///< initial tip deflection / H
  surface_correction surface = surface_correction::none;  ///< lattice_spec::surface
  isa kernels = best_isa();
};

struct cantilever_measurement {
  double length = 0;       ///< L (m)
  double depth = 0;        ///< H (m)
  double omega = 0;        ///< first bending angular frequency (rad/s) measured at the tip
  double period = 0;
  double dt = 0;
  std::size_t crossings = 0;
  std::size_t steps = 0;
  std::size_t particles = 0;  ///< including the fixed clamp particles
  std::vector<double> tip;    ///< mean u_y of the end column at every step
};

/// A cantilever of depth H = depth_particles D and length L: lattice centres
/// in x in [-clamp_columns D, L) (centres D/2 + i D), y in [0, H); the
/// columns x < 0 fixed (the clamp, bonded to the beam), the face x = L free.
/// Initial displacement the Euler-Bernoulli first mode (w(x) with
/// beta L = 1.8751..., u_x = -(y - H/2) w', theta = w'), zero velocity; the
/// frequency from the zero crossings of the tip deflection.
template <class Real>
cantilever_measurement measure_cantilever(const material& mat, const cantilever_options& opt,
                                          executor& ex);

}  // namespace mpsquake
