// bench/alt/halflist.cpp: set-up (half list, colouring, half table, parts)
// and the step orchestration of the half-list prototypes.
#include "halflist.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "halflist_table.hpp"

namespace mpsbench {

using namespace mpsquake;

std::string alt_name(alt_kind k) {
  switch (k) {
    case alt_kind::colour: return "colour";
    case alt_kind::worker_buffers: return "worker_buffers";
    case alt_kind::worker_buffers_lattice: return "worker_buffers_lattice";
  }
  return "?";
}

bool alt_solver::supported(isa which) noexcept {
  return (which == isa::avx2 || which == isa::avx512) && isa_available(which);
}

struct alt_solver::data {
  detail::alt_table kt{};
  // colouring
  avector<std::int64_t> ci, cj;
  avector<double> cr0x, cr0y, cinv;
  std::vector<std::size_t> seg;  // colour c = bonds [seg[c], seg[c+1])
  // half table
  int hslots = 0;
  std::size_t groups = 0;
  avector<std::int64_t> hj;
  avector<double> hr0x, hr0y, hinv;
  std::vector<std::uint8_t> conflict;
  std::vector<std::size_t> part_b, part_e;
  avector<double> lat_r0x, lat_r0y, lat_inv;  // worker_buffers_lattice
  // buffers (one per part; the colouring uses one)
  std::vector<avector<double>> acc, fx, fy, tq;
  std::vector<double*> accp;
  std::int64_t pad = 0;
  std::vector<force_view<double>> fbuf;

