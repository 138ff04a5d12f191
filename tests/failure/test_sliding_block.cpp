// tests/failure/test_sliding_block.cpp: a bonded MPS block on a rigid
// frictional plane (issue 4): it slides when tan(beta) > tan(phi) and sticks
// otherwise, and under a horizontal pulse its sliding displacement matches
// Newmark's rigid sliding block (tests/failure/newmark.hpp) within 10 %.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "mpsquake/executor.hpp"
#include "mpsquake/failure_solver.hpp"
#include "mpsquake/timestep.hpp"
#include "newmark.hpp"

using namespace mpsquake;

namespace {

constexpr double kD = 0.1;   // particle spacing (m)
constexpr int kNx = 12, kNy = 4;  // block 1.2 m x 0.4 m

material block_material(double phi_deg) {
  material m = material::from_engineering("block", 20, 50, 0.30);  // Vs = 157 m/s
  m.cohesion = 1e30;  // the block itself never fails
  m.friction_deg = phi_deg;
  return m;
}

struct block_run {
  model<double> m;
  tbb_executor ex{2};
  std::unique_ptr<failure_solver<double>> sol;
  block_run(double phi_deg, double dt_factor = 0.5) {
    lattice_spec s;
    s.D = kD;
    s.re_over_D = 2.1;
    s.domain = polygon::rectangle(0, 0, kNx * kD, kNy * kD);
    s.materials = {block_material(phi_deg)};
    s.lattice_layout = false;
    m = build_lattice<double>(s);
    // stiffness-proportional damping only (h = 10 % at 300 Hz, the block's
    // vibrations on its contacts): a mass-proportional part would drag the
    // sliding block
    m.damp_alpha.assign(m.stride, 0.0);
    m.damp_beta.assign(m.stride, 0.0);
    for (std::size_t i = 0; i < m.n; ++i) m.damp_beta[i] = 2 * 0.10 / (2 * std::numbers::pi * 300);
    for (auto* a : {&m.gx_prev, &m.gy_prev, &m.gt_prev}) a->assign(m.stride, 0.0);
    const dt_estimate lim = estimate_stable_dt(m);
    sol = std::make_unique<failure_solver<double>>(m, dt_factor * lim.dt_limit, lim, ex);
    // the plane y = 0 under the block's bottom row (its discs touch it)
    sol->add_wall(0, 0, 0, 1, phi_deg);
  }
  double mean_ux() {
    const auto st = m.state();
    double s = 0;
    for (std::size_t i = 0; i < m.n; ++i) s += st.ux[i];
    return s / double(m.n);
  }
  double mean_uy() {
    const auto st = m.state();
    double s = 0;
    for (std::size_t i = 0; i < m.n; ++i) s += st.uy[i];
    return s / double(m.n);
  }
  // the static state on the flat plane under vertical gravity
  void settle(double g) {
    sol->set_gravity(0, -g);
    const double alpha = 2 * 2 * std::numbers::pi * 40;  // critical near 40 Hz (the bounce)
    sol->relax(alpha, 0.05, 2.0, 1e-10);
  }
};

// a(t) = -A sin(pi t / T) for 0 < t < T: a half-sine pulse of the plane
// towards -x, so that the block slides towards +x relative to it
class half_sine final : public motion {
 public:
  half_sine(double A, double T) : A_(A), T_(T) {}
  double acceleration(double t) const override {
    return t > 0 && t < T_ ? -A_ * std::sin(std::numbers::pi * t / T_) : 0.0;
  }
  double velocity(double t) const override {
    const double tt = std::clamp(t, 0.0, T_);
    return -A_ * T_ / std::numbers::pi * (1 - std::cos(std::numbers::pi * tt / T_));
  }
  double displacement(double t) const override {
    if (t <= 0) return 0;
    const double w = std::numbers::pi / T_;
    const double tt = std::min(t, T_);
    const double d = -A_ / w * (tt - std::sin(w * tt) / w);
    return d + (t > T_ ? velocity(T_) * (t - T_) : 0.0);
  }
  double duration() const override { return T_; }
  std::string describe() const override { return "half-sine pulse"; }

