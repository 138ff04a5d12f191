// bench/alt/layout.cpp: set-up and orchestration of the layout prototype.
#include "layout.hpp"

#include <stdexcept>

#include <mpsquake/aligned_vector.hpp>

#include "layout_table.hpp"

namespace mpsbench {

using namespace mpsquake;

struct layout_solver::data {
  detail::layout_table kt{};
  avector<std::int64_t> j;
  avector<double> r0x, r0y, inv_r0, kn, gx, gy, fex, fey, tqe;
  avector<double> packed[2];
  detail::layout_view view(const model<double>& m, bool blocked) {
    detail::layout_view v;
    v.stride = m.stride;
    v.slots = m.slots;
    v.blocked = blocked;
    if (blocked) {
      v.j = j.data();
      v.r0x = r0x.data();
      v.r0y = r0y.data();
      v.inv_r0 = inv_r0.data();
    } else {
      v.j = m.nbr.data();
      v.r0x = m.r0x.data();
      v.r0y = m.r0y.data();
      v.inv_r0 = m.inv_r0.data();
    }
    v.kn = kn.data();
    v.packed = packed[m.cur].data();
    v.packed_out = packed[m.cur ^ 1].data();
    v.gx = gx.data();
    v.gy = gy.data();
    v.fex = fex.data();
    v.fey = fey.data();
    v.tqe = tqe.data();
    return v;
  }
};

bool layout_solver::supported(isa which, layout_options o) noexcept {
  if (!(which == isa::avx2 || which == isa::avx512) || !isa_available(which)) return false;
  if (o.fused && !o.blocked) return false;
  if (o.prefetch > 0 && o.blocked) return false;
  if (!o.fused && (o.packed || o.recip || !o.kn)) return false;
  if (o.packed && which != isa::avx512) return false;
  if (o.fused && !o.kn && !o.recip) return false;  // not instantiated
  return true;
}

layout_solver::layout_solver(model<double>& m, double dt, executor& ex, isa which, layout_options o)
    : m_(m), dt_(dt), ex_(ex), opt_(o), d_(std::make_unique<data>()) {
  if (m.tiled) throw std::invalid_argument("prototype: tiled models (holes) are not supported");
  if (!supported(which, o)) throw std::invalid_argument("layout_solver: variant not available");
  if (m.stride % 16) throw std::invalid_argument("layout_solver: stride must be a multiple of 16");
  int variant = o.fused ? 3 : o.blocked ? 2 : o.prefetch > 0 ? 1 : 0;
  if (o.fused) {
    if (o.packed)
      variant = !o.kn ? 8 : o.recip ? 7 : 6;
    else
      variant = !o.kn ? 5 : o.recip ? 4 : 3;
  }
  d_->kt = which == isa::avx512 ? detail::avx512_layout_table(variant, o.prefetch)
                                : detail::avx2_layout_table(variant, o.prefetch);
  const std::size_t S = m.stride, K = std::size_t(m.slots), T = S * K;
  const auto pc = m.coeffs();
  auto boff = [&](std::size_t k, std::size_t i) { return (i / 16) * 16 * K + 16 * k + i % 16; };
  d_->j.resize(T);
  d_->r0x.resize(T);
  d_->r0y.resize(T);
  d_->inv_r0.resize(T);
  d_->kn.assign(T, 0);
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t i = 0; i < S; ++i) {
      const std::size_t src = k * S + i, dst = o.blocked ? boff(k, i) : src;
      d_->j[dst] = m.nbr[src];
      d_->r0x[dst] = m.r0x[src];
      d_->r0y[dst] = m.r0y[src];
      d_->inv_r0[dst] = m.inv_r0[src];
      const double inv = m.inv_r0[src];
      const double w0 = pc.re * inv - 1.0;
      const double w = w0 > 0 ? w0 : 0;
      const std::size_t jj = std::size_t(m.nbr[src]);
      d_->kn[dst] = ((pc.k_normal * ((m.mu[i] + m.mu[jj]) * 0.5)) * w) * (inv * inv);
    }
  d_->gx.assign(T, 0);
  d_->gy.assign(T, 0);
  d_->fex.assign(S, 0);
  d_->fey.assign(S, 0);
  d_->tqe.assign(S, 0);
  for (auto& pk : d_->packed) {
    pk.assign(o.packed ? 4 * S : 0, 0);
    if (!o.packed) continue;
    for (std::size_t i = 0; i < S; ++i) {
      pk[4 * i] = m.ux[m.cur][i];
      pk[4 * i + 1] = m.uy[m.cur][i];
      pk[4 * i + 2] = m.qs[m.cur][i];
      pk[4 * i + 3] = m.qc[m.cur][i];
    }
  }
}

layout_solver::~layout_solver() = default;

void layout_solver::step() {
  const auto v = d_->view(m_, opt_.blocked);
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  double* p = m_.p.data();
  const auto& kt = d_->kt;
  const double dt = dt_;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pressure(v, mv, sv, pc, p, b, e); });
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.force_integrate(v, mv, sv, pc, p, vv, out, dt, b, e); });
  m_.swap_state();
}

void layout_solver::evaluate() {
  const auto v = d_->view(m_, opt_.blocked);
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto fv = m_.forces();
  double* p = m_.p.data();
  const auto& kt = d_->kt;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pressure(v, mv, sv, pc, p, b, e); });
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.force(v, mv, sv, pc, p, fv, b, e); });
}

}  // namespace mpsbench
