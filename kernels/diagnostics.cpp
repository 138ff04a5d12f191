// kernels/diagnostics.cpp: momentum, energy, virial stress, state hash (all
// accumulated in double, serially, in index order: reproducible).
#include "mpsquake/diagnostics.hpp"

#include <cmath>
#include <cstring>

#include "pair_terms.hpp"

namespace mpsquake {

namespace {
struct bond_d {
  double ex, ey, rx, ry, w, inv_r0;
  double f = 1, a = 1, aj = 1;  // surface correction (model::bond_factor, ...)
};
template <class Real>
bond_d bond_at(const model<Real>& m, std::size_t i, int k) {
  const auto s = m.state();
  const std::size_t off = m.slot(k, i);
  const std::size_t j = std::size_t(m.nbr[off]);
  const double dux = double(s.ux[j]) - double(s.ux[i]);
  const double duy = double(s.uy[j]) - double(s.uy[i]);
  const double r0x = m.r0x[off], r0y = m.r0y[off];
  bond_d b;
  b.rx = r0x + dux;
  b.ry = r0y + duy;
  const detail::bond_rotation<double> q = detail::rotation_of<double>(
      double(s.qs[i]), double(s.qc[i]), double(s.qs[j]), double(s.qc[j]));
  detail::strain_of(dux, duy, r0x, r0y, q, b.ex, b.ey);
  b.inv_r0 = m.inv_r0[off];
  b.w = std::max(m.re * b.inv_r0 - 1, 0.0);
  if (j == i) b.w = 0;  // missing neighbour
  if (!m.bond_factor.empty()) {
    b.f = double(m.bond_factor[off]);
    b.a = double(m.press_factor[off]);
    b.aj = double(m.press_factor_j[off]);
  }
  return b;
}
}  // namespace

template <class Real>
momentum total_momentum(const model<Real>& m) {
  momentum r;
  const auto s = m.state();
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.inv_m[i] == 0) continue;
    const double mass = 1 / double(m.inv_m[i]);
    const double I = 1 / double(m.inv_i[i]);
    const double x = m.x0[i] + double(s.ux[i]), y = m.y0[i] + double(s.uy[i]);
    r.px += mass * double(m.vx[i]);
    r.py += mass * double(m.vy[i]);
    r.lz += mass * (x * double(m.vy[i]) - y * double(m.vx[i])) + I * double(m.om[i]);
  }
  return r;
}

template <class Real>
energy total_energy(const model<Real>& m, const Real* vx, const Real* vy, const Real* om) {
  energy e;
  const auto pc = m.coeffs();
  const double V = m.D * m.D;
  const auto s = m.state();
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.inv_m[i] != 0) {
      e.kinetic += 0.5 / double(m.inv_m[i]) * (double(vx[i]) * vx[i] + double(vy[i]) * vy[i]);
      e.kinetic += 0.5 / double(m.inv_i[i]) * double(om[i]) * om[i];
    }
    double acc = 0;
    for (int k = 0; k < m.slots; ++k) {
      const bond_d b = bond_at(m, i, k);
      const std::size_t j = std::size_t(m.nbr[m.slot(k, i)]);
      const double mub = 0.5 * (double(m.mu[i]) + double(m.mu[j]));
      const double K = double(pc.k_normal) * mub * (b.w * b.f) * b.inv_r0 * b.inv_r0;
      e.bond += 0.25 * K * (b.ex * b.ex + b.ey * b.ey);  // each bond is seen twice
      acc += (b.w * b.a) * (b.ex * b.rx + b.ey * b.ry) / std::hypot(b.rx, b.ry) * b.inv_r0;
    }
    (void)s;
    if (m.lam[i] != 0) {  // lambda < 0 (nu < 0) gives a negative term: still the potential
      const double p = -double(m.lam[i]) * (dim / m.n0) * acc;
      e.pressure += V * p * p / (2 * double(m.lam[i]));
    }
  }
  return e;
}

template <class Real>
void virial_stress(const model<Real>& m, double* sxx, double* syy, double* sxy) {
  const auto pc = m.coeffs();
  const double V = m.D * m.D;
  for (std::size_t i = 0; i < m.n; ++i) {
    double a = 0, b2 = 0, c = 0;
    for (int k = 0; k < m.slots; ++k) {
      const bond_d b = bond_at(m, i, k);
      const std::size_t j = std::size_t(m.nbr[m.slot(k, i)]);
      const double mub = 0.5 * (double(m.mu[i]) + double(m.mu[j]));
      const double K = double(pc.k_normal) * mub * (b.w * b.f) * b.inv_r0 * b.inv_r0;
      const double kp = double(pc.k_pressure_force) * b.w * (b.a * double(m.p[i]) + b.aj * double(m.p[j])) /
                        (b.rx * b.rx + b.ry * b.ry);
      const double fx = K * b.ex - kp * b.rx, fy = K * b.ey - kp * b.ry;
      a += b.rx * fx;
      b2 += b.ry * fy;
      c += 0.5 * (b.rx * fy + b.ry * fx);
    }
    sxx[i] = a / (2 * V);
    syy[i] = b2 / (2 * V);
    sxy[i] = c / (2 * V);
  }
}

