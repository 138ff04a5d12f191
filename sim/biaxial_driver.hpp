// sim/biaxial_driver.hpp: the loading and the measurements of the biaxial
// test (a scene with [biaxial], docs/scene-files.md), private to sim/: the
// failure stepper (sim/steppers.hpp) owns one and calls it around every step.
//
//   confining pressure  a traction sigma3(t) on the two lateral faces (the
//       specimen's first and last columns of particles, each a chain ordered
//       by height): each step, for each face particle k, the tangent
//       T_k = (x_{k+1} - x_{k-1}) / 2 from its neighbours' current positions
//       (at the chain's ends the one spacing to its neighbour), the
//       tributary length |T_k| and the outward normal n_k (T_k turned by 90
//       degrees); force -sigma3 |T_k| n_k, added through the solver's force
//       hook (failure_solver::set_force_hook). sigma3(t) rises as
//       (1 - cos(pi t / t_c)) / 2 over t_c = confine_s / 2, then is held.
//   axial loading  after confine_s the top platen (fixed particles) moves
//       down with the speed v0 = rate H0 ramped up as (1 - cos(pi t / ramp_s))
//       / 2; its displacement is set exactly after every step. The bottom
//       platen stays fixed.
//   measurements  every `every` steps (output.sample_dt_s): the axial strain
//       of the axial stage eps_a = u_axial / H0 (from the isotropic state
//       the confining stage leaves, see platen_u); the current height H = H0 - u_platen and
//       width w (the mean over the specimen's rows of x_right - x_left + D);
//       the volumetric strain (compression positive) eps_v = 1 - H w / (H0
//       W0), and that of the axial stage, 1 - H w / (H w at its start); sigma1 = F_top / w (F_top the force of the specimen on the top
//       platen, the sum of the platen particles' forces: their bonds among
//       themselves cancel); the kinetic energy and the external work done
//       on the specimen so far (platen and traction), and their ratio; the
//       mean virial stress (compression positive) of the inner block of
//       particles (the middle half in x and in y).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/failure_solver.hpp"
#include "mpsquake/sim/biaxial.hpp"
#include "mpsquake/sim/run.hpp"

namespace mpsquake::detail {

template <class Real>
struct biaxial_driver {
  struct row {
    double t, eps_a, eps_v, eps_v_shear, sigma1, sigma1_bottom, sigma3, width, height, kinetic, work;
    double inner_sxx, inner_syy;  ///< mean virial stress of the inner block (compression positive)
    std::int64_t broken;
  };
  biaxial_spec bx;
  model<Real>* m = nullptr;
  failure_solver<Real>* sol = nullptr;
  double D = 0, W0 = 0, H0 = 0;
  std::size_t every = 1;
  std::vector<std::int32_t> top, bottom, left, right;  // identities; faces ordered by height
  std::vector<std::int32_t> inner;  // the inner block: x0 in [W/4, 3W/4], y0 in [H/4, 3H/4]
  isa kernels = isa::scalar;
  std::vector<double> vxx, vyy, vxy;
  std::vector<double> fx, fy, px, py;  // this step's traction force and the positions it used (faces)
  double work = 0;
  std::vector<row> rows;
  double q_max = 0;   ///< the largest deviator so far (axial stage)
  bool done = false;  ///< the deviator has dropped by peak_drop after its peak: the test is over

  static double smooth(double x) { return x >= 1 ? 1 : x <= 0 ? 0 : 0.5 * (1 - std::cos(std::numbers::pi * x)); }
  double sigma3_at(double t) const { return bx.confining * smooth(t / (bx.confine_s / 2)); }
  /// Downward displacement of the top platen: during the confining stage
  /// u_c sigma3(t) / sigma3, u_c = H0 sigma3 / (2 (lambda + mu)) (the
  /// isotropic strain of the plane-strain body under sigma3 on every side, so
  /// that the axial stress follows sigma3 up and the shearing starts from
  /// about an isotropic state); then u_c + the axial stage's displacement.
  double platen_u(double t) const {
    return u_confine * smooth(t / (bx.confine_s / 2)) + axial_u(t);
  }
  /// The axial stage's displacement (its strain: axial_u / H0).
  double axial_u(double t) const {
    const double ta = t - bx.confine_s, v0 = bx.strain_rate * H0, R = bx.ramp_s;
    if (ta <= 0) return 0;
    if (ta < R) return 0.5 * v0 * (ta - R / std::numbers::pi * std::sin(std::numbers::pi * ta / R));
    return v0 * (ta - R / 2);
  }
  double u_confine = 0;
  double area_shear = 0;  ///< the specimen's area at the start of the axial stage
  double platen_v(double t) const {
    const double ta = t - bx.confine_s;
    return ta <= 0 ? 0 : bx.strain_rate * H0 * smooth(ta / bx.ramp_s);
  }

