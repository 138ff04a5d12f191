// bench/alt/fused.cpp: set-up and orchestration of the fused prototype.
#include "fused.hpp"

#include <stdexcept>

#include <mpsquake/aligned_vector.hpp>

#include "fused_table.hpp"

namespace mpsbench {

using namespace mpsquake;

struct fused_solver::data {
  detail::fused_table kt{};
  fused_options opt;
  avector<std::int32_t> j32;
  avector<double> kn, gx, gy, fex, fey, tqe;
  avector<double> packed[2];
  detail::fused_view view(const model<double>& m) {
    detail::fused_view v;
    v.stride = m.stride;
    v.slots = m.slots;
    v.j = m.nbr.data();
    v.j32 = j32.data();
    v.r0x = m.r0x.data();
    v.r0y = m.r0y.data();
    v.inv_r0 = m.inv_r0.data();
    v.kn = kn.data();
    v.gx = gx.data();
    v.gy = gy.data();
    v.packed = packed[m.cur].data();
    v.packed_out = packed[m.cur ^ 1].data();
    v.fex = fex.data();
    v.fey = fey.data();
    v.tqe = tqe.data();
    return v;
  }
};

bool fused_solver::supported(isa which, fused_options o) noexcept {
  if (!isa_available(which)) return false;
  if (which == isa::avx512) return true;
  return which == isa::avx2 && !o.packed && !o.i32;
}

fused_solver::fused_solver(model<double>& m, double dt, executor& ex, isa which, fused_options o)
    : m_(m), dt_(dt), ex_(ex), d_(std::make_unique<data>()) {
  if (m.tiled) throw std::invalid_argument("prototype: tiled models (holes) are not supported");
  if (!supported(which, o)) throw std::invalid_argument("fused_solver: variant not available");
  const unsigned bits = (o.kn_slot ? 1u : 0u) | (o.packed ? 2u : 0u) | (o.i32 ? 4u : 0u);
  d_->kt = which == isa::avx512 ? detail::avx512_fused_table(bits) : detail::avx2_fused_table(bits);
  d_->opt = o;
  const std::size_t S = m.stride, T = S * std::size_t(m.slots);
  d_->j32.resize(T);
  for (std::size_t k = 0; k < T; ++k) d_->j32[k] = std::int32_t(m.nbr[k]);
  d_->kn.assign(T, 0);
  const auto pc = m.coeffs();
  for (int k = 0; k < m.slots; ++k)
    for (std::size_t i = 0; i < S; ++i) {
      const std::size_t off = std::size_t(k) * S + i, j = std::size_t(m.nbr[off]);
      const double inv = m.inv_r0[off];
      const double w0 = pc.re * inv - 1.0;
      const double w = w0 > 0 ? w0 : 0;
      d_->kn[off] = ((pc.k_normal * ((m.mu[i] + m.mu[j]) * 0.5)) * w) * (inv * inv);
    }
  d_->gx.assign(T, 0);
  d_->gy.assign(T, 0);
  d_->fex.assign(S, 0);
  d_->fey.assign(S, 0);
  d_->tqe.assign(S, 0);
  for (auto& pk : d_->packed) {
    pk.assign(4 * S, 0);
    const int c = m.cur;
    for (std::size_t i = 0; i < S; ++i) {
      pk[4 * i] = m.ux[c][i];
      pk[4 * i + 1] = m.uy[c][i];
      pk[4 * i + 2] = m.qs[c][i];
      pk[4 * i + 3] = m.qc[c][i];
    }
  }
}

fused_solver::~fused_solver() = default;

void fused_solver::step() {
  const auto v = d_->view(m_);
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  double* p = m_.p.data();
  const auto& kt = d_->kt;
  const double dt = dt_;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pass_a(v, mv, sv, pc, p, b, e); });
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pass_b(v, mv, sv, pc, p, vv, out, dt, b, e); });
  m_.swap_state();
}

void fused_solver::evaluate() {
  const auto v = d_->view(m_);
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto fv = m_.forces();
  double* p = m_.p.data();
  const auto& kt = d_->kt;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pass_a(v, mv, sv, pc, p, b, e); });
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) { kt.pass_b_eval(v, p, fv, b, e); });
}

}  // namespace mpsbench
