// kernels/verification/verification_cantilever.cpp: first bending mode of a clamped cantilever.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"
#include "mpsquake/verification.hpp"

namespace mpsquake {

namespace {
// First root of 1 + cos(b) cosh(b) = 0 (clamped-free Euler-Bernoulli beam).
constexpr double beta1 = 1.8751040687119611;

// Euler-Bernoulli first mode w(xi) and its derivative dw/dxi, xi = x / L.
std::array<double, 2> eb_mode(double xi) {
  const double b = beta1;
  const double sig = (std::cosh(b) + std::cos(b)) / (std::sinh(b) + std::sin(b));
  const double z = b * xi;
  const double w = std::cosh(z) - std::cos(z) - sig * (std::sinh(z) - std::sin(z));
  const double dw = b * (std::sinh(z) + std::sin(z) - sig * (std::cosh(z) - std::cos(z)));
  return {w, dw};
}
}  // namespace

template <class Real>
cantilever_measurement measure_cantilever(const material& mat, const cantilever_options& o,
                                          executor& ex) {
  if (o.depth_particles < 2) throw std::invalid_argument("cantilever_options.depth_particles: expected >= 2");
  if (!(o.length_over_depth > 0))
    throw std::invalid_argument("cantilever_options.length_over_depth: expected > 0");
  // every beam particle must see its whole neighbourhood of clamp particles
  if (o.clamp_columns < std::max(1, int(std::ceil(o.re_over_D - 0.5))))
    throw std::invalid_argument("cantilever_options.clamp_columns: expected >= re / D - 1/2");
  const double D = o.D;
  const double H = o.depth_particles * D;
  const long nl = std::lround(o.length_over_depth * o.depth_particles);
  const double L = double(nl) * D;
  lattice_spec s;
  s.D = D;
  s.re_over_D = o.re_over_D;
  s.domain = polygon::rectangle(-o.clamp_columns * D, 0, L, H);
  s.materials = {mat};
  s.surface = o.surface;
  model<Real> m = build_lattice<Real>(s);
  const double A = o.amplitude * H;
  const double wL = eb_mode(1)[0];
  std::vector<std::size_t> tip;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double x = m.x0[i], y = m.y0[i];
    if (x < 0) {
      m.fix(i);
      m.set_displacement(i, 0, 0, 0);
      continue;
    }
    const auto [w, dw] = eb_mode(x / L);
    const double slope = A * dw / (wL * L);
    m.set_displacement(i, -(y - H / 2) * slope, A * w / wL, slope);
    if (x > L - D) tip.push_back(i);
  }
  const dt_estimate est = estimate_stable_dt(m, {}, &ex);
  const double dt = o.dt_factor * est.dt_limit;
  elastic_solver<Real> sol(m, dt, est, ex, {o.kernels, 1024});
  // duration from the plane-strain Euler-Bernoulli estimate, with a margin
  // for the lower Timoshenko / lattice frequency
  const double E = mat.mu * (3 * mat.lambda + 2 * mat.mu) / (mat.lambda + mat.mu);
  const double nu = mat.poisson();
  const double Ep = E / (1 - nu * nu);
  const double w_eb = beta1 * beta1 / (L * L) * std::sqrt(Ep * H * H / (12 * mat.rho));
  const double T_guess = 2 * std::numbers::pi / w_eb;
  const auto nsteps = std::size_t(std::ceil((o.periods + 0.25) * 1.15 * T_guess / dt));
  cantilever_measurement r;
  r.tip.reserve(nsteps + 1);
  auto sample = [&] {
    const auto st = m.state();
    double a = 0;
    for (std::size_t i : tip) a += double(st.uy[i]);
    r.tip.push_back(a / double(tip.size()));
  };
  sample();
  for (std::size_t n = 0; n < nsteps; ++n) {
    sol.step();
    sample();
  }
  r.length = L;
  r.depth = H;
  r.period = period_from_zero_crossings(r.tip, dt, &r.crossings);
  r.omega = 2 * std::numbers::pi / r.period;
  r.dt = dt;
  r.steps = nsteps;
  r.particles = m.particles();
  return r;
}

template cantilever_measurement measure_cantilever<float>(const material&, const cantilever_options&,
                                                          executor&);
template cantilever_measurement measure_cantilever<double>(const material&, const cantilever_options&,
                                                           executor&);

}  // namespace mpsquake