// A scene with failure: the intact bonds of its bond state (slips are in
// r0) and its contacts, each with the kinematics and the law of the failure
// and contact kernels.
template <class Real>
void virial_stress(const model<Real>& m, const neighbour_view<Real>& nvb,
                   const bond_state_view<Real>& bs, const contact_view<Real>& cv,
                   const Real* tanphi, double* sxx, double* syy, double* sxy) {
  const auto pc = m.coeffs();
  const auto s = m.state();
  const std::size_t S = m.stride;
  const double V = m.D * m.D;
  const double kn0 = double(pc.k_normal), kpf = double(pc.k_pressure_force);
  // the kinematics of a pair with reference separation (sx, sy) and rest
  // vector (r0x, r0y), as the failure and contact kernels compute them
  struct pk {
    double rx, ry, ex, ey, rr;
  };
  auto kin = [&](std::size_t i, std::size_t j, double sx, double sy, double r0x, double r0y) {
    const double dux = double(s.ux[j]) - double(s.ux[i]), duy = double(s.uy[j]) - double(s.uy[i]);
    const detail::bond_rotation<double> q = detail::rotation_of<double>(
        double(s.qs[i]), double(s.qc[i]), double(s.qs[j]), double(s.qc[j]));
    pk b;
    b.rx = sx + dux;
    b.ry = sy + duy;
    detail::strain_of(dux, duy, sx, sy, r0x, r0y, q, b.ex, b.ey);
    b.rr = b.rx * b.rx + b.ry * b.ry;
    return b;
  };
  for (std::size_t i = 0; i < m.n; ++i) {
    double a = 0, b2 = 0, c3 = 0;
    auto add = [&](const pk& b, double fx, double fy) {
      a += b.rx * fx;
      b2 += b.ry * fy;
      c3 += 0.5 * (b.rx * fy + b.ry * fx);
    };
    for (int k = 0; k < m.slots; ++k) {  // intact bonds (slips are in r0)
      const std::size_t o = nvb.at(k, i);
      const double w = double(bs.w[o]);
      if (!(w > 0)) continue;
      const std::size_t j = std::size_t(nvb.j[o]);
      const pk b = kin(i, j, double(bs.sepx[o]), double(bs.sepy[o]), double(bs.r0x[o]),
                       double(bs.r0y[o]));
      const double mub = 0.5 * (double(m.mu[i]) + double(m.mu[j]));
      const double ir0 = double(bs.inv_r0[o]);
      // surface correction: the factors of the slot (nvb.factor, ...)
      const double f = nvb.factor ? double(nvb.factor[o]) : 1.0;
      const double ai = nvb.factor ? double(nvb.pfactor[o]) : 1.0;
      const double aj = nvb.factor ? double(nvb.pfactor_j[o]) : 1.0;
      const double kn = kn0 * mub * (w * f) * ir0 * ir0;
      const double kp = kpf * w * (ai * double(m.p[i]) + aj * double(m.p[j])) / b.rr;
      add(b, kn * b.ex - kp * b.rx, kn * b.ey - kp * b.ry);
    }
    for (std::int32_t q = 0; q < cv.count[i]; ++q) {  // contacts: compression only, capped shear
      const std::size_t o = std::size_t(q) * S + i;
      const std::size_t j = std::size_t(cv.j[o]);
      const pk b = kin(i, j, m.x0[j] - m.x0[i], m.y0[j] - m.y0[i], double(cv.r0x[o]),
                       double(cv.r0y[o]));
      const double len = std::sqrt(b.rr);
      const double c = (b.ex * b.rx + b.ey * b.ry) / len;
      const double cn = c < 0 ? c : 0;
      const double mub = 0.5 * (double(m.mu[i]) + double(m.mu[j]));
      const double nx = b.rx / len, ny = b.ry / len;
      const double usx = b.ex - c * nx, usy = b.ey - c * ny;
      const double ir0 = double(cv.inv_r0[o]);
      const double sig_n = -(2 * mub * cn) * ir0;
      const double tij = 0.5 * (double(tanphi[i]) + double(tanphi[j]));
      const double tau = 2 * mub * std::sqrt(usx * usx + usy * usy) * ir0;
      const double tmax = sig_n * tij;
      double ex = c > 0 ? usx : b.ex, ey = c > 0 ? usy : b.ey;
      if (tau > tmax) {
        const double scale = tmax / tau;
        ex = cn * nx + scale * usx;
        ey = cn * ny + scale * usy;
      }
      const double kn = kn0 * mub * double(cv.w[o]) * ir0 * ir0;
      add(b, kn * ex, kn * ey);
    }
    sxx[i] = a / (2 * V);
    syy[i] = b2 / (2 * V);
    sxy[i] = c3 / (2 * V);
  }
}

template <class Real>
std::uint64_t state_hash(const model<Real>& m) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* p, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < bytes; ++k) {
      h ^= c[k];
      h *= 1099511628211ULL;
    }
  };
  const auto s = m.state();
  for (std::size_t id = 0; id < m.index_of_id.size(); ++id) {
    const std::size_t i = std::size_t(m.index_of_id[id]);
    for (const Real* a : {s.ux, s.uy, s.th, (const Real*)m.vx.data(), (const Real*)m.vy.data(),
                          (const Real*)m.om.data()})
      mix(&a[i], sizeof(Real));
  }
  return h;
}

#define MPSQUAKE_INST(R)                                                               \
  template momentum total_momentum<R>(const model<R>&);                                \
  template energy total_energy<R>(const model<R>&, const R*, const R*, const R*);      \
  template void virial_stress<R>(const model<R>&, double*, double*, double*);          \
  template void virial_stress<R>(const model<R>&, const neighbour_view<R>&,              \
                                 const bond_state_view<R>&, const contact_view<R>&, const R*, \
                                 double*, double*, double*);                             \
  template std::uint64_t state_hash<R>(const model<R>&);
MPSQUAKE_INST(float)
MPSQUAKE_INST(double)
#undef MPSQUAKE_INST

}  // namespace mpsquake
