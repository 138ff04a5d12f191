// kernels/verification/verification.cpp: standing-wave measurement of the lattice wave speeds.
#include "mpsquake/verification.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

namespace mpsquake {

namespace {
// Period from the zero crossings of a sampled signal (linear interpolation).
double period_from_crossings(const std::vector<double>& a, double dt) {
  std::vector<double> tc;
  for (std::size_t k = 1; k < a.size(); ++k)
    if ((a[k - 1] > 0) != (a[k] > 0) && a[k - 1] != a[k])
      tc.push_back((double(k - 1) + a[k - 1] / (a[k - 1] - a[k])) * dt);
  if (tc.size() < 3) throw std::runtime_error("wave measurement: fewer than 3 zero crossings");
  return 2 * (tc.back() - tc.front()) / double(tc.size() - 1);
}
}  // namespace

template <class Real>
wave_measurement measure_plane_wave(const material& mat, wave_kind kind, int ppw,
                                    const wave_options& o, executor& ex) {
  if (ppw < 2) throw std::invalid_argument("particles per wavelength: expected >= 2");
  const double D = o.D;
  const double re = o.re_over_D * D;
  const int ny = int(std::ceil(3 * o.re_over_D)) + 1;
  // a box one wavelength long; in x at least 3 re so the period is resolvable
  const int reps = int(std::ceil(3 * o.re_over_D / ppw));
  const int nx = ppw * std::max(reps, 1);
  lattice_spec s;
  s.D = D;
  s.re_over_D = o.re_over_D;
  s.domain = polygon::rectangle(0, 0, nx * D, ny * D);
  s.materials = {mat};
  s.period_x = nx * D;
  s.period_y = ny * D;
  (void)re;
  model<Real> m = build_lattice<Real>(s);
  const double k = 2 * std::numbers::pi / (ppw * D);
  const double A = o.amplitude * D;
  std::vector<double> shape(m.n);
  double norm = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    shape[i] = std::sin(k * m.x0[i]);
    norm += shape[i] * shape[i];
    if (kind == wave_kind::p)
      m.set_displacement(i, A * shape[i], 0, 0);
    else  // with the continuum rotation 1/2 curl u, so the optical mode stays quiet
      m.set_displacement(i, 0, A * shape[i], 0.5 * A * k * std::cos(k * m.x0[i]));
  }
  const dt_estimate est = estimate_stable_dt(m, {}, &ex);
  const double dt = o.dt_factor * est.dt_limit;
  elastic_solver<Real> sol(m, dt, est, ex, {o.kernels, 1024});
  const double c_th = kind == wave_kind::p ? mat.vp() : mat.vs();
  const double T = ppw * D / c_th;
  const auto nsteps = std::size_t(std::ceil((o.periods + 0.25) * T / dt));
  std::vector<double> amp;
  amp.reserve(nsteps + 1);
  auto sample = [&] {
    const auto st = m.state();
    const Real* u = kind == wave_kind::p ? st.ux : st.uy;
    double a = 0;
    for (std::size_t i = 0; i < m.n; ++i) a += double(u[i]) * shape[i];
    amp.push_back(a / norm);
  };
  sample();
  for (std::size_t n = 0; n < nsteps; ++n) {
    sol.step();
    sample();
  }
  wave_measurement r;
  r.particles_per_wavelength = ppw;
  r.speed = 2 * std::numbers::pi / period_from_crossings(amp, dt) / k;
  r.theory = c_th;
  r.rel_error = r.speed / c_th - 1;
  r.dt = dt;
  r.steps = nsteps;
  r.particles = m.n;
  return r;
}

template wave_measurement measure_plane_wave<float>(const material&, wave_kind, int,
                                                    const wave_options&, executor&);
template wave_measurement measure_plane_wave<double>(const material&, wave_kind, int,
                                                     const wave_options&, executor&);

}  // namespace mpsquake
