// bench/alt/halflist_kernels.hpp: the xsimd kernels of the half-list
// prototypes (see halflist.hpp). Included by one TU per instruction set,
// compiled with that set's flags; double precision only.
//
// Per bond (i, j), seen from i, exactly the operations of
// kernels/elastic_scalar.cpp:
//   du = u_j - u_i, sig = a_i b_j + b_i a_j, gam = b_i b_j - a_i a_j,
//   h = 2 sig^2, sn = 2 sig gam, r = r0 + du, e = (du + h r0) + sn J r0,
//   rr = r.r, w = max(re inv_r0 - 1, 0)
//   pressure term  s  = (w c) inv_r0,  c = (e.r) / sqrt(rr)   -> acc_i += s, acc_j += s
//   force          kn = ((k_n mu_ij) w) inv_r0^2, kp = ((k_pf w)(p_i + p_j)) / rr
//                  f  = kn e - kp r                            -> f_i += f, f_j -= f
//                  t  = (kn / 2)(r x e)                        -> t_i += t, t_j += t
// The term seen from j is bitwise the negation (or the same value) of the one
// seen from i, so the sums differ from the full list's only by their order.
#pragma once
#include <cstddef>
#include <cstdint>
#include <xsimd/xsimd.hpp>

#include "sincos.hpp"  // the library integrator's lane-independent sin/cos (kernels/)

#include "halflist_table.hpp"

namespace mpsbench::detail {

using namespace mpsquake;

template <class Arch>
struct alt_simd {
  using B = xsimd::batch<double, Arch>;
  using I = xsimd::batch<std::int64_t, Arch>;
  static constexpr std::size_t W = B::size;

  struct ends {
    B ux, uy, qs, qc;
  };
  struct kin {
    B ex, ey, rx, ry, rr, w, inv_r0;
  };

  static inline ends gather_ends(const state_view<double>& s, const I& k) {
    return {B::gather(s.ux, k), B::gather(s.uy, k), B::gather(s.qs, k), B::gather(s.qc, k)};
  }
  static inline ends load_ends(const state_view<double>& s, std::size_t i) {
    return {B::load_aligned(s.ux + i), B::load_aligned(s.uy + i), B::load_aligned(s.qs + i),
            B::load_aligned(s.qc + i)};
  }

  static inline kin kinematics(const ends& a, const ends& b, const B& r0x, const B& r0y,
                               const B& inv_r0, const B& re) {
    const B two(2.0);
    const B one(1.0);
    kin k;
    const B dux = b.ux - a.ux;
    const B duy = b.uy - a.uy;
    const B sig = a.qs * b.qc + a.qc * b.qs;
    const B gam = a.qc * b.qc - a.qs * b.qs;
    const B h = two * (sig * sig);
    const B sn = two * (sig * gam);
    k.rx = r0x + dux;
    k.ry = r0y + duy;
    k.ex = (dux + h * r0x) + sn * r0y;
    k.ey = (duy - sn * r0x) + h * r0y;
    k.rr = k.rx * k.rx + k.ry * k.ry;
    k.inv_r0 = inv_r0;
    k.w = xsimd::max(re * inv_r0 - one, B(0.0));
    return k;
  }

  static inline B pressure_term(const kin& b) {
    const B c = (b.ex * b.rx + b.ey * b.ry) / xsimd::sqrt(b.rr);
    return (b.w * c) * b.inv_r0;
  }

  // scatter-add v into a[k]; lanes of k must be distinct (or carry +0)
  static inline void scatter_add(double* a, const I& k, const B& v) {
    (B::gather(a, k) + v).scatter(a, k);
  }
  // per-lane fallback for a group with a repeated index
  static inline void scatter_add_serial(double* a, const I& k, const B& v) {
    alignas(64) std::int64_t kk[W];
    alignas(64) double vv[W];
    k.store_aligned(kk);
    v.store_aligned(vv);
    for (std::size_t l = 0; l < W; ++l) a[kk[l]] = a[kk[l]] + vv[l];
  }

  // ------------------------------------------------------------- colouring
  static void col_pressure(const colour_view& cv, const state_view<double>& s,
                           const pair_coeffs<double>& pc, double* acc, std::size_t b,
                           std::size_t e) {
    const B re(pc.re);
    for (std::size_t q = b; q < e; q += W) {
      const I ki = I::load_aligned(cv.i + q);
      const I kj = I::load_aligned(cv.j + q);
      const kin k = kinematics(gather_ends(s, ki), gather_ends(s, kj), B::load_aligned(cv.r0x + q),
                               B::load_aligned(cv.r0y + q), B::load_aligned(cv.inv + q), re);
      const B t = pressure_term(k);
      scatter_add(acc, ki, t);
      scatter_add(acc, kj, t);
    }
  }

