// tests/failure/test_newmark.cpp: the Newmark sliding-block reference
// (newmark.hpp) against closed forms: the yield acceleration on an incline,
// a rectangular pulse on a flat and on an inclined plane, free sliding on an
// incline steeper than phi, sticking below it; one-directional sliding; and
// the integrator's convergence (second order for smooth input).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mpsquake/sim/motion.hpp"
#include "newmark.hpp"

using namespace mpsquake;
namespace nm = mpsquake::newmark;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180;

/// A rectangular pulse of base acceleration `a` over [t1, t1 + T).
auto pulse(double a, double t1, double T) {
  return [=](double t) { return t >= t1 && t < t1 + T ? a : 0.0; };
}

/// The permanent displacement of a block under an up-slope pulse of
/// magnitude A > a_y lasting T: it slides at k (A - a_y) during the pulse and
/// decelerates at k a_y after it, k = cos b + tan(phi) sin b, so
/// d = k A T^2 (A - a_y) / (2 a_y) (Newmark's V^2 / (2 a_y) (1 - a_y / A)
/// with V = A T, for b = 0).
double pulse_displacement(const nm::block& b, double A, double T) {
  const double ay = nm::yield_acceleration(b);
  const double k = std::cos(b.beta) + std::tan(b.phi) * std::sin(b.beta);
  return k * A * T * T * (A - ay) / (2 * ay);
}

}  // namespace

TEST_CASE("newmark: the yield acceleration on an incline", "[newmark]") {
  for (double beta : {0.0, 5.0, 10.0, 20.0, 29.0}) {
    for (double phi : {15.0, 30.0, 40.0}) {
      INFO("beta = " << beta << " deg, phi = " << phi << " deg");
      const nm::block b{9.81, beta * deg, phi * deg};
      const double ay = nm::yield_acceleration(b);
      // g (tan phi - tan b) / (1 + tan phi tan b) = g tan(phi - b)
      CHECK(ay == Approx(9.81 * std::tan((phi - beta) * deg)).epsilon(1e-13));
      // the sliding acceleration vanishes at a_h = -a_y, and grows past it
      CHECK(std::abs(nm::sliding_acceleration(b, -ay)) < 1e-13 * 9.81);
      // (a_y < 0 when beta > phi: the block slides already without input)
      CHECK(nm::sliding_acceleration(b, -ay - 0.01 * std::abs(ay)) > 0);
      CHECK(nm::sliding_acceleration(b, -ay + 0.01 * std::abs(ay)) < 0);
    }
  }
  // flat: mu g
  CHECK(nm::yield_acceleration({9.81, 0, 30 * deg}) == Approx(9.81 * std::tan(30 * deg)));
}

TEST_CASE("newmark: a rectangular pulse on a flat plane, against its closed form", "[newmark]") {
  const nm::block b{9.81, 0, 30 * deg};
  const double ay = nm::yield_acceleration(b);  // 5.66 m/s2
  const double A = 2 * ay, t1 = 0.1, T = 0.2, dt = 1e-4;
  // the base accelerates towards -x: the block lags behind, sliding towards +x
  const auto h = nm::slide(b, pulse(-A, t1, T), 1.0, dt);
  const double d = pulse_displacement(b, A, T);  // = A T^2 (A - a_y) / (2 a_y) = 0.0566 m x 2
  CHECK(d == Approx(A * T * T * (A - ay) / (2 * ay)));
  // the pulse's ends fall on step boundaries: exact to round-off
  CHECK(h.final_displacement() == Approx(d).epsilon(1e-9));
  // the history: at rest before, s = (A - a_y) tau^2 / 2 during, stopped at
  // t1 + T + V / a_y with V = (A - a_y) T
  const double V = (A - ay) * T, t_stop = t1 + T + V / ay;
  for (std::size_t k = 0; k < h.t.size(); k += 97) {
    const double t = h.t[k];
    INFO("t = " << t);
    if (t <= t1) {
      CHECK(h.s[k] == 0.0);
      CHECK(h.v[k] == 0.0);
    } else if (t <= t1 + T) {
      CHECK(h.v[k] == Approx((A - ay) * (t - t1)).epsilon(1e-9));
      CHECK(h.s[k] == Approx((A - ay) * (t - t1) * (t - t1) / 2).epsilon(1e-9));
    } else if (t < t_stop) {
      CHECK(h.v[k] == Approx(V - ay * (t - t1 - T)).epsilon(1e-9));
    } else {
      CHECK(h.v[k] == 0.0);
      CHECK(h.s[k] == Approx(d).epsilon(1e-9));
    }
  }
  CHECK(h.yield_acceleration == ay);
  // below yield (and in the direction that pushes the block up-slope, away
  // from the one-directional sliding) it never moves
  for (double a : {-0.99 * ay, 2 * ay, 10 * ay}) {
    INFO("pulse " << a << " m/s2");
    const auto still = nm::slide(b, pulse(a, t1, T), 1.0, dt);
    CHECK(still.final_displacement() == 0.0);
  }
}

