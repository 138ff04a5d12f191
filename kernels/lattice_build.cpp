// kernels/lattice_build.cpp: building a model: lattice points inside the
// domain (lattice_points), the bonds within re with their rest vectors
// (neighbour lists, periodic images, the lattice-direction layout), the
// per-particle constants, then row or Morton order (build_lattice,
// build_from_points).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "mpsquake/model.hpp"

namespace mpsquake {

namespace {
[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}
}  // namespace

// ------------------------------------------------------------- building

namespace {
namespace {
// The checks of build_impl's arguments (bad(): which field, what was expected).
void check_build(std::span<const point2> pts, std::span<const int> mi,
                 const std::vector<material>& mats, double D, double q, double px, double py) {
  if (!(D > 0)) bad("lattice.D", "expected a spacing > 0 m");
  if (!(q > 1 && q < 8)) bad("lattice.re", "expected 1 < re/D < 8");
  if (pts.size() != mi.size()) bad("points", "one material index per point expected");
  if (pts.empty()) bad("domain", "no lattice point lies inside the domain");
  if (mats.empty()) bad("materials", "at least one material expected");
  for (std::size_t k = 0; k < mats.size(); ++k) {
    const material& m = mats[k];
    if (!(m.rho > 0) || !(m.mu > 0) || !(m.lambda > -m.mu))
      bad("materials[" + std::to_string(k) + "] '" + m.name + "'",
          "expected rho > 0, mu > 0, lambda > -mu");
  }
  if (pts.size() >= std::size_t(INT32_MAX)) bad("domain", "too many particles");
  const double re = q * D;
  if ((px > 0 && px < 3 * re) || (py > 0 && py < 3 * re))
    bad("period", "a periodic length must be at least 3 re");
}

struct nb {
  std::int32_t j;
  double dx, dy;
};

// Neighbours within re of every point (minimum image in periodic
// directions), each list sorted by index: a cell grid of cells >= re,
// periodic directions with a whole number of cells.
std::vector<std::vector<nb>> neighbour_lists(std::span<const point2> pts, double re, double px,
                                             double py) {
  double xmin = pts[0].x, xmax = pts[0].x, ymin = pts[0].y, ymax = pts[0].y;
  for (auto p : pts) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  const long ncx = px > 0 ? long(std::floor(px / re)) : long((xmax - xmin) / re) + 1;
  const long ncy = py > 0 ? long(std::floor(py / re)) : long((ymax - ymin) / re) + 1;
  const double cx = px > 0 ? px / double(ncx) : re;
  const double cy = py > 0 ? py / double(ncy) : re;
  auto cell_of = [&](point2 p, long& ix, long& iy) {
    ix = long(std::floor((p.x - xmin) / cx));
    iy = long(std::floor((p.y - ymin) / cy));
    if (px > 0) ix = ((ix % ncx) + ncx) % ncx;
    if (py > 0) iy = ((iy % ncy) + ncy) % ncy;
    ix = std::clamp(ix, 0L, ncx - 1);
    iy = std::clamp(iy, 0L, ncy - 1);
  };
  std::vector<std::vector<std::int32_t>> cells(std::size_t(ncx * ncy));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    long ix, iy;
    cell_of(pts[i], ix, iy);
    cells[std::size_t(iy * ncx + ix)].push_back(std::int32_t(i));
  }
  std::vector<std::vector<nb>> adj(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    long ix, iy;
    cell_of(pts[i], ix, iy);
    for (long ddy = -1; ddy <= 1; ++ddy)
      for (long ddx = -1; ddx <= 1; ++ddx) {
        long jx = ix + ddx, jy = iy + ddy;
        if (px > 0) jx = ((jx % ncx) + ncx) % ncx;
        if (py > 0) jy = ((jy % ncy) + ncy) % ncy;
        if (jx < 0 || jy < 0 || jx >= ncx || jy >= ncy) continue;
        for (std::int32_t j : cells[std::size_t(jy * ncx + jx)]) {
          if (std::size_t(j) == i) continue;
          double dx = pts[std::size_t(j)].x - pts[i].x;
          double dy = pts[std::size_t(j)].y - pts[i].y;
          if (px > 0) dx -= px * std::round(dx / px);
          if (py > 0) dy -= py * std::round(dy / py);
          if (dx * dx + dy * dy < re * re) adj[i].push_back({j, dx, dy});
        }
      }
    std::sort(adj[i].begin(), adj[i].end(), [](const nb& a, const nb& b) { return a.j < b.j; });
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end(),
                             [](const nb& a, const nb& b) { return a.j == b.j; }),
                 adj[i].end());
  }
  return adj;
}

struct dir_t {
  int a, b;
};

