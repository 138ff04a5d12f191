// kernels/contacts.cpp: contact detection (Morton-sorted cell lists, Verlet
// list with a skin) and contact forces. See mpsquake/contacts.hpp.
#include "mpsquake/contacts.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mpsquake/model.hpp"
#include "pair_terms.hpp"

namespace mpsquake {

namespace {

// The current positions of the real particles and their cells of size
// `radius` over the bounding box (+1: the neighbour cell -1 stays unsigned).
struct cell_grid {
  std::vector<double> x, y;
  std::vector<std::uint32_t> cx, cy;
  std::uint32_t cxmax = 0, cymax = 0;
};

template <class Real>
cell_grid grid_of(const contact_geometry<Real>& g, const state_view<Real>& s, std::size_t n,
                  double radius) {
  cell_grid c;
  c.x.resize(n);
  c.y.resize(n);
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  for (std::size_t i = 0; i < n; ++i) {
    if (!g.real[i]) continue;
    c.x[i] = g.x0[i] + double(s.ux[i]);
    c.y[i] = g.y0[i] + double(s.uy[i]);
    if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) {
      std::ostringstream o;
      o << "contact detection: particle at index " << i << " (reference position (" << g.x0[i]
        << ", " << g.y0[i] << ")) has a non-finite position";
      throw std::runtime_error(o.str());
    }
    xmin = std::min(xmin, c.x[i]);
    ymin = std::min(ymin, c.y[i]);
  }
  const double h = radius;
  auto cell = [&](double v, double v0) {
    const double q = std::floor((v - v0) / h);
    return std::uint32_t(std::min(q, double(std::numeric_limits<std::uint32_t>::max() - 2)));
  };
  c.cx.resize(n);
  c.cy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!g.real[i]) continue;
    c.cx[i] = cell(c.x[i], xmin) + 1;
    c.cy[i] = cell(c.y[i], ymin) + 1;
    c.cxmax = std::max(c.cxmax, c.cx[i]);
    c.cymax = std::max(c.cymax, c.cy[i]);
  }
  return c;
}

// Calls visit(i, j) for every real i and every real j in its 3 x 3 cells: a
// dense grid over the bounding box (the usual case: particles counted into
// their cells, each neighbour cell found by its index), else (a sparse box, a
// long run-out) cells sorted by Morton key, each neighbour cell found by a
// binary search; a run-out of any length only makes the keys larger (21 bits
// per axis of cell index would be 2 million cells: beyond that the
// coordinates are folded, which only adds candidates that the distance test
// rejects).
template <class Visit>
void for_each_near(const cell_grid& c, const std::int32_t* real, std::size_t n, Visit&& visit) {
  const std::uint64_t ncx = std::uint64_t(c.cxmax) + 2, ncy = std::uint64_t(c.cymax) + 2;
  if (ncx * ncy <= 4 * std::uint64_t(n) + 4096) {
    std::vector<std::int32_t> first(ncx * ncy + 1, 0), order;
    for (std::size_t i = 0; i < n; ++i)
      if (real[i]) ++first[std::uint64_t(c.cy[i]) * ncx + c.cx[i] + 1];
    for (std::size_t q = 1; q < first.size(); ++q) first[q] += first[q - 1];
    order.resize(std::size_t(first.back()));
    std::vector<std::int32_t> fill(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (real[i]) order[std::size_t(fill[std::uint64_t(c.cy[i]) * ncx + c.cx[i]]++)] = std::int32_t(i);
    for (std::size_t i = 0; i < n; ++i) {
      if (!real[i]) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::uint64_t cc =
              std::uint64_t(c.cy[i] + std::uint32_t(dy)) * ncx + (c.cx[i] + std::uint32_t(dx));
          for (std::int32_t q = first[cc]; q < first[cc + 1]; ++q) visit(i, std::size_t(order[std::size_t(q)]));
        }
    }
    return;
  }
  struct entry {
    std::uint64_t key;
    std::int32_t i;
  };
  std::vector<entry> e;
  e.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (real[i]) e.push_back({morton_key(c.cx[i], c.cy[i]), std::int32_t(i)});
  std::sort(e.begin(), e.end(), [](const entry& a, const entry& b) {
    return a.key < b.key || (a.key == b.key && a.i < b.i);
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (!real[i]) continue;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::uint64_t key = morton_key(c.cx[i] + std::uint32_t(dx), c.cy[i] + std::uint32_t(dy));
        auto lo = std::lower_bound(e.begin(), e.end(), key,
                                   [](const entry& a, std::uint64_t k) { return a.key < k; });
        for (auto it = lo; it != e.end() && it->key == key; ++it) visit(i, std::size_t(it->i));
      }
  }
}

