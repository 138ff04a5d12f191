// The stable time step.
//  (a) estimate_stable_dt against the empirical stability limit, found by
//      bisection on dt with the kernels themselves (3000 undamped steps from
//      a random perturbation of 1e-6 D; unstable = the largest displacement
//      or rotation (x D) grows by more than 1e3): dt_limit must lie in
//      [0.97, 1.0] x the empirical limit (safe, and not wastefully small),
//      for a free square and a periodic block, Poisson 0.25, 0.40, 0.49,
//      re = 2.1 D and 3.1 D. 0.95 x dt_limit runs 10^5 steps bounded (solver
//      path); a step of 1.2 x the empirical limit is refused by the solver
//      with std::invalid_argument naming the limit.
//  (b) check_time_step refuses dt <= 0, NaN and infinity with a clear message.
#include <catch2/catch.hpp>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "kt_common.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

using namespace kt;

namespace {

model<double> square(int n, double re, double nu, bool periodic) {
  lattice_spec s = rectangle_spec(n, n, re, 1.0, material::from_engineering("m", 20, 100, nu));
  if (periodic) s.period_x = s.period_y = n * s.D;
  return build_lattice<double>(s);
}

double amplitude(const model<double>& m) {
  const auto s = m.state();
  double a = 0;
  for (std::size_t i = 0; i < m.n; ++i)
    a = std::max({a, std::abs(s.ux[i]) / m.D, std::abs(s.uy[i]) / m.D, std::abs(s.th[i])});
  return a;
}

void perturb(model<double>& m, unsigned seed) {
  std::mt19937_64 rng(seed);
  state_opts o;
  o.du = 1e-6;
  o.dth = 1e-6;
  randomize(m, rng, o);
}

// true if `steps` steps of dt from the perturbed state stay below 1e3 x the start
bool stable(const model<double>& base, double dt, int steps, double* growth = nullptr) {
  model<double> m = base;
  const double a0 = amplitude(m);
  double amax = a0;
  const isa k = best_isa();
  for (int s = 0; s < steps; ++s) {
    raw_step(m, k, dt);
    if (s % 10 == 9 || s == steps - 1) {
      amax = std::max(amax, amplitude(m));
      if (!(amax <= 1e3 * a0)) {
        if (growth) *growth = amax / a0;
        return false;
      }
    }
  }
  if (growth) *growth = amax / a0;
  return true;
}

struct bisection {
  double emp = 0;    ///< empirical limit
  double ratio = 0;  ///< dt_limit / emp
  dt_estimate est;
};

bisection find_limit(const model<double>& base) {
  bisection b;
  b.est = estimate_stable_dt(base);
  const double t = b.est.dt_limit / b.est.safety;  // 2 / omega_max of the estimate
  double lo = 0.9 * t, hi = 1.1 * t;
  REQUIRE(stable(base, lo, 3000));
  int widen = 0;
  while (stable(base, hi, 3000)) {
    REQUIRE(++widen < 6);  // the limit is within 2 x 2/omega_max
    lo = hi;
    hi *= 1.2;
  }
  while (hi - lo > 1e-4 * t) {
    const double mid = 0.5 * (lo + hi);
    (stable(base, mid, 3000) ? lo : hi) = mid;
  }
  b.emp = 0.5 * (lo + hi);
  b.ratio = b.est.dt_limit / b.emp;
  return b;
}

std::string limit_text(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

}  // namespace

TEST_CASE("(a) estimate_stable_dt against the empirical stability limit", "[stability]") {
  std::printf("  body           nu    re   dt_limit      empirical     ratio   (Lanczos steps; closed form rotation / translation)\n");
  for (bool periodic : {false, true})
    for (double nu : {0.25, 0.40, 0.49})
      for (double re : {2.1, 3.1}) {
        model<double> base = square(10, re, nu, periodic);
        perturb(base, 99);
        const bisection b = find_limit(base);
        std::printf("  %-14s %.2f  %.1f  %.6e  %.6e  %.4f  (%d; %.4e / %.4e)\n",
                    periodic ? "periodic 10x10" : "free 10x10", nu, re, b.est.dt_limit, b.emp,
                    b.ratio, b.est.iterations, b.est.dt_rotation, b.est.dt_translation);
        INFO((periodic ? "periodic" : "free") << " nu " << nu << " re " << re << ": "
                                              << b.est.report() << "; empirical " << b.emp);
        CHECK(b.ratio >= 0.97);
        CHECK(b.ratio <= 1.0);

        // refused: 1.2 x the empirical limit, with the limit in the message
        serial_executor ex;
        model<double> m = base;
        try {
          elastic_solver<double> sol(m, 1.2 * b.emp, b.est, ex);
          FAIL("a step of 1.2 x the empirical limit was accepted");
        } catch (const std::invalid_argument& e) {
          const std::string msg = e.what();
          INFO("message: " << msg);
          CHECK(msg.find("stable limit") != std::string::npos);
          CHECK(msg.find(limit_text(b.est.dt_limit)) != std::string::npos);
        }
        // the limit itself is accepted, the next double above it is not
        CHECK_NOTHROW(elastic_solver<double>(m, b.est.dt_limit, b.est, ex));
        CHECK_THROWS_AS(elastic_solver<double>(m, std::nextafter(b.est.dt_limit, 1.0), b.est, ex),
                        std::invalid_argument);
      }
}

// The stable step sees the surface correction's factors (the estimate runs
// the kernels on the model's neighbour view, factors included): against the
// empirical limit of the corrected free square, and the factors change it.
TEST_CASE("(a) estimate_stable_dt with surface factors", "[stability][surface]") {
  for (double nu : {0.25, 0.49})
    for (surface_correction sc : {surface_correction::volume, surface_correction::moment}) {
      lattice_spec s = rectangle_spec(10, 10, 2.1, 1.0, material::from_engineering("m", 20, 100, nu));
      s.surface = sc;
      model<double> base = build_lattice<double>(s);
      REQUIRE(!base.bond_factor.empty());
      perturb(base, 99);
      const bisection b = find_limit(base);
      model<double> plain = square(10, 2.1, nu, false);
      const double dt_plain = estimate_stable_dt(plain).dt_limit;
      std::printf("  free 10x10 %s nu %.2f: dt_limit %.6e, empirical %.6e, ratio %.4f (none: %.6e)\n",
                  to_string(sc), nu, b.est.dt_limit, b.emp, b.ratio, dt_plain);
      INFO(to_string(sc) << " nu " << nu << ": " << b.est.report() << "; empirical " << b.emp);
      CHECK(b.ratio >= 0.97);
      CHECK(b.ratio <= 1.0);
      CHECK(b.est.dt_limit != dt_plain);
    }
}

TEST_CASE("(a) 0.95 x dt_limit runs 10^5 steps bounded", "[stability][run]") {
  struct cfg {
    double nu, re;
  };
  for (cfg c : {cfg{0.49, 2.1}, cfg{0.25, 3.1}}) {
    model<double> m = square(6, c.re, c.nu, false);
    perturb(m, 7);
    const double a0 = amplitude(m);
    const dt_estimate est = estimate_stable_dt(m);
    serial_executor ex;
    elastic_solver<double> sol(m, 0.95 * est.dt_limit, est, ex);
    double amax = a0;
    for (int block = 0; block < 1000; ++block) {
      sol.step(100);
      amax = std::max(amax, amplitude(m));
    }
    std::printf("  free 6x6, nu %.2f re %.1f: 1e5 steps at 0.95 dt_limit, max amplitude / initial = %.3f\n",
                c.nu, c.re, amax / a0);
    INFO("nu " << c.nu << " re " << c.re);
    REQUIRE(sol.steps() == 100000);
    CHECK(std::isfinite(amax));
    CHECK(amax <= 1e3 * a0);  // the instability criterion of the bisection
  }
}

TEST_CASE("(b) check_time_step refuses non-positive and non-finite steps", "[stability][check]") {
  dt_estimate est;
  est.dt_limit = 1e-3;
  est.omega_max = 2e3;
  est.safety = 1;
  CHECK_NOTHROW(check_time_step(1e-3, est));
  CHECK_NOTHROW(check_time_step(1e-9, est));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double dt : {0.0, -0.0, -1e-3, nan, inf, -inf}) {
    try {
      check_time_step(dt, est, "my step");
      FAIL("dt = " << dt << " was accepted");
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      INFO("dt = " << dt << ": " << msg);
      CHECK(msg.find("my step") != std::string::npos);
      CHECK(msg.find("not a positive time step") != std::string::npos);
    }
  }
  try {
    check_time_step(2e-3, est);
    FAIL("a step above the limit was accepted");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find("time step") != std::string::npos);
    CHECK(msg.find("stable limit") != std::string::npos);
    CHECK(msg.find(limit_text(1e-3)) != std::string::npos);
  }
}

TEST_CASE("estimate_stable_dt gives the same answer through any executor", "[stability][executor]") {
  auto m = build_lattice<double>(kt::irregular_spec(2.1));
  const dt_estimate a = estimate_stable_dt(m);
  tbb_executor two(2);
  const dt_estimate b = estimate_stable_dt(m, {}, &two);
  CHECK(a.omega_max == b.omega_max);  // bitwise: the kernels do not depend on the partition
  CHECK(a.iterations == b.iterations);
  CHECK(a.dt_limit == b.dt_limit);
}
