// tests/kernels/kt_common.hpp: shared fixtures of the kernel tests (bodies,
// random states, kernel drivers, ulp arithmetic, round-off scales).
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/kernels.hpp"
#include "mpsquake/model.hpp"

namespace kt {
using namespace mpsquake;

// ------------------------------------------------------------ materials
/// rho = 2039 kg/m3, mu = 100 MPa, nu = 0.30 (Vs = 221 m/s).
inline material soft() { return material::from_engineering("soft", 20, 100, 0.30); }
/// rho = 2446 kg/m3, mu = 400 MPa, nu = 0.35.
inline material stiff() { return material::from_engineering("stiff", 24, 400, 0.35); }

// --------------------------------------------------------------- bodies
/// A non-convex heptagon (reflex vertex at (10, 7) D) with a triangular
/// region of the stiff material: about 200 particles, not a multiple of 16.
inline lattice_spec irregular_spec(double re_over_D, double D = 1.0) {
  lattice_spec s;
  s.D = D;
  s.re_over_D = re_over_D;
  s.domain.vertices = {{0, 0},           {17 * D, 0},       {17 * D, 7 * D}, {10 * D, 7 * D},
                       {10 * D, 13 * D}, {5 * D, 15.5 * D}, {0, 11 * D}};
  s.materials = {soft(), stiff()};
  s.regions = {{polygon{{{-1 * D, -1 * D}, {9.3 * D, -1 * D}, {-1 * D, 9.3 * D}}}, 1}};
  return s;
}

inline lattice_spec rectangle_spec(int nx, int ny, double re_over_D, double D = 1.0,
                                   material mat = soft()) {
  lattice_spec s;
  s.D = D;
  s.re_over_D = re_over_D;
  s.domain = polygon::rectangle(0, 0, nx * D, ny * D);
  s.materials = {std::move(mat)};
  return s;
}

// ---------------------------------------------------------- random state
struct state_opts {
  double du = 0.05;           ///< displacement amplitude / D
  double dth = 0.1;           ///< small rotation amplitude (rad)
  double large_fraction = 0;  ///< fraction of particles with a rotation in [-th_large, th_large]
  double th_large = 3.0;
  double v = 0;               ///< velocity amplitude (m/s)
  double om = 0;              ///< angular velocity amplitude (rad/s)
};

template <class Real>
void randomize(model<Real>& m, std::mt19937_64& rng, const state_opts& o) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    const double ux = o.du * m.D * U(rng), uy = o.du * m.D * U(rng);
    const double th = P(rng) < o.large_fraction ? o.th_large * U(rng) : o.dth * U(rng);
    m.set_displacement(i, ux, uy, th);
    m.vx[i] = Real(o.v * U(rng));
    m.vy[i] = Real(o.v * U(rng));
    m.om[i] = Real(o.om * U(rng));
  }
}

// ------------------------------------------------------- neighbour layouts
/// The two layouts of a model's neighbour table (views.hpp): the one the
/// model uses (lattice layout for a lattice body) and the general one.
enum class layout { model_default, general };
inline const char* layout_name(layout l) { return l == layout::general ? "general" : "default"; }

template <class Real>
neighbour_view<Real> view_of(const model<Real>& m, layout l) {
  return l == layout::general ? m.neighbours_general() : m.neighbours();
}

/// Number of real bonds of particle i (slots that do not point at i).
template <class Real>
int real_slots(const model<Real>& m, std::size_t i) {
  int c = 0;
  for (int k = 0; k < m.slots; ++k) c += std::size_t(m.nbr[m.slot(k, i)]) != i;
  return c;
}

// ------------------------------------------------------- kernel drivers
template <class Real>
void pressure_full(model<Real>& m, isa k) {
  pressure_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), m.p.data(), 0,
                      m.stride);
}

/// Pressure pass into m.p, then force pass into m.fx, fy, tq (whole range).
template <class Real>
void forces_full(model<Real>& m, isa k) {
  pressure_full(m, k);
  force_pass<Real>(k, m.neighbours(), m.material_data(), m.state(), m.coeffs(), m.p.data(),
                   m.forces(), 0, m.stride);
}

/// One leapfrog step through the public kernels (no dt check: the stability
/// tests need steps above the limit).
/// (pressure, force into m.fx, fy, tq, integrate: bitwise the fused
/// force-integrate kernel this used before issue 13 removed it).
template <class Real>
void raw_step(model<Real>& m, isa k, Real dt) {
  forces_full(m, k);
  integrate_pass<Real>(k, m.material_data(), m.state(), m.forces(), m.velocities(), m.next_state(),
                       step_params<Real>{dt}, 0, m.stride);
  m.swap_state();
}

// ------------------------------------------------------ floating point
template <class Real>
using uint_of = std::conditional_t<sizeof(Real) == 8, std::uint64_t, std::uint32_t>;

template <class Real>
bool same_bits(Real a, Real b) {
  return std::bit_cast<uint_of<Real>>(a) == std::bit_cast<uint_of<Real>>(b);
}