  detail::colour_view cview() const {
    return {ci.data(), cj.data(), cr0x.data(), cr0y.data(), cinv.data()};
  }
  detail::half_view hview(std::size_t stride) const {
    detail::half_view v{stride, hslots, groups, hj.data(), hr0x.data(), hr0y.data(), hinv.data(),
                        conflict.data()};
    if (!lat_r0x.empty()) {
      v.lat_r0x = lat_r0x.data();
      v.lat_r0y = lat_r0y.data();
      v.lat_inv = lat_inv.data();
    }
    v.pad = pad;
    return v;
  }
};

namespace {
struct hbond {
  std::int64_t i, j;
  double r0x, r0y, inv;
};
}  // namespace

alt_solver::alt_solver(model<double>& m, double dt, alt_kind kind, unsigned parts, executor& ex,
                       isa which)
    : m_(m), dt_(dt), kind_(kind), parts_(std::max(1u, parts)), ex_(ex), d_(std::make_unique<data>()) {
  if (!supported(which)) throw std::invalid_argument("alt_solver: needs avx2 or avx512");
  if (m.tiled) throw std::invalid_argument("prototype: tiled models (holes) are not supported");
  if (m.stride <= m.n) throw std::invalid_argument("alt_solver: needs a padding particle (stride > n)");
  d_->kt = which == isa::avx512 ? detail::avx512_alt_table() : detail::avx2_alt_table();
  const std::size_t S = m.stride, W = d_->kt.W;
  const auto pad = std::int64_t(m.n);  // an inert padding particle
  const double pad_inv = (1 / m.re) * (1 - 1e-3);
  d_->pad = pad;

  // every bond once, seen from its lower index (colouring) ...
  // real slots: those not pointing at the particle itself (with the lattice
  // layout slot k is direction k, so they need not be the first nbonds[i])
  std::vector<hbond> bonds;
  for (std::size_t i = 0; i < m.n; ++i)
    for (int k = 0; k < m.slots; ++k) {
      const std::size_t off = std::size_t(k) * S + i;
      const auto j = std::int64_t(m.nbr[off]);
      if (std::size_t(j) > i) bonds.push_back({std::int64_t(i), j, m.r0x[off], m.r0y[off], m.inv_r0[off]});
    }
  st_.bonds = bonds.size();
  if (st_.bonds != m.bond_count()) throw std::logic_error("alt_solver: half list size mismatch");

  if (kind == alt_kind::colour) {
    // greedy edge colouring in the (Morton) bond order
    std::vector<std::uint64_t> used(S, 0);
    std::vector<int> colour(bonds.size());
    int nc = 0;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      const std::uint64_t busy = used[std::size_t(bonds[b].i)] | used[std::size_t(bonds[b].j)];
      const int c = std::countr_one(busy);
      if (c >= 64) throw std::logic_error("alt_solver: more than 64 colours");
      colour[b] = c;
      used[std::size_t(bonds[b].i)] |= 1ULL << c;
      used[std::size_t(bonds[b].j)] |= 1ULL << c;
      nc = std::max(nc, c + 1);
    }
    st_.colours = std::size_t(nc);
    d_->seg.assign(1, 0);
    for (int c = 0; c < nc; ++c) {
      for (std::size_t b = 0; b < bonds.size(); ++b)
        if (colour[b] == c) {
          d_->ci.push_back(bonds[b].i);
          d_->cj.push_back(bonds[b].j);
          d_->cr0x.push_back(bonds[b].r0x);
          d_->cr0y.push_back(bonds[b].r0y);
          d_->cinv.push_back(bonds[b].inv);
        }
      while (d_->ci.size() % max_lanes) {  // inert bonds: pad particle to itself, w = 0
        d_->ci.push_back(pad);
        d_->cj.push_back(pad);
        d_->cr0x.push_back(m.re);
        d_->cr0y.push_back(0);
        d_->cinv.push_back(pad_inv);
      }
      d_->seg.push_back(d_->ci.size());
    }
    st_.padded_bonds = d_->ci.size();
    parts_ = 1;  // one buffer set
  } else {
    // ... and by direction (reference vector in the upper half plane) for the half table
    std::vector<std::vector<hbond>> own(S);
    if (kind == alt_kind::worker_buffers_lattice) {
      // half slot h = the h-th lattice direction of the upper half plane
      if (!m.lattice_layout) throw std::invalid_argument("worker_buffers_lattice: needs a lattice-layout model");
      std::vector<int> dirs;
      for (int k = 0; k < m.slots; ++k) {
        const double rx = m.lat_r0x[std::size_t(k)], ry = m.lat_r0y[std::size_t(k)];
        if (ry > 0 || (ry == 0 && rx > 0)) dirs.push_back(k);
      }
      const std::size_t hs = dirs.size();
      d_->hslots = int(hs);
      d_->groups = S / W;
      d_->hj.assign(hs * S, pad);
      d_->hr0x.assign(hs * S, 0);  // unused in this layout
      d_->hr0y.assign(hs * S, 0);
      d_->hinv.assign(hs * S, 0);
      std::size_t nb = 0;
      for (std::size_t h = 0; h < hs; ++h) {
        const auto k = std::size_t(dirs[h]);
        d_->lat_r0x.push_back(m.lat_r0x[k]);
        d_->lat_r0y.push_back(m.lat_r0y[k]);
        d_->lat_inv.push_back(m.lat_inv_r0[k]);
        for (std::size_t i = 0; i < m.n; ++i) {
          const auto j = std::int64_t(m.nbr[k * S + i]);
          if (std::size_t(j) == i) continue;  // missing neighbour: pad (masked)
          d_->hj[h * S + i] = j;
          ++nb;
        }
      }
      if (nb != st_.bonds) throw std::logic_error("alt_solver: lattice half table size mismatch");
    }
    for (std::size_t i = 0; kind == alt_kind::worker_buffers && i < m.n; ++i)
      for (int k = 0; k < m.slots; ++k) {
        const std::size_t off = std::size_t(k) * S + i;
        if (std::size_t(m.nbr[off]) == i) continue;  // missing neighbour
        const double rx = m.r0x[off], ry = m.r0y[off];
        if (ry > 0 || (ry == 0 && rx > 0))
          own[i].push_back({std::int64_t(i), std::int64_t(m.nbr[off]), rx, ry, m.inv_r0[off]});
      }
    std::size_t hs = std::size_t(d_->hslots);
    for (auto& o : own) {
      std::sort(o.begin(), o.end(), [](const hbond& a, const hbond& b) {
        const double ta = std::atan2(a.r0y, a.r0x), tb = std::atan2(b.r0y, b.r0x);
        if (ta != tb) return ta < tb;
        return a.r0x * a.r0x + a.r0y * a.r0y < b.r0x * b.r0x + b.r0y * b.r0y;
      });
      hs = std::max(hs, o.size());
    }
    if (kind == alt_kind::worker_buffers) {
      d_->hslots = int(hs);
      d_->groups = S / W;
      const std::size_t T = hs * S;
      d_->hj.assign(T, pad);
      d_->hr0x.assign(T, m.re);
      d_->hr0y.assign(T, 0);
      d_->hinv.assign(T, pad_inv);
      std::size_t nb = 0;
      for (std::size_t i = 0; i < S; ++i)
        for (std::size_t k = 0; k < own[i].size(); ++k, ++nb) {
          const std::size_t off = k * S + i;
          d_->hj[off] = own[i][k].j;
          d_->hr0x[off] = own[i][k].r0x;
          d_->hr0y[off] = own[i][k].r0y;
          d_->hinv[off] = own[i][k].inv;
        }
      if (nb != st_.bonds) throw std::logic_error("alt_solver: half table size mismatch");
    }
    d_->conflict.assign(hs * d_->groups, 0);
    for (std::size_t k = 0; k < hs; ++k)
      for (std::size_t g = 0; g < d_->groups; ++g) {
        std::vector<std::int64_t> js;
        for (std::size_t l = 0; l < W; ++l) {
          const auto j = d_->hj[k * S + g * W + l];
          if (j != pad) js.push_back(j);
        }
        std::sort(js.begin(), js.end());
        if (std::adjacent_find(js.begin(), js.end()) != js.end()) {
          d_->conflict[k * d_->groups + g] = 1;
          ++st_.conflict_groups;
        }
      }
    st_.half_slots = int(hs);
    st_.groups = hs * d_->groups;
    // parts: contiguous particle ranges of equal size (multiples of max_lanes)
    const std::size_t blocks = S / max_lanes;
    for (unsigned q = 0; q < parts_; ++q) {
      d_->part_b.push_back(blocks * q / parts_ * max_lanes);
      d_->part_e.push_back(blocks * (q + 1) / parts_ * max_lanes);
    }
  }
  d_->acc.resize(parts_);
  d_->fx.resize(parts_);
  d_->fy.resize(parts_);
  d_->tq.resize(parts_);
  for (unsigned q = 0; q < parts_; ++q) {
    d_->acc[q].assign(S, 0);
    d_->fx[q].assign(S, 0);
    d_->fy[q].assign(S, 0);
    d_->tq[q].assign(S, 0);
    d_->accp.push_back(d_->acc[q].data());
    d_->fbuf.push_back({d_->fx[q].data(), d_->fy[q].data(), d_->tq[q].data()});
  }
}