// Both directions of the pairs into CSR rows, each row sorted: the same list
// whichever search found the pairs.
contact_candidates csr_of(const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs,
                          std::size_t n) {
  contact_candidates c;
  c.start.assign(n + 1, 0);
  for (const auto& [i, j] : pairs) {
    ++c.start[std::size_t(i) + 1];
    ++c.start[std::size_t(j) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) c.start[i + 1] += c.start[i];
  c.j.resize(std::size_t(c.start[n]));
  std::vector<std::int32_t> at(c.start.begin(), c.start.end() - 1);
  for (const auto& [i, j] : pairs) {
    c.j[std::size_t(at[std::size_t(i)]++)] = j;
    c.j[std::size_t(at[std::size_t(j)]++)] = i;
  }
  for (std::size_t i = 0; i < n; ++i)
    std::sort(c.j.begin() + c.start[i], c.j.begin() + c.start[i + 1]);
  return c;
}

}  // namespace

template <class Real>
contact_candidates build_contact_candidates(const neighbour_view<Real>& nv,
                                            const contact_geometry<Real>& g,
                                            const state_view<Real>& s, std::size_t n,
                                            double radius) {
  const cell_grid c = grid_of(g, s, n, radius);
  const double r2 = radius * radius;
  // the pairs (i < j) closer than radius, not both fixed, never bonded
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for_each_near(c, g.real, n, [&](std::size_t i, std::size_t j) {
    if (j <= i) return;  // each pair once
    if (g.fixed[i] && g.fixed[j]) return;
    const double ddx = c.x[j] - c.x[i], ddy = c.y[j] - c.y[i];
    if (ddx * ddx + ddy * ddy >= r2) return;
    for (int k = 0; k < nv.slots; ++k)  // any bond slot, intact or broken
      if (std::size_t(nv.j[nv.at(k, i)]) == j) return;
    pairs.push_back({std::int32_t(i), std::int32_t(j)});
  });
  return csr_of(pairs, n);
}

template <class Real>
void mark_open_slots(const neighbour_view<Real>& nv, const Real* w, std::size_t i,
                     std::uint64_t* bits) noexcept {
  for (int q = 0; q < open_slot_words(nv.slots); ++q) {
    std::uint64_t b = 0;
    for (int k = 64 * q; k < std::min(nv.slots, 64 * q + 64); ++k) {
      const bool open = (nv.neighbour(k, i) != i) & (w[nv.at(k, i)] == Real(0));
      b |= std::uint64_t(open) << (k - 64 * q);
    }
    bits[std::size_t(q) * nv.stride + i] = b;
  }
}

namespace {
using detail::bond_rotation;
using detail::rotation_of;
using detail::strain_of;
using detail::unrotate;

// The contact's kinematics, a slipped bond's (pair_terms.hpp) with the
// separation of the reference positions taken in double and rounded once:
// Real(x0_j - x0_i) = -Real(x0_i - x0_j), so both ends see opposite vectors.
template <class Real>
struct ckin {
  Real rx, ry, ex, ey, rr;
  bond_rotation<Real> q;
};

template <class Real>
inline ckin<Real> contact_kinematics(const contact_geometry<Real>& g, const state_view<Real>& s,
                                     std::size_t i, std::size_t j, Real r0x, Real r0y) {
  ckin<Real> b;
  const Real sx = Real(g.x0[j] - g.x0[i]), sy = Real(g.y0[j] - g.y0[i]);
  const Real dux = s.ux[j] - s.ux[i], duy = s.uy[j] - s.uy[i];
  b.q = rotation_of(s.qs[i], s.qc[i], s.qs[j], s.qc[j]);
  b.rx = sx + dux;
  b.ry = sy + duy;
  strain_of(dux, duy, sx, sy, r0x, r0y, b.q, b.ex, b.ey);
  b.rr = b.rx * b.rx + b.ry * b.ry;
  return b;
}

}  // namespace

namespace {

// The contacts of one particle i during contact_pass: its count, the
// counters it reports, and the formation of new contacts.
template <class Real>
struct contact_row {
  const contact_view<Real>& cv;
  const contact_geometry<Real>& g;
  const state_view<Real>& s;
  const pair_coeffs<Real>& pc;
  const std::size_t i, stride, cap;
  const Real d2;
  std::int32_t cnt;
  std::int32_t formed = 0, dropped = 0, slipped = 0, overflow = 0;