/// Distance in units in the last place (+0 and -0 are 0 apart; NaN: huge).
template <class Real>
std::int64_t ulp_diff(Real a, Real b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::int64_t>::max();
  if (a == b) return 0;
  using S = std::conditional_t<sizeof(Real) == 8, std::int64_t, std::int32_t>;
  auto ord = [](Real x) -> long double {
    const S s = std::bit_cast<S>(x);
    return s < 0 ? (long double)std::numeric_limits<S>::min() - (long double)s : (long double)s;
  };
  const long double d = std::abs(ord(a) - ord(b));
  return d > 9e18L ? std::numeric_limits<std::int64_t>::max() : std::int64_t(d);
}

template <class Real>
constexpr double eps() {
  return double(std::numeric_limits<Real>::epsilon());
}

// ------------------------------------- the bond terms, in double, for scales
/// The quantities of one bond evaluated in double from the stored state
/// (quarter-angle formulas as the kernels): magnitudes for round-off scales,
/// and a double-precision reference.
struct bond_d {
  std::size_t j = 0;
  double dux = 0, duy = 0, r0x = 0, r0y = 0, h = 0, sn = 0;
  double ex = 0, ey = 0, rx = 0, ry = 0, rr = 0, w = 0, inv_r0 = 0, c = 0;
  double kn = 0;  ///< K_ij
  double kp = 0;  ///< pressure coefficient of the force (needs p)
  /// Sum of |building blocks| of u_ij: |du| + (|h| + |sn|) |r0| (componentwise).
  double emag = 0;
  /// Sum of |building blocks| of r_ij: |r0| + |du|.
  double rmag = 0;
};

template <class Real>
bond_d bond_at(const model<Real>& m, std::size_t i, int k, const Real* p = nullptr) {
  const auto s = m.state();
  const auto pc = m.coeffs();
  const std::size_t off = m.slot(k, i);
  bond_d b;
  b.j = std::size_t(m.nbr[off]);
  const std::size_t j = b.j;
  b.dux = double(s.ux[j]) - double(s.ux[i]);
  b.duy = double(s.uy[j]) - double(s.uy[i]);
  const double sig = double(s.qs[i]) * s.qc[j] + double(s.qc[i]) * s.qs[j];
  const double gam = double(s.qc[i]) * s.qc[j] - double(s.qs[i]) * s.qs[j];
  b.h = 2 * sig * sig;
  b.sn = 2 * sig * gam;
  b.r0x = m.r0x[off];
  b.r0y = m.r0y[off];
  b.rx = b.r0x + b.dux;
  b.ry = b.r0y + b.duy;
  b.ex = b.dux + b.h * b.r0x + b.sn * b.r0y;
  b.ey = b.duy - b.sn * b.r0x + b.h * b.r0y;
  b.rr = b.rx * b.rx + b.ry * b.ry;
  b.inv_r0 = m.inv_r0[off];
  b.w = j == i ? 0.0 : std::max(double(pc.re) * b.inv_r0 - 1, 0.0);  // self slot: no bond
  b.c = (b.ex * b.rx + b.ey * b.ry) / std::sqrt(b.rr);
  const double mub = 0.5 * (double(m.mu[i]) + double(m.mu[j]));
  b.kn = double(pc.k_normal) * mub * b.w * b.inv_r0 * b.inv_r0;
  if (p) b.kp = double(pc.k_pressure_force) * b.w * (double(p[i]) + double(p[j])) / b.rr;
  const double du = std::abs(b.dux) + std::abs(b.duy), r0 = std::abs(b.r0x) + std::abs(b.r0y);
  b.emag = du + (std::abs(b.h) + std::abs(b.sn)) * r0;
  b.rmag = du + r0;
  return b;
}

/// Round-off scales of particle i: sums of |terms| of p, f and torque.
struct scales {
  double p = 0, f = 0, t = 0;
};

/// `with_u`: add |u_i| + |u_j| to every bond's magnitude (for comparisons
/// whose inputs were themselves rounded, e.g. u = R X - X stored in Real).
template <class Real>
scales scales_at(const model<Real>& m, std::size_t i, const Real* p, bool with_u = false) {
  const auto s = m.state();
  const auto pc = m.coeffs();
  scales r;
  double pacc = 0;
  for (int k = 0; k < m.slots; ++k) {
    const bond_d b = bond_at(m, i, k, p);
    double em = b.emag;
    if (with_u)  // |u| rounded to Real: du carries eps (|u_i| + |u_j|)
      em += std::abs(double(s.ux[i])) + std::abs(double(s.uy[i])) + std::abs(double(s.ux[b.j])) +
            std::abs(double(s.uy[b.j]));
    pacc += b.w * b.inv_r0 * em;
    r.f += std::abs(b.kn) * em + std::abs(b.kp) * b.rmag;
    r.t += 0.5 * std::abs(b.kn) * b.rmag * em;
  }
  r.p = std::abs(double(m.lam[i]) * double(pc.k_pressure)) * pacc;
  return r;
}

/// K D of the stiffest nearest-neighbour bond: a natural force scale (N/m).
template <class Real>
double force_unit(const model<Real>& m) {
  double mu = 0;
  for (const auto& mt : m.materials) mu = std::max(mu, mt.mu);
  const auto pc = m.coeffs();
  return double(pc.k_normal) * mu * (m.re / m.D - 1) / m.D;
}

template <class T>
std::string fmt(const char* f, T v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace kt
