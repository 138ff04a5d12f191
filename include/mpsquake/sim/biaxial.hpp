// mpsquake/sim/biaxial.hpp: the biaxial test's results (a scene with a
// [biaxial] section, docs/scene-files.md) and the Mohr-Coulomb envelope of
// several such tests (micro strength to macro strength, issue 17).
#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace mpsquake {

/// One biaxial test (compression positive, Pa). Filled by a run of a
/// biaxial scene (simulation::result().biaxial).
struct biaxial_result {
  bool enabled = false;
  double sigma3 = 0;          ///< the confining pressure applied (Pa)
  double q_peak = 0;          ///< the largest deviator sigma1 - sigma3 of the axial stage (Pa)
  double strain_at_peak = 0;  ///< the axial strain at q_peak
  /// The initial slope d sigma1 / d eps_a (Pa): least squares over the
  /// samples of the axial stage after the platen's velocity ramp (its
  /// transient) and before the peak with q <= 0.4 q_peak (the elastic part;
  /// 0 when there is no such sample: a ramp too long for the strain at peak).
  double initial_modulus = 0;
  double max_kinetic_over_work = 0;  ///< the largest ratio of kinetic energy to external work, axial stage
  /// The same up to the peak (the post-peak failure is dynamic)
  double max_kinetic_over_work_to_peak = 0;
  std::size_t samples = 0;    ///< rows of biaxial.csv
  /// The state at the end of the confining stage (its last sample): the
  /// axial stress on the top and bottom platens, the mean virial stress of
  /// the inner block (the middle half of the specimen in x and y;
  /// compression positive), the volumetric strain, kinetic energy / work.
  double confined_sigma1 = 0, confined_sigma1_bottom = 0;
  double confined_inner_sxx = 0, confined_inner_syy = 0;
  double confined_volumetric_strain = 0, confined_kinetic_over_work = 0;
};

/// The Mohr-Coulomb envelope of biaxial tests: with s = (sigma1 + sigma3) / 2
/// and t = (sigma1 - sigma3) / 2 = q / 2 at each test's peak, the
/// least-squares line t = a + b s gives sin(phi) = b and c = a / cos(phi)
/// (the envelope tau = c + sigma tan(phi) touches every Mohr circle).
struct mohr_coulomb_fit {
  double cohesion = 0;      ///< c (Pa)
  double friction_deg = 0;  ///< phi (degrees)
  double a = 0, b = 0;      ///< the line t = a + b s
  double residual = 0;      ///< RMS of t - (a + b s) over the tests (Pa)
};

/// Fits the envelope to (sigma3, q_peak) pairs (Pa). Throws
/// std::invalid_argument for fewer than two tests, sizes that differ, fewer
/// than two distinct sigma3, or a slope b outside [0, 1) (no friction angle).
mohr_coulomb_fit fit_mohr_coulomb(std::span<const double> sigma3, std::span<const double> q_peak);

/// The peak deviator of the Mohr-Coulomb material (c, phi) at confining
/// pressure sigma3: q = 2 (c cos(phi) + sigma3 sin(phi)) / (1 - sin(phi)).
double mohr_coulomb_q_peak(double cohesion, double friction_deg, double sigma3);

}  // namespace mpsquake