// The lattice directions within re (q = re/D), sorted by angle, then length.
std::vector<dir_t> lattice_directions(double q, double D, double re) {
  std::vector<dir_t> dirs;
  const int r = int(std::ceil(q)) + 1;
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b) {
      const double d = std::hypot(double(a), double(b));
      if (d > 0 && d * D < re) dirs.push_back({a, b});
    }
  std::sort(dirs.begin(), dirs.end(), [](const dir_t& u, const dir_t& v) {
    const double au = std::atan2(double(u.b), double(u.a)), av = std::atan2(double(v.b), double(v.a));
    if (au != av) return au < av;
    return u.a * u.a + u.b * u.b < v.a * v.a + v.b * v.b;
  });
  return dirs;
}

// slot_of[i][e]: the lattice direction of bond e of point i; false (and
// slot_of incomplete) if some bond is not a lattice vector.
bool lattice_slots(const std::vector<std::vector<nb>>& adj, const std::vector<dir_t>& dirs, double D,
                   std::vector<std::vector<int>>& slot_of) {
  slot_of.assign(adj.size(), {});
  for (std::size_t i = 0; i < adj.size(); ++i) {
    slot_of[i].assign(adj[i].size(), -1);
    for (std::size_t e = 0; e < adj[i].size(); ++e) {
      const double fa = adj[i][e].dx / D, fb = adj[i][e].dy / D;
      const long a = std::lround(fa), b = std::lround(fb);
      if (std::abs(fa - double(a)) > 1e-9 || std::abs(fb - double(b)) > 1e-9) return false;
      for (std::size_t k = 0; k < dirs.size(); ++k)
        if (dirs[k].a == a && dirs[k].b == b) slot_of[i][e] = int(k);
      if (slot_of[i][e] < 0) return false;
    }
  }
  return true;
}
}  // namespace

// Every per-particle array at its padded size (zeros; identity ids; cos = 1)
// and every bond slot empty: the particle itself, |r0| = re, and an inv_r0
// just below 1/re so that the clamped weight max(re inv_r0 - 1, 0) is
// exactly zero.
template <class Real>
void allocate_storage(model<Real>& m, double re) {
  const std::size_t S = m.stride;
  auto zeros = [S](auto& a) { a.assign(S, 0); };
  zeros(m.x0);
  zeros(m.y0);
  zeros(m.mat);
  zeros(m.nbonds);
  m.id.resize(S);
  std::iota(m.id.begin(), m.id.end(), 0);
  m.index_of_id.resize(m.n);
  std::iota(m.index_of_id.begin(), m.index_of_id.end(), 0);
  for (auto* a : {&m.inv_m, &m.inv_i, &m.mu, &m.lam, &m.vx, &m.vy, &m.om, &m.p, &m.fx, &m.fy, &m.tq})
    zeros(*a);
  for (int b = 0; b < 2; ++b) {
    for (auto* a : {&m.ux[b], &m.uy[b], &m.th[b], &m.qs[b]}) zeros(*a);
    m.qc[b].assign(S, Real(1));
  }
  const std::size_t T = S * std::size_t(m.slots);
  m.nbr.resize(T);
  m.r0x.resize(T);
  m.r0y.resize(T);
  m.inv_r0.resize(T);
  const Real pad_inv = Real(1 / re) * Real(1 - 1e-3);
  for (std::size_t i = 0; i < S; ++i)
    for (int k = 0; k < m.slots; ++k) {
      const std::size_t off = m.slot(k, i);
      m.nbr[off] = index_t<Real>(i);
      m.r0x[off] = Real(re);
      m.r0y[off] = 0;
      m.inv_r0[off] = pad_inv;
    }
}