  bool in_contact(std::size_t j) const {
    for (std::int32_t q = 0; q < cnt; ++q)
      if (std::size_t(cv.j[std::size_t(q) * stride + i]) == j) return true;
    return false;
  }
  void try_form(std::size_t j) {
    if (!g.real[j] || in_contact(j)) return;
    const ckin<Real> b = contact_kinematics<Real>(g, s, i, j, Real(0), Real(0));
    if (!(b.rr < d2)) return;
    if (std::size_t(cnt) >= cap) {
      ++overflow;
      return;
    }
    // unstrained: r0 = R(theta_ij)^T r_ij
    const std::size_t o = std::size_t(cnt) * stride + i;
    cv.j[o] = std::int32_t(j);
    unrotate(b.q, Real(1), b.rx, b.ry, cv.r0x[o], cv.r0y[o]);
    const Real inv = Real(1) / std::sqrt(b.rr);
    cv.inv_r0[o] = inv;
    const Real w0 = pc.re * inv - Real(1);
    cv.w[o] = w0 > Real(0) ? w0 : Real(0);
    ++cnt;
    ++formed;
  }
  // The open bond slots (broken, or never bonded to a wall) closer than the
  // contact distance are found first without branches (most broken bonds
  // are apart, and the test of each is a coin toss for the branch
  // predictor): rr exactly as contact_kinematics computes it, so try_form
  // decides alike.
  void form_from_open_slots(const neighbour_view<Real>& nv) {
    const double xi = g.x0[i], yi = g.y0[i];
    const Real uxi = s.ux[i], uyi = s.uy[i];
    for (int q = 0; q < open_slot_words(nv.slots); ++q) {
      std::uint64_t close = 0;
      for (std::uint64_t b = g.open_bits[std::size_t(q) * stride + i]; b; b &= b - 1) {
        const int k = std::countr_zero(b);
        const std::size_t j = nv.neighbour(64 * q + k, i);
        const Real rx = Real(g.x0[j] - xi) + (s.ux[j] - uxi);
        const Real ry = Real(g.y0[j] - yi) + (s.uy[j] - uyi);
        close |= std::uint64_t(rx * rx + ry * ry < d2) << k;
      }
      while (close) {
        const int k = std::countr_zero(close);
        close &= close - 1;
        try_form(nv.neighbour(64 * q + k, i));
      }
    }
  }
  // A separated contact q is dropped: the last slot moves into its place.
  void drop(std::size_t o) {
    const std::size_t last = std::size_t(cnt - 1) * stride + i;
    cv.j[o] = cv.j[last];
    cv.r0x[o] = cv.r0x[last];
    cv.r0y[o] = cv.r0y[last];
    cv.inv_r0[o] = cv.inv_r0[last];
    cv.w[o] = cv.w[last];
    cv.j[last] = -1;
    --cnt;
    ++dropped;
  }
  void report(std::int32_t* counts) const {
    if (!counts) return;
    counts[i] = formed;
    counts[stride + i] = dropped;
    counts[2 * stride + i] = slipped;
    counts[3 * stride + i] = overflow;
  }
};

// The force of a contact in compression (c < 0 carries the normal force; an
// extended contact, c > 0, carries none and, with sigma^n = 0, no shear: its
// shear is released by the slip), the Mohr-Coulomb slip with the exact
// return onto the cap (r0 moves), added into fx, fy, tq. Returns whether it
// slipped.
template <class Real>
bool contact_force(const contact_view<Real>& cv, std::size_t o, const ckin<Real>& b, Real mub,
                   Real tij, Real k_normal, Real& fx, Real& fy, Real& tq) {
  const Real half = Real(0.5), two = Real(2);
  const Real len = std::sqrt(b.rr);
  const Real c = (b.ex * b.rx + b.ey * b.ry) / len;
  const Real cn = c < Real(0) ? c : Real(0);
  const Real nx = b.rx / len, ny = b.ry / len;
  const Real usx = b.ex - c * nx, usy = b.ey - c * ny;
  const Real inv_r0 = cv.inv_r0[o];
  const Real sig_n = Real(0) - ((two * mub) * cn) * inv_r0;  // >= 0
  const Real tau = ((two * mub) * std::sqrt(usx * usx + usy * usy)) * inv_r0;
  const Real tmax = sig_n * tij;
  const bool slip = tau > tmax;
  Real ex = c > Real(0) ? usx : b.ex, ey = c > Real(0) ? usy : b.ey;
  const Real kn = ((k_normal * mub) * cv.w[o]) * (inv_r0 * inv_r0);
  if (slip) {
    const Real scale = tmax / tau;
    const Real kk = Real(1) - scale;
    Real dx, dy;  // R(theta_ij)^T u^s
    unrotate(b.q, Real(1), usx, usy, dx, dy);
    cv.r0x[o] = cv.r0x[o] + kk * dx;
    cv.r0y[o] = cv.r0y[o] + kk * dy;
    ex = cn * nx + scale * usx;
    ey = cn * ny + scale * usy;
  }
  fx = fx + kn * ex;
  fy = fy + kn * ey;
  tq = tq + (half * kn) * (b.rx * ey - b.ry * ex);
  return slip;
}

}  // namespace

