// kernels/verification/verification_lattice.cpp: the plane-wave eigenfrequency of the
// linearised discrete lattice, an independent check of measure_plane_wave
// (which mode it measured, and how much of its error is the lattice's own
// dispersion rather than the time integration).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpsquake/verification.hpp"

namespace mpsquake {

namespace {
// The same box as measure_plane_wave (kernels/verification/verification.cpp): ppw particles per
// wavelength, the wavelength repeated until the period is >= 3 re, periodic
// in both directions.
template <class Real>
model<Real> plane_wave_box(const material& mat, int ppw, const wave_options& o) {
  const int ny = int(std::ceil(3 * o.re_over_D)) + 1;
  const int reps = int(std::ceil(3 * o.re_over_D / ppw));
  const int nx = ppw * std::max(reps, 1);
  lattice_spec s;
  s.D = o.D;
  s.re_over_D = o.re_over_D;
  s.domain = polygon::rectangle(0, 0, nx * o.D, ny * o.D);
  s.materials = {mat};
  s.period_x = nx * o.D;
  s.period_y = ny * o.D;
  return build_lattice<Real>(s);
}

// Restoring accelerations (a_x, a_y, alpha) of the current state of m.
template <class Real>
void accelerations(model<Real>& m, isa k, std::vector<double>& ax, std::vector<double>& ay,
                   std::vector<double>& al) {
  const auto nv = m.neighbours();
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  pressure_pass<Real>(k, nv, mv, sv, pc, m.p.data(), 0, m.stride);
  force_pass<Real>(k, nv, mv, sv, pc, m.p.data(), m.forces(), 0, m.stride);
  ax.assign(m.n, 0);
  ay.assign(m.n, 0);
  al.assign(m.n, 0);
  for (std::size_t i = 0; i < m.n; ++i) {
    ax[i] = double(m.fx[i]) * double(m.inv_m[i]);
    ay[i] = double(m.fy[i]) * double(m.inv_m[i]);
    al[i] = double(m.tq[i]) * double(m.inv_i[i]);
  }
}
}  // namespace

template <class Real>
double lattice_plane_wave_speed(const material& mat, wave_kind kind, int ppw,
                                const wave_options& o, double dt) {
  if (ppw < 2) throw std::invalid_argument("particles per wavelength: expected >= 2");
  model<Real> m = plane_wave_box<Real>(mat, ppw, o);
  const double k = 2 * std::numbers::pi / (ppw * o.D);
  std::vector<double> sn(m.n), cs(m.n);
  double ss = 0, cc = 0;
  for (std::size_t i = 0; i < m.n; ++i) {
    sn[i] = std::sin(k * m.x0[i]);
    cs[i] = std::cos(k * m.x0[i]);
    ss += sn[i] * sn[i];
    cc += cs[i] * cs[i];
  }
  // small amplitudes: linear response, far above the rounding of the kernels
  const double eu = 1e-6 * o.D, et = 1e-6;
  std::vector<double> ax, ay, al;
  auto proj = [&](const std::vector<double>& a, const std::vector<double>& f, double ff) {
    double s = 0;
    for (std::size_t i = 0; i < m.n; ++i) s += a[i] * f[i];
    return s / ff;
  };
  auto zero = [&] {
    for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, 0, 0, 0);
  };
  double w2 = 0;
  if (kind == wave_kind::p) {
    zero();
    for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, eu * sn[i], 0, 0);
    accelerations(m, o.kernels, ax, ay, al);
    w2 = -proj(ax, sn, ss) / eu;
  } else {
    // q'' = -A q for q = (u_y amplitude of sin kx, theta amplitude of cos kx)
    double A[2][2];
    zero();
    for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, 0, eu * sn[i], 0);
    accelerations(m, o.kernels, ax, ay, al);
    A[0][0] = -proj(ay, sn, ss) / eu;
    A[1][0] = -proj(al, cs, cc) / eu;
    zero();
    for (std::size_t i = 0; i < m.n; ++i) m.set_displacement(i, 0, 0, et * cs[i]);
    accelerations(m, o.kernels, ax, ay, al);
    A[0][1] = -proj(ay, sn, ss) / et;
    A[1][1] = -proj(al, cs, cc) / et;
    const double tr = A[0][0] + A[1][1];
    const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    w2 = 0.5 * (tr - std::sqrt(std::max(tr * tr - 4 * det, 0.0)));  // the acoustic root
  }
  if (!(w2 > 0)) throw std::runtime_error("lattice_plane_wave_speed: mode not oscillatory");
  double w = std::sqrt(w2);
  if (dt > 0) {
    const double arg = w * dt / 2;
    if (arg >= 1) throw std::runtime_error("lattice_plane_wave_speed: dt beyond the mode's limit");
    w = 2 / dt * std::asin(arg);
  }
  return w / k;
}

template double lattice_plane_wave_speed<float>(const material&, wave_kind, int,
                                                const wave_options&, double);
template double lattice_plane_wave_speed<double>(const material&, wave_kind, int,
                                                 const wave_options&, double);

}  // namespace mpsquake
