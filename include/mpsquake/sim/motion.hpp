// mpsquake/sim/motion.hpp: the input motions of scenes (method spec, "Input
// motions"); the interface `motion` is in mpsquake/motion.hpp.
//
// An input motion is the incident wave of the viscous base (Eqs. 21-24) or
// the horizontal motion of a shaking table (scene.container.table_x): its
// acceleration a(t), its velocity e'(t) = integral of a from 0 to t, and its
// displacement = integral of the velocity from 0 to t. The 2E input drives
// the base with 2 e'(t); a rigid table moves by the displacement. Every
// motion is 0 for t < 0.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "mpsquake/motion.hpp"

namespace mpsquake {

/// The motion of a record (motion::record), bitwise the same. Throws
/// std::invalid_argument on an unknown kind or malformed values.
std::unique_ptr<motion> motion_from_record(const motion_record& r);

/// Ricker wavelet in acceleration: a = A (1 - 2 s^2) exp(-s^2), s = pi fc (t - t0);
/// velocity e' = A (t - t0) exp(-s^2) exactly (not integrated numerically);
/// displacement A (exp(-s0^2) - exp(-s^2)) / (2 (pi fc)^2), s0 = -pi fc t0: a
/// Gaussian dip of depth A / (2 (pi fc)^2) at t0 that ends at
/// A exp(-s0^2) / (2 (pi fc)^2), not exactly 0 (below 5.2e-5 of the dip for
/// t0 >= 1 / fc), because the motion is cut off at t = 0.
std::unique_ptr<motion> make_ricker(double amplitude, double fc_hz, double t0);

/// One stage of a stepped-amplitude sinusoid: `cycles` cycles at `amplitude` (m/s2).
struct sine_stage {
  double amplitude = 0;
  double cycles = 0;
};

/// Sinusoid of frequency f with stepped amplitude (seed Fig. 4): the stages
/// follow each other; each is tapered at both ends over `taper_cycles` so
/// that velocity and displacement return to 0 at the end of every stage
/// (exactly: the window is on the displacement, see motion.cpp).
std::unique_ptr<motion> make_stepped_sine(double frequency_hz, std::vector<sine_stage> stages,
                                          double taper_cycles = 1.0, double t_start = 0.0);

enum class accelerogram_format {
  automatic,  ///< PEER NGA AT2 if the file has its header, else two columns
  columns,    ///< two columns: time (s), acceleration; '#' comments, blank lines allowed
  peer_at2,   ///< PEER NGA: 4 header lines (NPTS, DT on line 4), values in g, row by row
};

struct accelerogram_options {
  accelerogram_format format = accelerogram_format::automatic;
  double scale = 1.0;         ///< multiplies the acceleration after unit conversion
  double units_to_si = 1.0;   ///< columns: factor to m/s2 (9.81 for g, 0.01 for gal); AT2 is in g
  bool baseline_correction = true;  ///< remove the linear velocity drift (see motion.cpp)
};

/// A recorded accelerogram (acceleration linear between samples, velocity and
/// displacement its exact integrals; with baseline correction both are 0 at
/// the last sample and stay 0 after it). Throws std::runtime_error naming the file, the
/// line and what was expected for a malformed file.
std::unique_ptr<motion> read_accelerogram(const std::string& path,
                                          const accelerogram_options& = {});

}  // namespace mpsquake