  static void col_force(const colour_view& cv, const material_view<double>& mv,
                        const state_view<double>& s, const pair_coeffs<double>& pc,
                        const double* p, const force_view<double>& f, std::size_t b,
                        std::size_t e) {
    const B re(pc.re);
    const B half(0.5);
    const B kn0(pc.k_normal);
    const B kpf(pc.k_pressure_force);
    for (std::size_t q = b; q < e; q += W) {
      const I ki = I::load_aligned(cv.i + q);
      const I kj = I::load_aligned(cv.j + q);
      const kin k = kinematics(gather_ends(s, ki), gather_ends(s, kj), B::load_aligned(cv.r0x + q),
                               B::load_aligned(cv.r0y + q), B::load_aligned(cv.inv + q), re);
      const B mub = (B::gather(mv.mu, ki) + B::gather(mv.mu, kj)) * half;
      const B kn = ((kn0 * mub) * k.w) * (k.inv_r0 * k.inv_r0);
      const B kp = ((kpf * k.w) * (B::gather(p, ki) + B::gather(p, kj))) / k.rr;
      const B fx = kn * k.ex - kp * k.rx;
      const B fy = kn * k.ey - kp * k.ry;
      const B tq = (half * kn) * (k.rx * k.ey - k.ry * k.ex);
      scatter_add(f.fx, ki, fx);
      scatter_add(f.fy, ki, fy);
      scatter_add(f.tq, ki, tq);
      scatter_add(f.fx, kj, -fx);
      scatter_add(f.fy, kj, -fy);
      scatter_add(f.tq, kj, tq);
    }
  }

  // -------------------------------------------------- half table per particle
  static inline kin half_kin(const half_view& hv, const ends& o, const state_view<double>& s,
                             const I& kj, int k, std::size_t off, const B& re) {
    if (hv.lat_r0x) {
      kin bk = kinematics(o, gather_ends(s, kj), B(hv.lat_r0x[k]), B(hv.lat_r0y[k]), B(hv.lat_inv[k]), re);
      const I keep = xsimd::select(kj == I(hv.pad), I(std::int64_t(0)), I(std::int64_t(-1)));
      bk.w = bk.w & xsimd::bitwise_cast<B>(keep);  // missing neighbour: w = 0
      return bk;
    }
    return kinematics(o, gather_ends(s, kj), B::load_aligned(hv.r0x + off), B::load_aligned(hv.r0y + off),
                      B::load_aligned(hv.inv + off), re);
  }

  static void half_pressure(const half_view& hv, const state_view<double>& s,
                            const pair_coeffs<double>& pc, double* buf, std::size_t b,
                            std::size_t e) {
    const B re(pc.re);
    for (std::size_t i = b; i < e; i += W) {
      const ends o = load_ends(s, i);
      B acc(0.0);
      const std::size_t g = i / W;
      for (int k = 0; k < hv.slots; ++k) {
        const std::size_t off = std::size_t(k) * hv.stride + i;
        const I kj = I::load_aligned(hv.j + off);
        const kin bk = half_kin(hv, o, s, kj, k, off, re);
        const B t = pressure_term(bk);
        acc = acc + t;
        if (hv.conflict[std::size_t(k) * hv.groups + g])
          scatter_add_serial(buf, kj, t);
        else
          scatter_add(buf, kj, t);
      }
      (B::load_aligned(buf + i) + acc).store_aligned(buf + i);
    }
  }

  static void half_force(const half_view& hv, const material_view<double>& mv,
                         const state_view<double>& s, const pair_coeffs<double>& pc,
                         const double* p, const force_view<double>& f, std::size_t b,
                         std::size_t e) {
    const B re(pc.re);
    const B half(0.5);
    const B kn0(pc.k_normal);
    const B kpf(pc.k_pressure_force);
    for (std::size_t i = b; i < e; i += W) {
      const ends o = load_ends(s, i);
      const B mui = B::load_aligned(mv.mu + i);
      const B pi = B::load_aligned(p + i);
      B ax(0.0), ay(0.0), at(0.0);
      const std::size_t g = i / W;
      for (int k = 0; k < hv.slots; ++k) {
        const std::size_t off = std::size_t(k) * hv.stride + i;
        const I kj = I::load_aligned(hv.j + off);
        const kin bk = half_kin(hv, o, s, kj, k, off, re);
        const B mub = (mui + B::gather(mv.mu, kj)) * half;
        const B kn = ((kn0 * mub) * bk.w) * (bk.inv_r0 * bk.inv_r0);
        const B kp = ((kpf * bk.w) * (pi + B::gather(p, kj))) / bk.rr;
        const B fx = kn * bk.ex - kp * bk.rx;
        const B fy = kn * bk.ey - kp * bk.ry;
        const B tq = (half * kn) * (bk.rx * bk.ey - bk.ry * bk.ex);
        ax = ax + fx;
        ay = ay + fy;
        at = at + tq;
        if (hv.conflict[std::size_t(k) * hv.groups + g]) {
          scatter_add_serial(f.fx, kj, -fx);
          scatter_add_serial(f.fy, kj, -fy);
          scatter_add_serial(f.tq, kj, tq);
        } else {
          scatter_add(f.fx, kj, -fx);
          scatter_add(f.fy, kj, -fy);
          scatter_add(f.tq, kj, tq);
        }
      }
      (B::load_aligned(f.fx + i) + ax).store_aligned(f.fx + i);
      (B::load_aligned(f.fy + i) + ay).store_aligned(f.fy + i);
      (B::load_aligned(f.tq + i) + at).store_aligned(f.tq + i);
    }
  }