 private:
  double A_, T_;
};

}  // namespace

TEST_CASE("sliding block: sticks on an incline flatter than phi, slides on a steeper one",
          "[failure][sliding]") {
  const double g = 9.81, phi = 25, tphi = std::tan(phi * std::numbers::pi / 180);
  for (double beta : {15.0, 22.0, 28.0, 35.0}) {
    const double br = beta * std::numbers::pi / 180;
    const double gx = g * std::sin(br), gy = -g * std::cos(br);  // the plane's axes, x down-slope
    const double a_exact = g * (std::sin(br) - std::cos(br) * tphi);
    block_run b(phi);
    if (beta < phi) {
      // loaded quasi-statically on the incline (gravity under heavy damping),
      // then left alone: it must not move
      b.sol->set_gravity(gx, gy);
      b.sol->relax(2 * 2 * std::numbers::pi * 40, 0.05, 2.0, 1e-10);
      const double x0 = b.mean_ux();
      b.sol->step(std::size_t(std::llround(0.4 / b.sol->dt())));
      const double s = b.mean_ux() - x0;
      std::printf("incline beta %4.1f deg < phi %.0f deg: moved %.2e m in 0.4 s\n", beta, phi, s);
      CHECK(std::abs(s) < 1e-5);
      CHECK(b.sol->stats().wall_slipping == 0);
    } else {
      // settled flat, then tilted: after the first 0.1 s (the tilt's
      // transient) its acceleration is the rigid block's
      b.settle(g);
      b.sol->set_gravity(gx, gy);
      b.sol->step(std::size_t(std::llround(0.1 / b.sol->dt())));
      auto mean_vx = [&] {
        double v = 0;
        for (std::size_t i = 0; i < b.m.n; ++i) v += b.m.vx[i];
        return v / double(b.m.n);
      };
      const double v1 = mean_vx(), t1 = b.sol->time();
      b.sol->step(std::size_t(std::llround(0.3 / b.sol->dt())));
      const double a = (mean_vx() - v1) / (b.sol->time() - t1);
      // the friction coefficient it slides with: (g sin b - a) / (g cos b)
      const double mu_eff = (gx - a) / -gy;
      std::printf("incline beta %4.1f deg > phi %.0f deg: slides at %.4f m/s2 (rigid block %.4f), "
                  "friction coefficient %.4f (tan phi %.4f)\n",
                  beta, phi, a, a_exact, mu_eff, tphi);
      CHECK(a > 0.5 * a_exact);
      CHECK(std::abs(mu_eff / tphi - 1) < 0.02);
    }
  }
}

TEST_CASE("sliding block: a horizontal pulse slides it as Newmark's block, within 10 %",
          "[failure][newmark]") {
  const double g = 9.81, phi = 30;
  const newmark::block nb{g, 0.0, phi * std::numbers::pi / 180};
  const double ay = newmark::yield_acceleration(nb);
  for (double ratio : {1.5, 2.5}) {
    const double A = ratio * ay, T = 0.3;
    const half_sine pulse(A, T);
    const double t_end = 0.8;
    const newmark::history ref = newmark::slide(nb, pulse, t_end, 1e-5);
    block_run b(phi);
    b.settle(g);
    const double x0 = b.mean_ux(), y0 = b.mean_uy();
    b.sol->set_frame_motion(std::make_shared<half_sine>(A, T));
    b.sol->step(std::size_t(std::llround(t_end / b.sol->dt())));
    const double s = b.mean_ux() - x0;
    const double s_ref = ref.final_displacement();
    std::printf("pulse %.1f a_y (a_y = %.3f m/s2), T = %.2f s: MPS block slid %.4f m, Newmark %.4f m "
                "(ratio %.3f); lift %.2e m; wall contacts %lld\n",
                ratio, ay, T, s, s_ref, s / s_ref, b.mean_uy() - y0,
                (long long)b.sol->stats().wall_contacts);
    CHECK(s_ref > 0.01);
    CHECK(std::abs(s / s_ref - 1) < 0.10);
  }
}