template <class Real>
void contact_pass(const contact_view<Real>& cv, const contact_candidates& cand,
                  const neighbour_view<Real>& nv, const contact_geometry<Real>& g,
                  const strength_view<Real>& st, const material_view<Real>& mv,
                  const state_view<Real>& s, const pair_coeffs<Real>& pc,
                  const force_view<Real>& f, std::int32_t* counts, std::size_t begin,
                  std::size_t end) {
  const Real half = Real(0.5);
  const Real d2 = g.contact_distance * g.contact_distance;
  const std::size_t cap = std::size_t(cv.capacity), stride = cv.stride;
  const bool have_cand = !cand.start.empty();
  for (std::size_t i = begin; i < end; ++i) {
    if (!g.real[i] || g.fixed[i]) continue;  // a fixed particle needs no force
    contact_row<Real> row{cv, g, s, pc, i, stride, cap, d2, cv.count[i]};
    // 1. formation: the open bond slots, then the Verlet pairs
    if (g.open_bits) row.form_from_open_slots(nv);
    if (have_cand)
      for (std::int32_t q = cand.start[i]; q < cand.start[i + 1]; ++q)
        row.try_form(std::size_t(cand.j[std::size_t(q)]));
    if (row.cnt == 0) {
      cv.count[i] = 0;
      row.report(counts);
      continue;
    }
    // 2. forces; a separated contact is dropped
    Real fx = 0, fy = 0, tq = 0;
    const Real mui = mv.mu[i], ti = st.tanphi[i];
    for (std::int32_t q = 0; q < row.cnt;) {
      const std::size_t o = std::size_t(q) * stride + i;
      const std::size_t j = std::size_t(cv.j[o]);
      const ckin<Real> b = contact_kinematics<Real>(g, s, i, j, cv.r0x[o], cv.r0y[o]);
      if (!(b.rr < d2)) {  // separated: no longer closer than the contact distance
        row.drop(o);
        continue;
      }
      const Real mub = (mui + mv.mu[j]) * half;
      const Real tij = (ti + st.tanphi[j]) * half;
      if (contact_force(cv, o, b, mub, tij, pc.k_normal, fx, fy, tq)) ++row.slipped;
      ++q;
    }
    cv.count[i] = row.cnt;
    f.fx[i] = f.fx[i] + fx;
    f.fy[i] = f.fy[i] + fy;
    f.tq[i] = f.tq[i] + tq;
    row.report(counts);
  }
}

#define MPSQUAKE_CONTACT_INST(R)                                                                  \
  template contact_candidates build_contact_candidates<R>(                                       \
      const neighbour_view<R>&, const contact_geometry<R>&, const state_view<R>&, std::size_t,   \
      double);                                                                                    \
  template void mark_open_slots<R>(const neighbour_view<R>&, const R*, std::size_t,            \
                                   std::uint64_t*) noexcept;                                      \
  template void contact_pass<R>(const contact_view<R>&, const contact_candidates&,               \
                                const neighbour_view<R>&, const contact_geometry<R>&,            \
                                const strength_view<R>&, const material_view<R>&,                \
                                const state_view<R>&, const pair_coeffs<R>&,                     \
                                const force_view<R>&, std::int32_t*,                             \
                                std::size_t, std::size_t);
MPSQUAKE_CONTACT_INST(float)
MPSQUAKE_CONTACT_INST(double)
#undef MPSQUAKE_CONTACT_INST

}  // namespace mpsquake