alt_solver::~alt_solver() = default;

void alt_solver::pressure_phase() {
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto& kt = d_->kt;
  data& d = *d_;
  if (kind_ == alt_kind::colour) {
    const auto cv = d.cview();
    for (std::size_t c = 0; c + 1 < d.seg.size(); ++c) {
      const std::size_t b0 = d.seg[c];
      ex_.parallel_for(d.seg[c + 1] - b0, 2048, [&](std::size_t b, std::size_t e) {
        kt.col_pressure(cv, sv, pc, d.accp[0], b0 + b, b0 + e);
      });
    }
  } else {
    const auto hv = d.hview(m_.stride);
    ex_.parallel_for(parts_, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t q = b; q < e; ++q) kt.half_pressure(hv, sv, pc, d.accp[q], d.part_b[q], d.part_e[q]);
    });
  }
  const unsigned nb = parts_;
  const double* lam = m_.lam.data();
  double* p = m_.p.data();
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) {
    kt.finalize_p(d.accp.data(), nb, lam, pc.k_pressure, p, b, e);
  });
}

void alt_solver::force_phase() {
  const auto sv = m_.state();
  const auto pc = m_.coeffs();
  const auto mv = m_.material_data();
  const double* p = m_.p.data();
  const auto& kt = d_->kt;
  data& d = *d_;
  if (kind_ == alt_kind::colour) {
    const auto cv = d.cview();
    for (std::size_t c = 0; c + 1 < d.seg.size(); ++c) {
      const std::size_t b0 = d.seg[c];
      ex_.parallel_for(d.seg[c + 1] - b0, 2048, [&](std::size_t b, std::size_t e) {
        kt.col_force(cv, mv, sv, pc, p, d.fbuf[0], b0 + b, b0 + e);
      });
    }
  } else {
    const auto hv = d.hview(m_.stride);
    ex_.parallel_for(parts_, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t q = b; q < e; ++q)
        kt.half_force(hv, mv, sv, pc, p, d.fbuf[q], d.part_b[q], d.part_e[q]);
    });
  }
}

void alt_solver::step() {
  pressure_phase();
  force_phase();
  const auto mv = m_.material_data();
  const auto sv = m_.state();
  const auto vv = m_.velocities();
  const auto out = m_.next_state();
  const unsigned nb = parts_;
  const double dt = dt_;
  data& d = *d_;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) {
    d.kt.integrate(d.fbuf.data(), nb, mv, sv, vv, out, dt, b, e);
  });
  m_.swap_state();
}

void alt_solver::evaluate() {
  pressure_phase();
  force_phase();
  const auto out = m_.forces();
  const unsigned nb = parts_;
  data& d = *d_;
  ex_.parallel_for(m_.stride, 1024, [&](std::size_t b, std::size_t e) {
    d.kt.reduce_f(d.fbuf.data(), nb, out, b, e);
  });
}

}  // namespace mpsbench
