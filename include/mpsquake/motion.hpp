// mpsquake/motion.hpp: the interface of an input motion (method spec,
// "Input motions"), which the steppers take: the incident wave of the
// viscous base (Eqs. 21-24) or the horizontal motion of a shaking table.
// Its acceleration a(t), its velocity e'(t) = integral of a from 0 to t, and
// its displacement = integral of the velocity from 0 to t. The 2E input
// drives the base with 2 e'(t); a rigid table moves by the displacement.
// Every motion is 0 for t < 0. The motions the scenes use (Ricker, stepped
// sine, recorded accelerograms) are in the simulation layer,
// mpsquake/sim/motion.hpp; a host may give its own class.
#pragma once
#include <string>
#include <vector>

namespace mpsquake {

/// The defining data of a motion, from which motion_from_record rebuilds it
/// bitwise (saved states: simulation::save): a kind ("ricker",
/// "stepped-sine", "accelerogram"), its numbers and a text.
struct motion_record {
  std::string kind;  ///< "": a motion that cannot be recorded (a caller's own class)
  std::vector<double> values;
  std::string text;
};

class motion {
 public:
  virtual ~motion() = default;
  /// Acceleration (m/s2) at time t (s).
  virtual double acceleration(double t) const = 0;
  /// Velocity (m/s) at time t: the integral of acceleration from 0.
  virtual double velocity(double t) const = 0;
  /// Displacement (m) at time t: the integral of velocity from 0 (exact for
  /// every motion here: closed forms, or the exact integral of the
  /// interpolated, baseline-corrected record; see motion.cpp).
  virtual double displacement(double t) const = 0;
  /// The time after which the motion is (close to) 0 (s).
  virtual double duration() const = 0;
  /// One line for logs and result files, e.g. "ricker A=1 m/s2 fc=4 Hz t0=0.5 s".
  virtual std::string describe() const = 0;
  /// Its defining data (see motion_record); a caller's own motion class
  /// need not give one (then a simulation using it cannot be saved).
  virtual motion_record record() const { return {}; }
};

}  // namespace mpsquake