  void build(const scene& sc, scene_body<Real>& body, failure_solver<Real>& s, std::size_t per_sample,
             isa k) {
    kernels = k;
    bx = sc.biaxial;
    m = &body.m;
    sol = &s;
    D = sc.lattice.D;
    W0 = bx.width;
    H0 = 2 * bx.width;
    every = std::max<std::size_t>(1, per_sample);
    const material& mt = sc.lattice.materials.front();
    u_confine = H0 * bx.confining / (2 * (mt.lambda + mt.mu));
    std::vector<std::pair<double, std::int32_t>> l, r;
    for (std::size_t i = 0; i < m->n; ++i) {
      const std::int32_t id = m->id[i];
      const double x = m->x0[i], y = m->y0[i];
      if (std::size_t(id) >= body.body_particles) {
        (y > H0 ? top : bottom).push_back(id);
        continue;
      }
      if (x >= W0 / 4 && x <= 3 * W0 / 4 && y >= H0 / 4 && y <= 3 * H0 / 4) inner.push_back(id);
      if (x < D) l.push_back({y, id});
      if (x > W0 - D) r.push_back({y, id});
    }
    std::sort(l.begin(), l.end());
    std::sort(r.begin(), r.end());
    for (auto& [y, id] : l) left.push_back(id);
    for (auto& [y, id] : r) right.push_back(id);
    if (left.size() != right.size() || left.size() < 2 || top.empty() || bottom.empty())
      throw std::logic_error("biaxial: the specimen's faces or platens were not found");
    fx.assign(2 * left.size(), 0);
    fy.assign(2 * left.size(), 0);
    px.assign(2 * left.size(), 0);
    py.assign(2 * left.size(), 0);
    s.set_force_hook([this] { traction(); });
    record();
  }

  std::size_t idx(std::int32_t id) const { return std::size_t(m->index_of_id[std::size_t(id)]); }
  void position(std::int32_t id, double& x, double& y) const {
    const auto sv = m->state();
    const std::size_t i = idx(id);
    x = m->x0[i] + double(sv.ux[i]);
    y = m->y0[i] + double(sv.uy[i]);
  }

  /// The force hook: the traction of this step (time t_n) on both faces.
  void traction() {
    const double sig = sigma3_at(sol->time());
    const force_view<Real> f = m->forces();
    const std::size_t N = left.size();
    for (int side = 0; side < 2; ++side) {
      const std::vector<std::int32_t>& face = side == 0 ? left : right;
      const std::size_t o = std::size_t(side) * N;
      for (std::size_t k = 0; k < N; ++k) position(face[k], px[o + k], py[o + k]);
      for (std::size_t k = 0; k < N; ++k) {
        const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == N ? k : k + 1;
        const double sc = (k == 0 || k + 1 == N) ? 1.0 : 0.5;
        const double tx = sc * (px[o + b] - px[o + a]), ty = sc * (py[o + b] - py[o + a]);
        // outward normal times the tributary length: T turned by -90 degrees
        // on the right face (up -> +x), +90 on the left (up -> -x)
        const double nx = side == 0 ? -ty : ty, ny = side == 0 ? tx : -tx;
        fx[o + k] = -sig * nx;
        fy[o + k] = -sig * ny;
        const std::size_t i = idx(face[k]);
        f.fx[i] += Real(fx[o + k]);
        f.fy[i] += Real(fy[o + k]);
      }
    }
  }

  double platen_force(const std::vector<std::int32_t>& ids) const {
    const force_view<Real> f = const_cast<model<Real>*>(m)->forces();
    double s = 0;
    for (std::int32_t id : ids) s += double(f.fy[idx(id)]);
    return s;
  }

  /// After a step (the state at t_{n+1}): the work of the step, the top
  /// platen's displacement, a sample.
  void after_step() {
    const double t = sol->time(), t0 = t - sol->dt();
    // the work on the specimen: the traction at t_n over the step's
    // displacement, and the platen's force at t_n over its displacement
    const std::size_t N = left.size();
    for (int side = 0; side < 2; ++side) {
      const std::vector<std::int32_t>& face = side == 0 ? left : right;
      for (std::size_t k = 0; k < N; ++k) {
        double x, y;
        position(face[k], x, y);
        const std::size_t o = std::size_t(side) * N + k;
        work += fx[o] * (x - px[o]) + fy[o] * (y - py[o]);
      }
    }
    work += platen_force(top) * (platen_u(t) - platen_u(t0));
    const double u = platen_u(t), v = platen_v(t);
    for (std::int32_t id : top) {
      const std::size_t i = idx(id);
      m->set_displacement(i, 0, -u, 0);
      m->vx[i] = Real(0);
      m->vy[i] = Real(-v);
    }
    if (sol->steps() % every == 0) record();
  }