TEST_CASE("newmark: the pulse on an incline below phi, and its repeat", "[newmark]") {
  const nm::block b{9.81, 20 * deg, 35 * deg};
  const double ay = nm::yield_acceleration(b);  // g tan 15 deg = 2.63 m/s2
  const double A = 3 * ay, T = 0.15, dt = 5e-5;
  const auto one = nm::slide(b, pulse(-A, 0.2, T), 2.0, dt);
  CHECK(one.final_displacement() == Approx(pulse_displacement(b, A, T)).epsilon(1e-9));
  // two pulses far apart slide twice as far (the block stops in between and
  // nothing accumulates but the displacement)
  const auto two = nm::slide(
      b, [&](double t) { return pulse(-A, 0.2, T)(t) + pulse(-A, 1.2, T)(t); }, 3.0, dt);
  CHECK(two.final_displacement() == Approx(2 * pulse_displacement(b, A, T)).epsilon(1e-9));
  // the sliding velocity is never negative: one-directional
  for (double v : two.v) REQUIRE(v >= 0);
}

TEST_CASE("newmark: an incline steeper than phi slides without input; below phi it sticks",
          "[newmark]") {
  const double g = 9.81;
  for (double beta : {32.0, 40.0, 60.0}) {
    INFO("beta = " << beta << " deg, phi = 30 deg");
    const nm::block b{g, beta * deg, 30 * deg};
    const double a = g * (std::sin(beta * deg) - std::cos(beta * deg) * std::tan(30 * deg));
    CHECK(a > 0);
    CHECK(nm::yield_acceleration(b) < 0);
    const auto h = nm::slide(b, [](double) { return 0.0; }, 2.0, 1e-3);
    for (std::size_t k = 0; k < h.t.size(); k += 111) {
      INFO("t = " << h.t[k]);
      CHECK(h.v[k] == Approx(a * h.t[k]).epsilon(1e-12).margin(1e-15));
      CHECK(h.s[k] == Approx(a * h.t[k] * h.t[k] / 2).epsilon(1e-12).margin(1e-15));
    }
    CHECK(h.final_displacement() == Approx(2 * a).epsilon(1e-12));
  }
  for (double beta : {0.0, 10.0, 29.9}) {
    INFO("beta = " << beta << " deg, phi = 30 deg");
    const auto h = nm::slide({g, beta * deg, 30 * deg}, [](double) { return 0.0; }, 2.0, 1e-3);
    CHECK(h.final_displacement() == 0.0);
  }
}

