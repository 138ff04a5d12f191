// sim/biaxial.cpp: the Mohr-Coulomb envelope of biaxial tests
// (mpsquake/sim/biaxial.hpp).
#include "mpsquake/sim/biaxial.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mpsquake {

mohr_coulomb_fit fit_mohr_coulomb(std::span<const double> sigma3, std::span<const double> q_peak) {
  if (sigma3.size() != q_peak.size())
    throw std::invalid_argument("fit_mohr_coulomb: expected as many q_peak as sigma3, got " +
                                std::to_string(q_peak.size()) + " and " +
                                std::to_string(sigma3.size()));
  const std::size_t n = sigma3.size();
  if (n < 2)
    throw std::invalid_argument("fit_mohr_coulomb: expected at least two tests, got " +
                                std::to_string(n));
  // t = a + b s, least squares (centred sums)
  double ms = 0, mt = 0;
  for (std::size_t k = 0; k < n; ++k) {
    ms += sigma3[k] + q_peak[k] / 2;
    mt += q_peak[k] / 2;
  }
  ms /= double(n);
  mt /= double(n);
  double sss = 0, sst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double ds = sigma3[k] + q_peak[k] / 2 - ms, dt = q_peak[k] / 2 - mt;
    sss += ds * ds;
    sst += ds * dt;
  }
  if (!(sss > 0))
    throw std::invalid_argument("fit_mohr_coulomb: expected tests at two or more distinct sigma3");
  mohr_coulomb_fit f;
  f.b = sst / sss;
  f.a = mt - f.b * ms;
  if (!(f.b >= 0 && f.b < 1))
    throw std::invalid_argument("fit_mohr_coulomb: the envelope's slope sin(phi) = " +
                                std::to_string(f.b) + " is outside [0, 1): no friction angle");
  const double phi = std::asin(f.b);
  f.friction_deg = phi * 180 / std::numbers::pi;
  f.cohesion = f.a / std::cos(phi);
  double r2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = q_peak[k] / 2 - (f.a + f.b * (sigma3[k] + q_peak[k] / 2));
    r2 += r * r;
  }
  f.residual = std::sqrt(r2 / double(n));
  return f;
}

double mohr_coulomb_q_peak(double cohesion, double friction_deg, double sigma3) {
  const double phi = friction_deg * std::numbers::pi / 180;
  return 2 * (cohesion * std::cos(phi) + sigma3 * std::sin(phi)) / (1 - std::sin(phi));
}

}  // namespace mpsquake