  void record() {
    const double t = sol->time();
    const std::size_t N = left.size();
    double wsum = 0;
    for (std::size_t k = 0; k < N; ++k) {
      double xl, yl, xr, yr;
      position(left[k], xl, yl);
      position(right[k], xr, yr);
      wsum += xr - xl + D;
    }
    const double w = wsum / double(N), u = platen_u(t), H = H0 - u;
    row r;
    r.t = t;
    r.eps_a = axial_u(t) / H0;
    r.eps_v = 1 - H * w / (H0 * W0);
    if (t <= bx.confine_s) area_shear = H * w;
    r.eps_v_shear = t <= bx.confine_s ? 0 : 1 - H * w / area_shear;
    r.width = w;
    r.height = H;
    // before the first step the forces are not yet computed
    r.sigma1 = sol->steps() ? platen_force(top) / w : 0;
    r.sigma1_bottom = sol->steps() ? -platen_force(bottom) / w : 0;
    r.sigma3 = sigma3_at(t);
    r.kinetic = sol->kinetic_energy();
    r.work = work;
    r.broken = sol->stats().broken;
    // the inner block's mean virial stress (the pressures of the current state first)
    failure_pressure_pass<Real>(kernels, sol->bond_neighbours(), sol->bonds(), m->material_data(),
                                m->state(), m->coeffs(), m->p.data(), 0, m->stride);
    vxx.resize(m->n);
    vyy.resize(m->n);
    vxy.resize(m->n);
    sol->virial_stress(vxx.data(), vyy.data(), vxy.data());
    double sx = 0, sy = 0;
    for (std::int32_t id : inner) {
      sx -= vxx[idx(id)];  // virial: tension positive
      sy -= vyy[idx(id)];
    }
    r.inner_sxx = inner.empty() ? 0 : sx / double(inner.size());
    r.inner_syy = inner.empty() ? 0 : sy / double(inner.size());
    rows.push_back(r);
    if (t > bx.confine_s) {
      const double q = r.sigma1 - r.sigma3;
      q_max = std::max(q_max, q);
      if (bx.peak_drop > 0 && q_max > 0 && q < (1 - bx.peak_drop) * q_max) done = true;
    }
  }

  /// The test's figures from the samples.
  biaxial_result result() const {
    biaxial_result b;
    b.enabled = true;
    b.sigma3 = bx.confining;
    b.samples = rows.size();
    for (const row& r : rows) {
      if (r.t <= bx.confine_s) {  // the state the confining stage leaves
        b.confined_sigma1 = r.sigma1;
        b.confined_sigma1_bottom = r.sigma1_bottom;
        b.confined_inner_sxx = r.inner_sxx;
        b.confined_inner_syy = r.inner_syy;
        b.confined_volumetric_strain = r.eps_v;
        b.confined_kinetic_over_work = r.work > 0 ? r.kinetic / r.work : 0;
        continue;
      }
      const double q = r.sigma1 - r.sigma3;
      if (q > b.q_peak) {
        b.q_peak = q;
        b.strain_at_peak = r.eps_a;
      }
      if (r.work > 0) b.max_kinetic_over_work = std::max(b.max_kinetic_over_work, r.kinetic / r.work);
    }
    for (const row& r : rows)
      if (r.t > bx.confine_s && r.eps_a <= b.strain_at_peak && r.work > 0)
        b.max_kinetic_over_work_to_peak = std::max(b.max_kinetic_over_work_to_peak, r.kinetic / r.work);
    // the initial slope: least squares of sigma1 against eps_a after the
    // velocity ramp (its transient) up to q = 0.4 q_peak
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const row& r : rows) {
      const double q = r.sigma1 - r.sigma3;
      if (r.t < bx.confine_s + bx.ramp_s || q > 0.4 * b.q_peak) continue;
      if (r.eps_a > b.strain_at_peak) break;
      n += 1;
      sx += r.eps_a;
      sy += r.sigma1;
      sxx += r.eps_a * r.eps_a;
      sxy += r.eps_a * r.sigma1;
    }
    if (n >= 2 && sxx * n - sx * sx > 0) b.initial_modulus = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return b;
  }

  void write_csv(const std::filesystem::path& file) const {
    std::ofstream o(file);
    if (!o) throw std::runtime_error(file.string() + ": cannot be written");
    o << "t_s,axial_strain,volumetric_strain,volumetric_strain_shear,sigma1_Pa,sigma1_bottom_Pa,sigma3_Pa,q_Pa,width_m,"
         "height_m,kinetic_J_per_m,work_J_per_m,kinetic_over_work,broken_bonds,inner_sxx_Pa,inner_syy_Pa\n";
    char buf[512];
    for (const row& r : rows) {
      std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%lld,%.9g,%.9g\n",
                    r.t, r.eps_a, r.eps_v, r.eps_v_shear, r.sigma1, r.sigma1_bottom, r.sigma3, r.sigma1 - r.sigma3,
                    r.width, r.height, r.kinetic, r.work, r.work > 0 ? r.kinetic / r.work : 0.0,
                    (long long)r.broken, r.inner_sxx, r.inner_syy);
      o << buf;
    }
    if (!o) throw std::runtime_error(file.string() + ": write failed");
  }
};

}  // namespace mpsquake::detail
