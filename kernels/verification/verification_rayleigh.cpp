// kernels/verification/verification_rayleigh.cpp: standing Rayleigh wave in a half-space block,
// and the zero-crossing period shared by the modal measurements.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"
#include "mpsquake/verification.hpp"

namespace mpsquake {

double period_from_zero_crossings(const std::vector<double>& a, double dt, std::size_t* count) {
  std::vector<double> tc;
  for (std::size_t k = 1; k < a.size(); ++k)
    if ((a[k - 1] > 0) != (a[k] > 0) && a[k - 1] != a[k])
      tc.push_back((double(k - 1) + a[k - 1] / (a[k - 1] - a[k])) * dt);
  if (count) *count = tc.size();
  if (tc.size() < 3) throw std::runtime_error("modal measurement: fewer than 3 zero crossings");
  return 2 * (tc.back() - tc.front()) / double(tc.size() - 1);
}

template <class Real>
rayleigh_measurement measure_rayleigh_wave(const material& mat, int ppw, const mode_field& mode,
                                           const rayleigh_options& o, executor& ex) {
  if (ppw < 2) throw std::invalid_argument("particles per wavelength: expected >= 2");
  if (o.wavelengths < 1) throw std::invalid_argument("rayleigh_options.wavelengths: expected >= 1");
  if (!(o.depth_wavelengths > 0))
    throw std::invalid_argument("rayleigh_options.depth_wavelengths: expected > 0");
  const double D = o.D;
  const double lambda = ppw * D;
  const int nx = ppw * o.wavelengths;
  if (nx < 3 * o.re_over_D)
    throw std::invalid_argument("rayleigh: periodic width below 3 re; use more wavelengths");
  const int ny = int(std::ceil(o.depth_wavelengths * ppw));
  const int fixed_rows = o.fixed_rows > 0 ? o.fixed_rows : int(std::ceil(o.re_over_D));
  const double depth = ny * D;
  lattice_spec s;
  s.D = D;
  s.re_over_D = o.re_over_D;
  s.domain = polygon::rectangle(0, 0, nx * D, depth);
  s.materials = {mat};
  s.surface = o.surface;
  s.period_x = nx * D;
  model<Real> m = build_lattice<Real>(s);
  const double A = o.amplitude * D;
  std::vector<std::array<double, 3>> phi(m.n);
  std::vector<std::size_t> top;
  double norm_top = 0, norm_all = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.y0[i] < fixed_rows * D) {
      m.fix(i);
      m.set_displacement(i, 0, 0, 0);
      phi[i] = {0, 0, 0};
      continue;
    }
    phi[i] = mode(m.x0[i], depth - m.y0[i]);
    m.set_displacement(i, A * phi[i][0], A * phi[i][1], A * phi[i][2]);
    const double f2 = phi[i][0] * phi[i][0] + phi[i][1] * phi[i][1];
    norm_all += f2;
    if (m.y0[i] > depth - D) {
      top.push_back(i);
      norm_top += f2;
    }
  }
  if (!(norm_top > 0)) throw std::invalid_argument("rayleigh: the mode field vanishes on the surface");
  const dt_estimate est = estimate_stable_dt(m, {}, &ex);
  const double dt = o.dt_factor * est.dt_limit;
  elastic_solver<Real> sol(m, dt, est, ex, {o.kernels, 1024});
  // c_R / Vs > 0.87 for every Poisson ratio in [0, 1/2]
  const double T_guess = lambda / (0.87 * mat.vs());
  const auto nsteps = std::size_t(std::ceil((o.periods + 0.25) * T_guess / dt));
  rayleigh_measurement r;
  std::vector<double> full;
  r.surface_amplitude.reserve(nsteps + 1);
  full.reserve(nsteps + 1);
  auto sample = [&] {
    const auto st = m.state();
    double a = 0;
    for (std::size_t i : top) a += double(st.ux[i]) * phi[i][0] + double(st.uy[i]) * phi[i][1];
    double b = 0;
    for (std::size_t i = 0; i < m.n; ++i)
      b += double(st.ux[i]) * phi[i][0] + double(st.uy[i]) * phi[i][1];
    r.surface_amplitude.push_back(a / (norm_top * A));
    full.push_back(b / (norm_all * A));
  };
  sample();
  for (std::size_t n = 0; n < nsteps; ++n) {
    sol.step();
    sample();
  }
  r.particles_per_wavelength = ppw;
  r.period = period_from_zero_crossings(r.surface_amplitude, dt, &r.crossings);
  r.speed = lambda / r.period;
  r.speed_full = lambda / period_from_zero_crossings(full, dt);
  r.dt = dt;
  r.depth = depth;
  r.steps = nsteps;
  r.particles = m.particles();
  return r;
}

template rayleigh_measurement measure_rayleigh_wave<float>(const material&, int, const mode_field&,
                                                           const rayleigh_options&, executor&);
template rayleigh_measurement measure_rayleigh_wave<double>(const material&, int, const mode_field&,
                                                            const rayleigh_options&, executor&);

}  // namespace mpsquake
