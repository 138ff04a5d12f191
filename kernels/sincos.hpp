// kernels/sincos.hpp: a lane-independent sin/cos for the integrator.
//
// xsimd's sincos chooses its range reduction per batch (by the largest lane),
// so a lane's result can depend on its neighbours in the batch: a re-sort of
// the particles, or a host that batches them differently, would then change
// results in the last bit. This version does the same IEEE operations for
// every lane whatever the others hold, and is written once for plain reals
// (the scalar twin) and for xsimd batches, so both paths agree bit for bit.
//
// Range reduction: x = k pi/2 + r, k = nearbyint(x 2/pi), pi/2 split in three
// (Cody-Waite; exact products for |k| < 2^20 in double, 2^9 in float, i.e.
// |theta| < 6e5 rad resp. 3e3 rad for the quarter angles used here), then
// Taylor polynomials on |r| <= pi/4 (truncation below 1e-19 in double, 1e-9
// in float), quadrant by selects.
#pragma once
#include <cmath>

namespace mpsquake::detail {

template <class Real>
struct sincos_consts;
template <>
struct sincos_consts<double> {
  static constexpr double two_over_pi = 6.36619772367581382433e-01;
  static constexpr double pio2_1 = 1.57079632673412561417e+00;
  static constexpr double pio2_2 = 6.07710050650619224932e-11;
  static constexpr double pio2_3 = 2.02226624879595063154e-21;
  static constexpr int terms = 9;
};
template <>
struct sincos_consts<float> {
  static constexpr float two_over_pi = 0.636619772367581382433f;
  static constexpr float pio2_1 = 1.5703125f;
  static constexpr float pio2_2 = 4.837512969970703125e-4f;
  static constexpr float pio2_3 = 7.54978995489188216e-8f;
  static constexpr int terms = 6;
};

/// V is Real or an xsimd batch; `nearby` rounds to nearest, `pick(c, a, b)`
/// selects a where c holds.
template <class Real, class V, class Near, class Pick>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void sincos_generic(const V& x, V& s, V& c, Near nearby, Pick pick) {
  using K = sincos_consts<Real>;
  const V k = nearby(x * V(K::two_over_pi));
  const V r = ((x - k * V(K::pio2_1)) - k * V(K::pio2_2)) - k * V(K::pio2_3);
  const V r2 = r * r;
  // sin r = r (1 - r2/3! + r2^2/5! - ...), cos r = 1 - r2/2! + ...
  V ps(Real(1)), pc(Real(1));
  for (int n = K::terms; n >= 1; --n) {
    ps = V(Real(1)) - (r2 * V(Real(1.0 / double((2 * n) * (2 * n + 1))))) * ps;
    pc = V(Real(1)) - (r2 * V(Real(1.0 / double((2 * n - 1) * (2 * n))))) * pc;
  }
  const V sr = r * ps, cr = pc;
  // quadrant q = k mod 4 in {0, 1, 2, 3}, computed in floating point
  const V q = k - V(Real(4)) * nearby((k - V(Real(1.5))) * V(Real(0.25)));
  const V one(Real(1)), two(Real(2)), zero(Real(0));
  s = pick(q == zero, sr, pick(q == one, cr, pick(q == two, zero - sr, zero - cr)));
  c = pick(q == zero, cr, pick(q == one, zero - sr, pick(q == two, zero - cr, sr)));
}

template <class Real>
inline void sincos_scalar(Real x, Real& s, Real& c) {
  sincos_generic<Real, Real>(
      x, s, c, [](Real v) { return std::nearbyint(v); },
      [](bool cnd, Real a, Real b) { return cnd ? a : b; });
}

}  // namespace mpsquake::detail
