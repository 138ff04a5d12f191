// Shared by the cantilever tests: the measured first bending frequency and
// its Timoshenko reference.
//
// Reference: Timoshenko beam (exact::timoshenko_cantilever_omega), unit width,
// A = H, I = H^3 / 12, L from the clamp face x = 0 to the free end x = L.
// Plane strain: E' = E / (1 - nu^2) in bending, G = mu; shear coefficient
// Cowper's kappa = 10 (1 + nu) / (12 + 11 nu) with the material's nu
// (exact::shear_coefficient_rectangle). kappa = 5/6 and Euler-Bernoulli are
// printed for comparison (they move the reference by ~0.02 % and ~0.8 %
// at L = 10 H).
#pragma once
#include <chrono>
#include <cmath>
#include <cstdio>

#include "exact.hpp"
#include "mpsquake/verification.hpp"

namespace vt {

struct cantilever_result {
  double error = 0;  ///< omega / omega_timoshenko - 1
  double seconds = 0;
};

inline cantilever_result cantilever(double nu, int H, double re,
                                    mpsquake::surface_correction sc = mpsquake::surface_correction::none) {
  using namespace mpsquake;
  tbb_executor ex(2);
  const material mat = material::from_engineering("ground", 20, 720, nu);
  cantilever_options o;
  o.D = 1;
  o.re_over_D = re;
  o.depth_particles = H;
  o.length_over_depth = 10;
  o.surface = sc;
  const auto t0 = std::chrono::steady_clock::now();
  const cantilever_measurement r = measure_cantilever<double>(mat, o, ex);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double E = mat.mu * (3 * mat.lambda + 2 * mat.mu) / (mat.lambda + mat.mu);
  const double Ep = E / (1 - nu * nu);
  const double kappa = exact::shear_coefficient_rectangle(nu);
  const double wt = exact::timoshenko_cantilever_omega(1, r.length, r.depth, Ep, mat.mu, mat.rho, kappa);
  const double w56 = exact::timoshenko_cantilever_omega(1, r.length, r.depth, Ep, mat.mu, mat.rho, 5.0 / 6);
  const double web = exact::euler_bernoulli_cantilever_omega(1, r.length, r.depth, Ep, mat.rho);
  std::printf("cantilever re %.1f D nu %.2f H %2d D L %3.0f D surface %s: omega %.6f rad/s, Timoshenko (Cowper "
              "kappa %.4f) %.6f, error %+.3f %% (kappa 5/6: %+.3f %%, Euler-Bernoulli: %+.3f %%), "
              "%zu crossings, %zu steps, %zu particles, %.1f s\n",
              re, nu, H, r.length / o.D, to_string(sc), r.omega, kappa, wt, 100 * (r.omega / wt - 1),
              100 * (r.omega / w56 - 1), 100 * (r.omega / web - 1), r.crossings, r.steps, r.particles,
              secs);
  return {r.omega / wt - 1, secs};
}

}  // namespace vt
