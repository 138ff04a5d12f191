// tests/failure/newmark.hpp: Newmark's (1965) rigid sliding block, the
// reference of the sliding-block tests (header only).
//
// A rigid block on a plane inclined at beta, friction coefficient tan(phi)
// (no cohesion), gravity g, the plane (the base) accelerating horizontally by
// a_h(t). Axes: x horizontal, pointing DOWN-SLOPE (the plane descends towards
// +x, as the centrifuge slope's face descends from the crest to the toe);
// a_h is the base's acceleration along x. s is the block's displacement
// relative to the plane along the slope, down-slope positive.
//
// In the frame of the base the block feels gravity (0, -m g) and the
// inertial force (-m a_h, 0). With e = (cos b, -sin b) down the slope and
// n = (sin b, cos b) the plane's outward normal:
//   normal force   N = m (g cos b + a_h sin b)           (must stay > 0)
//   while sliding down (s' > 0), friction tan(phi) N acts up the slope:
//   s'' = g sin b - a_h cos b - tan(phi) (g cos b + a_h sin b)
//       = (cos b + tan(phi) sin b) (-a_h - a_y),
// with the yield acceleration
//   a_y = k_y g = g (tan(phi) - tan(b)) / (1 + tan(phi) tan(b)) = g tan(phi - b):
// the block stuck on the plane starts to slide down when the base
// accelerates UP-slope (a_h < 0) by more than a_y. For b = 0, a_y = g tan(phi)
// (and s'' = -a_h - g tan(phi)); for b > phi, a_y < 0: it slides without any
// input, at s'' = g (sin b - cos b tan(phi)).
//
// One-directional sliding, as Newmark: only down-slope (s' >= 0; up-slope
// sliding would need a_h > g tan(phi + b), far above the down-slope yield,
// and is not modelled). A stuck block starts to slide when the sliding
// acceleration above turns positive; a sliding block stops when its
// relative velocity returns to 0, and stays stuck while the sliding
// acceleration is <= 0.
//
// Integration: fixed step dt, the sliding acceleration taken at the step's
// midpoint and held constant over the step (second order for smooth input;
// exact for piecewise-constant input whose jumps fall on step boundaries, as
// a rectangular pulse starting and ending at multiples of dt). Within a step
// the velocity and displacement are the exact ones of that constant
// acceleration, including the instant the block stops inside the step. The
// onset of sliding is resolved to the step that holds it (the block starts
// at the step's beginning when the midpoint acceleration is positive), so
// the error is O(dt^2) with a constant that changes with where the onset
// falls within a step (test_newmark: |error| <= 5 m/s2 x dt^2 for a 2 Hz
// sinusoid at 1.6 a_y, dt from 8e-3 to 1.6e-5 s).
#pragma once
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/sim/motion.hpp"

namespace mpsquake::newmark {

struct block {
  double g = 9.81;    ///< m/s2
  double beta = 0;    ///< inclination of the plane (rad), the plane descending towards +x
  double phi = 0;     ///< friction angle (rad): friction coefficient tan(phi)
};

/// a_y = g (tan phi - tan b) / (1 + tan phi tan b) = g tan(phi - b) (m/s2):
/// the up-slope base acceleration above which the block slides down.
inline double yield_acceleration(const block& b) {
  const double tp = std::tan(b.phi), tb = std::tan(b.beta);
  return b.g * (tp - tb) / (1 + tp * tb);
}

/// The block's acceleration relative to the plane while it slides down,
/// under the base acceleration a_h (m/s2, along x):
/// g sin b - a_h cos b - tan(phi) (g cos b + a_h sin b).
inline double sliding_acceleration(const block& b, double a_h) {
  const double mu = std::tan(b.phi), sb = std::sin(b.beta), cb = std::cos(b.beta);
  return b.g * sb - a_h * cb - mu * (b.g * cb + a_h * sb);
}

struct history {
  std::vector<double> t;  ///< s
  std::vector<double> s;  ///< sliding displacement (m), down-slope, relative to the plane
  std::vector<double> v;  ///< sliding velocity (m/s), >= 0
  double yield_acceleration = 0;  ///< a_y (m/s2)
  /// The permanent displacement: s at the end.
  double final_displacement() const { return s.empty() ? 0 : s.back(); }
};

/// Newmark's sliding block under the base acceleration a_h(t), from rest at
/// t = 0 to t_end with the fixed step dt (t_end / dt rounded up to whole
/// steps; the last step ends at t_end). Throws std::invalid_argument for a
/// bad block or step, std::runtime_error if the normal force vanishes (the
/// block would lift off: g cos b + a_h sin b <= 0).
inline history slide(const block& b, const std::function<double(double)>& a_h, double t_end,
                     double dt) {
  if (!(b.g >= 0) || !(b.beta >= 0 && b.beta < std::numbers::pi / 2) ||
      !(b.phi >= 0 && b.phi < std::numbers::pi / 2))
    throw std::invalid_argument("newmark::slide: expected g >= 0, 0 <= beta, phi < pi/2");
  if (!(dt > 0) || !(t_end >= 0) || !std::isfinite(t_end))
    throw std::invalid_argument("newmark::slide: expected dt > 0 and a finite t_end >= 0");
  const auto n = static_cast<std::size_t>(std::ceil(t_end / dt - 1e-9));
  history h;
  h.yield_acceleration = yield_acceleration(b);
  h.t.reserve(n + 1);
  h.s.reserve(n + 1);
  h.v.reserve(n + 1);
  h.t.push_back(0);
  h.s.push_back(0);
  h.v.push_back(0);
  double s = 0, v = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t0 = static_cast<double>(k) * dt;
    const double t1 = k + 1 == n ? t_end : static_cast<double>(k + 1) * dt;
    const double step = t1 - t0;
    const double ah = a_h(t0 + step / 2);
    if (!(b.g * std::cos(b.beta) + ah * std::sin(b.beta) > 0))
      throw std::runtime_error("newmark::slide: the normal force vanishes at t = " +
                               std::to_string(t0 + step / 2) + " s (the block lifts off)");
    const double a = sliding_acceleration(b, ah);
    if (v > 0 || a > 0) {
      const double v1 = v + a * step;
      if (v1 > 0) {
        s += (v + v1) / 2 * step;
        v = v1;
      } else {
        // stops inside the step, at tau = v / -a (a < 0 here), and stays
        s += v * v / (-2 * a);
        v = 0;
      }
    }
    h.t.push_back(t1);
    h.s.push_back(s);
    h.v.push_back(v);
  }
  return h;
}

/// The same with an input motion's acceleration as a_h.
inline history slide(const block& b, const motion& a_h, double t_end, double dt) {
  return slide(b, [&a_h](double t) { return a_h.acceleration(t); }, t_end, dt);
}

}  // namespace mpsquake::newmark