  // ------------------------------------------------ reductions, integration
  static void finalize_p(double* const* bufs, unsigned nb, const double* lam, double kp,
                         double* p, std::size_t b, std::size_t e) {
    const B k(kp);
    const B zero(0.0);
    for (std::size_t i = b; i < e; i += W) {
      B a = B::load_aligned(bufs[0] + i);
      zero.store_aligned(bufs[0] + i);
      for (unsigned q = 1; q < nb; ++q) {
        a = a + B::load_aligned(bufs[q] + i);
        zero.store_aligned(bufs[q] + i);
      }
      (-(B::load_aligned(lam + i) * k) * a).store_aligned(p + i);
    }
  }

  static inline void sum_forces(const force_view<double>* bufs, unsigned nb, std::size_t i, B& fx,
                                B& fy, B& tq) {
    const B zero(0.0);
    fx = B::load_aligned(bufs[0].fx + i);
    fy = B::load_aligned(bufs[0].fy + i);
    tq = B::load_aligned(bufs[0].tq + i);
    zero.store_aligned(bufs[0].fx + i);
    zero.store_aligned(bufs[0].fy + i);
    zero.store_aligned(bufs[0].tq + i);
    for (unsigned q = 1; q < nb; ++q) {
      fx = fx + B::load_aligned(bufs[q].fx + i);
      fy = fy + B::load_aligned(bufs[q].fy + i);
      tq = tq + B::load_aligned(bufs[q].tq + i);
      zero.store_aligned(bufs[q].fx + i);
      zero.store_aligned(bufs[q].fy + i);
      zero.store_aligned(bufs[q].tq + i);
    }
  }

  static void reduce_f(const force_view<double>* bufs, unsigned nb, const force_view<double>& out,
                       std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; i += W) {
      B fx, fy, tq;
      sum_forces(bufs, nb, i, fx, fy, tq);
      fx.store_aligned(out.fx + i);
      fy.store_aligned(out.fy + i);
      tq.store_aligned(out.tq + i);
    }
  }

  // the library's leapfrog (elastic_simd.hpp advance), fed by the buffer sum
  static void integrate(const force_view<double>* bufs, unsigned nb, const material_view<double>& mv,
                        const state_view<double>& s, const velocity_view<double>& v,
                        const state_out<double>& o, double dt_, std::size_t b, std::size_t e) {
    const B dt(dt_);
    const B quarter(0.25);
    for (std::size_t i = b; i < e; i += W) {
      B fx, fy, tq;
      sum_forces(bufs, nb, i, fx, fy, tq);
      const B vx = B::load_aligned(v.vx + i) + dt * (fx * B::load_aligned(mv.inv_m + i));
      const B vy = B::load_aligned(v.vy + i) + dt * (fy * B::load_aligned(mv.inv_m + i));
      const B om = B::load_aligned(v.om + i) + dt * (tq * B::load_aligned(mv.inv_i + i));
      vx.store_aligned(v.vx + i);
      vy.store_aligned(v.vy + i);
      om.store_aligned(v.om + i);
      (B::load_aligned(s.ux + i) + dt * vx).store_aligned(o.ux + i);
      (B::load_aligned(s.uy + i) + dt * vy).store_aligned(o.uy + i);
      const B th = B::load_aligned(s.th + i) + dt * om;
      th.store_aligned(o.th + i);
      B sq, cq;
      mpsquake::detail::sincos_generic<double, B>(
          th * quarter, sq, cq, [](const B& x) { return xsimd::nearbyint(x); },
          [](const auto& cnd, const B& x, const B& y) { return xsimd::select(cnd, x, y); });
      sq.store_aligned(o.qs + i);
      cq.store_aligned(o.qc + i);
    }
  }

  static alt_table table() {
    return {W,           &col_pressure, &col_force, &half_pressure, &half_force,
            &finalize_p, &reduce_f,     &integrate};
  }
};

}  // namespace mpsbench::detail