template <class Real>
model<Real> build_impl(std::span<const point2> pts, std::span<const int> mi,
                       std::vector<material> mats, double D, double q, double px, double py,
                       double cell_over_D, bool want_lattice, particle_order order) {
  check_build(pts, mi, mats, D, q, px, py);
  const double re = q * D;
  model<Real> m;
  m.n = pts.size();
  m.stride = pad_count(m.n);
  m.D = D;
  m.re = re;
  m.n0 = lattice_n0(q);
  m.materials = std::move(mats);
  const std::size_t S = m.stride;

  const std::vector<std::vector<nb>> adj = neighbour_lists(pts, re, px, py);
  std::size_t maxdeg = 0;
  for (auto& a : adj) maxdeg = std::max(maxdeg, a.size());
  m.slots = int(maxdeg);

  // Lattice layout: slot k <-> lattice direction k, if every bond is a
  // lattice vector.
  const std::vector<dir_t> dirs = lattice_directions(q, D, re);
  std::vector<std::vector<int>> slot_of;
  const bool lattice = want_lattice && lattice_slots(adj, dirs, D, slot_of);
  if (lattice) {
    m.slots = int(dirs.size());
    m.lattice_layout = true;
    m.lat_r0x.resize(dirs.size());
    m.lat_r0y.resize(dirs.size());
    m.lat_inv_r0.resize(dirs.size());
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      const double x = dirs[k].a * D, y = dirs[k].b * D;
      m.lat_r0x[k] = Real(x);
      m.lat_r0y[k] = Real(y);
      m.lat_inv_r0[k] = Real(1 / std::hypot(x, y));
    }
  }

  allocate_storage(m, re);
  const double V = D * D;
  if (m.lattice_layout)  // padding slot k keeps direction k: both layouts then agree bitwise
    for (std::size_t i = 0; i < S; ++i)
      for (int k = 0; k < m.slots; ++k) {
        m.r0x[m.slot(k, i)] = m.lat_r0x[std::size_t(k)];
        m.r0y[m.slot(k, i)] = m.lat_r0y[std::size_t(k)];
      }
  for (std::size_t i = 0; i < m.n; ++i) {
    const int k = mi[i];
    if (k < 0 || std::size_t(k) >= m.materials.size())
      bad("points[" + std::to_string(i) + "]", "material index out of range");
    const material& mt = m.materials[std::size_t(k)];
    m.x0[i] = pts[i].x;
    m.y0[i] = pts[i].y;
    m.mat[i] = k;
    m.inv_m[i] = Real(1 / (mt.rho * V));
    m.inv_i[i] = Real(6 / (mt.rho * V * V));
    m.mu[i] = Real(mt.mu);
    m.lam[i] = Real(mt.lambda);
    m.nbonds[i] = std::int32_t(adj[i].size());
    for (std::size_t k2 = 0; k2 < adj[i].size(); ++k2) {
      nb b = adj[i][k2];
      const std::size_t slot = m.lattice_layout ? std::size_t(slot_of[i][k2]) : k2;
      if (m.lattice_layout) {  // the exact lattice vector
        b.dx = dirs[slot].a * D;
        b.dy = dirs[slot].b * D;
      }
      const std::size_t off = m.slot(int(slot), i);
      m.nbr[off] = index_t<Real>(b.j);
      // X_j - X_i in double, then rounded: the mirrored slot holds the exact negation
      m.r0x[off] = Real(b.dx);
      m.r0y[off] = Real(b.dy);
      // |r0| from the double vector, symmetric in (i, j) bitwise
      m.inv_r0[off] = Real(1 / std::hypot(b.dx, b.dy));
    }
  }
  if (order == particle_order::rows)
    m.row_sort();
  else
    m.morton_sort((cell_over_D > 0 ? cell_over_D : q) * D);
  return m;
}
}  // namespace

template <class Real>
model<Real> build_from_points(std::span<const point2> pts, std::span<const int> mi,
                              std::vector<material> mats, double D, double q, double px,
                              double py, double cell_over_D, bool want_lattice,
                              particle_order order) {
  return build_impl<Real>(pts, mi, std::move(mats), D, q, px, py, cell_over_D, want_lattice, order);
}

lattice_sites lattice_points(const lattice_spec& s) {
  if (!(s.D > 0)) bad("lattice.D", "expected a spacing > 0 m");
  if (s.domain.vertices.size() < 3) bad("domain", "a polygon of at least 3 vertices expected");
  if (!(std::abs(s.offset_x) < s.D && std::abs(s.offset_y) < s.D))
    bad("lattice.offset", "expected a shift |offset| < D");
  const auto [xmin, ymin, xmax, ymax] = s.domain.bounds();
  for (std::size_t r = 0; r < s.regions.size(); ++r)
    if (s.regions[r].material < 0 || std::size_t(s.regions[r].material) >= s.materials.size())
      bad("regions[" + std::to_string(r) + "].material", "index out of range");
  if (s.default_material < 0 || std::size_t(s.default_material) >= s.materials.size())
    bad("default_material", "index out of range");
  lattice_sites out;
  const long i0 = long(std::floor(xmin / s.D)) - 1, i1 = long(std::ceil(xmax / s.D)) + 1;
  const long j0 = long(std::floor(ymin / s.D)) - 1, j1 = long(std::ceil(ymax / s.D)) + 1;
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) {
      const point2 p{s.D / 2 + double(i) * s.D + s.offset_x, s.D / 2 + double(j) * s.D + s.offset_y};
      if (!s.domain.contains(p)) continue;
      int k = s.default_material;
      for (const region& r : s.regions)
        if (r.shape.contains(p)) k = r.material;
      out.points.push_back(p);
      out.material.push_back(k);
      out.site.push_back({i, j});
    }
  return out;
}

template <class Real>
model<Real> build_lattice(const lattice_spec& s) {
  const lattice_sites ls = lattice_points(s);
  model<Real> m = build_from_points<Real>(ls.points, ls.material, s.materials, s.D, s.re_over_D,
                                          s.period_x, s.period_y, s.cell_over_D, s.lattice_layout,
                                          s.order);
  m.set_surface_correction(s.surface);
  return m;
}

template model<float> build_lattice<float>(const lattice_spec&);
template model<double> build_lattice<double>(const lattice_spec&);
template model<float> build_from_points<float>(std::span<const point2>, std::span<const int>,
                                               std::vector<material>, double, double, double,
                                               double, double, bool, particle_order);
template model<double> build_from_points<double>(std::span<const point2>, std::span<const int>,
                                                 std::vector<material>, double, double, double,
                                                 double, double, bool, particle_order);

}  // namespace mpsquake
