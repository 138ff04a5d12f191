// mpsquake/verification.hpp: small scenes with exact answers, shared by the
// tests, the benchmarks and the `mpsquake waves` job.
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