TEST_CASE("newmark: the integrator converges (second order for smooth input)", "[newmark]") {
  // a 2 Hz base sinusoid at 1.6 a_y on a 10-degree incline, phi = 30: the
  // block slides and sticks twice a cycle, a fraction of each cycle
  const nm::block b{9.81, 10 * deg, 30 * deg};
  const double ay = nm::yield_acceleration(b), A = 1.6 * ay, w = 2 * pi * 2;
  const auto a_h = [=](double t) { return A * std::sin(w * t); };
  const double t_end = 2.0;
  const double ref = nm::slide(b, a_h, t_end, 6.25e-7).final_displacement();
  CHECK(ref == Approx(nm::slide(b, a_h, t_end, 1.25e-6).final_displacement()).epsilon(1e-10));
  CHECK(ref > 0.1);
  // Second order: |error| <= C dt^2 over three decades of dt. The constant
  // varies from step to step (0.2 to 4 m/s2 here), with the sign: the onset
  // of each slide is resolved to the step that holds it, so its phase within
  // the step changes with dt; the bound holds for every dt.
  const double C = 5.0;  // m/s2
  double worst = 0;
  for (double dt = 8e-3; dt > 1e-5; dt /= 2) {
    const double e = std::abs(nm::slide(b, a_h, t_end, dt).final_displacement() - ref);
    INFO("dt = " << dt << ": error " << e << " m of " << ref << " m, e / dt^2 = " << e / (dt * dt));
    CHECK(e <= C * dt * dt);
    worst = std::max(worst, e / (dt * dt));
  }
  CHECK(worst > 0.5);  // not trivially exact: the bound is tight within a factor of 10
  // at the step used by the sliding-block comparisons (1e-4 s) the reference
  // is within 1e-6 of itself
  CHECK(std::abs(nm::slide(b, a_h, t_end, 1e-4).final_displacement() - ref) < 1e-6 * ref);

  // a pulse whose ends do not fall on step boundaries: first order (one
  // step straddles each jump), still converging to the closed form
  const nm::block flat{9.81, 0, 30 * deg};
  const double ayf = nm::yield_acceleration(flat), Af = 2 * ayf;
  const double d = pulse_displacement(flat, Af, 0.2);
  double e_prev = 0;
  for (double dt : {1.3e-3, 0.65e-3, 0.325e-3}) {
    const double e = std::abs(
        nm::slide(flat, pulse(-Af, 0.10037, 0.2), 1.0, dt).final_displacement() - d);
    INFO("dt = " << dt << ": error " << e);
    CHECK(e < 2 * Af * dt * 0.2 * (Af / ayf));  // O(dt): the velocity error A dt, carried
    if (e_prev > 0) CHECK(e < e_prev);
    e_prev = e;
  }
}

TEST_CASE("newmark: a motion as input, and bad arguments", "[newmark]") {
  // the centrifuge case's first stages as the table motion of a flat block
  const nm::block b{9.81, 0, 3 * deg};  // a_y = 0.514 m/s2, below 100 gal
  const auto m = make_stepped_sine(2.0, {{1.0, 10}, {0, 4}, {2.0, 10}, {0, 4}}, 2.0);
  const auto from_motion = nm::slide(b, *m, 14.0, 1e-3);
  const auto from_function =
      nm::slide(b, [&m](double t) { return m->acceleration(t); }, 14.0, 1e-3);
  CHECK(from_motion.s == from_function.s);
  CHECK(from_motion.final_displacement() > 0);
  CHECK(from_motion.t.back() == 14.0);
  CHECK(from_motion.t.size() == 14001);
  // the block slides further in the 200 gal stage than in the 100 gal one
  const double d1 = from_motion.s[7000], d2 = from_motion.s[14000] - d1;
  CHECK(d2 > 2 * d1);
  CHECK(from_motion.v[7000] == 0.0);  // at rest in the rest stage
  CHECK_THROWS_AS(nm::slide(b, *m, 1.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(nm::slide({9.81, pi / 2, 0}, *m, 1.0, 1e-3), std::invalid_argument);
  // a base pulling the plane away from under the block: it lifts off
  CHECK_THROWS_AS(nm::slide({9.81, 30 * deg, 40 * deg}, pulse(-30, 0, 1), 1.0, 1e-3),
                  std::runtime_error);
}
