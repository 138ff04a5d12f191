// kernels/model.cpp: lattice generation, bonds within re, row and Morton order.
#include "mpsquake/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "mpsquake/permutation.hpp"

namespace mpsquake {

namespace {
constexpr double standard_gravity = 9.81;  // m/s2, as the shared cases convert unit weight

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}
}  // namespace

material material::from_engineering(std::string name, double gamma, double G, double nu) {
  if (!(gamma > 0)) bad("material '" + name + "'.unit_weight", "expected > 0 kN/m3");
  if (!(G > 0)) bad("material '" + name + "'.shear_modulus", "expected > 0 MPa");
  if (!(nu > -1 && nu < 0.5)) bad("material '" + name + "'.poisson", "expected -1 < nu < 0.5");
  material m;
  m.name = std::move(name);
  m.rho = gamma * 1e3 / standard_gravity;
  m.mu = G * 1e6;
  m.lambda = 2 * m.mu * nu / (1 - 2 * nu);
  return m;
}
double material::vp() const { return std::sqrt((lambda + 2 * mu) / rho); }
double material::vs() const { return std::sqrt(mu / rho); }
double material::poisson() const { return lambda / (2 * (lambda + mu)); }

bool polygon::contains(point2 p) const {
  const std::size_t nv = vertices.size();
  if (nv < 3) return false;
  bool inside = false;
  for (std::size_t a = 0, b = nv - 1; a < nv; b = a++) {
    const point2 A = vertices[a], B = vertices[b];
    // on the edge (within round-off of the lattice coordinates): inside
    const double cross = (B.x - A.x) * (p.y - A.y) - (B.y - A.y) * (p.x - A.x);
    const double len = std::hypot(B.x - A.x, B.y - A.y);
    if (std::abs(cross) <= 1e-9 * len * (1 + std::abs(p.x) + std::abs(p.y)) &&
        p.x >= std::min(A.x, B.x) - 1e-9 && p.x <= std::max(A.x, B.x) + 1e-9 &&
        p.y >= std::min(A.y, B.y) - 1e-9 && p.y <= std::max(A.y, B.y) + 1e-9)
      return true;
    if ((A.y > p.y) != (B.y > p.y)) {
      const double xc = A.x + (p.y - A.y) * (B.x - A.x) / (B.y - A.y);
      if (p.x < xc) inside = !inside;
    }
  }
  return inside;
}

polygon polygon::rectangle(double x0, double y0, double x1, double y1) {
  return polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

double lattice_n0(double q) {
  double s = 0;
  const int r = int(std::ceil(q)) + 1;
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b) {
      const double d = std::hypot(double(a), double(b));
      if (d > 0 && d < q) s += q / d - 1;
    }
  return s;
}

int lattice_neighbours(double q) {
  int c = 0;
  const int r = int(std::ceil(q)) + 1;
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b) {
      const double d = std::hypot(double(a), double(b));
      if (d > 0 && d < q) ++c;
    }
  return c;
}

std::uint64_t morton_key(std::uint32_t ix, std::uint32_t iy) noexcept {
  auto spread = [](std::uint64_t v) {
    v &= 0xffffffffULL;
    v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | (v << 2)) & 0x3333333333333333ULL;
    v = (v | (v << 1)) & 0x5555555555555555ULL;
    return v;
  };
  return spread(ix) | (spread(iy) << 1);
}

// ---------------------------------------------------------------- model

template <class Real>
pair_coeffs<Real> model<Real>::coeffs() const {
  const double V = D * D;
  return {Real(re), Real(V * 4 * dim / n0), Real(dim / n0), Real(V * dim / n0)};
}
template <class Real>
neighbour_view<Real> model<Real>::neighbours_general() const {
  return {stride, slots, nbr.data(), r0x.data(), r0y.data(), inv_r0.data()};
}
template <class Real>
neighbour_view<Real> model<Real>::neighbours() const {
  neighbour_view<Real> v = neighbours_general();
  if (lattice_layout) {
    v.lattice_r0x = lat_r0x.data();
    v.lattice_r0y = lat_r0y.data();
    v.lattice_inv_r0 = lat_inv_r0.data();
  }
  if (!runs.empty()) v.runs = runs.data();
  return v;
}

template <class Real>
avector<std::int32_t> run_table(const neighbour_view<Real>& nv) {
  const std::size_t groups = nv.stride / max_lanes;
  avector<std::int32_t> runs(groups * std::size_t(nv.slots), -1);
  for (std::size_t g = 0; g < groups; ++g)
    for (int k = 0; k < nv.slots; ++k) {
      const std::size_t off = nv.at(k, g * max_lanes);  // the group's lanes follow it
      const auto j0 = std::int64_t(nv.j[off]);
      bool run = j0 != std::int64_t(g * max_lanes) && j0 >= 0 &&
                 std::size_t(j0) + max_lanes <= nv.stride;
      for (std::size_t l = 1; run && l < max_lanes; ++l) run = std::int64_t(nv.j[off + l]) == j0 + std::int64_t(l);
      if (run) runs[g * std::size_t(nv.slots) + std::size_t(k)] = std::int32_t(j0);
    }
  return runs;
}
template avector<std::int32_t> run_table<float>(const neighbour_view<float>&);
template avector<std::int32_t> run_table<double>(const neighbour_view<double>&);

template <class Real>
material_view<Real> model<Real>::material_data() const {
  return {mu.data(), lam.data(), inv_m.data(), inv_i.data()};
}
template <class Real>
state_view<Real> model<Real>::state() const {
  return {ux[cur].data(), uy[cur].data(), th[cur].data(), qs[cur].data(), qc[cur].data()};
}
template <class Real>
state_out<Real> model<Real>::next_state() {
  const int o = cur ^ 1;
  return {ux[o].data(), uy[o].data(), th[o].data(), qs[o].data(), qc[o].data()};
}
template <class Real>
velocity_view<Real> model<Real>::velocities() {
  return {vx.data(), vy.data(), om.data()};
}
template <class Real>
force_view<Real> model<Real>::forces() {
  return {fx.data(), fy.data(), tq.data()};
}
template <class Real>
void model<Real>::fix(std::size_t i) {
  inv_m[i] = 0;
  inv_i[i] = 0;
}
template <class Real>
void model<Real>::set_displacement(std::size_t i, double a, double b, double t) {
  ux[cur][i] = Real(a);
  uy[cur][i] = Real(b);
  th[cur][i] = Real(t);
  qs[cur][i] = Real(std::sin(double(Real(t)) * 0.25));
  qc[cur][i] = Real(std::cos(double(Real(t)) * 0.25));
}
template <class Real>
std::size_t model<Real>::bond_count() const {
  std::size_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s += std::size_t(nbonds[i]);
  return s / 2;
}


template <class Real>
void model<Real>::set_rayleigh(double f1_hz, double f2_hz) {
  bool any = false;
  for (const material& m : materials) {
    if (!(m.damping >= 0 && m.damping < 1))
      bad("material '" + m.name + "'.damping", "expected 0 <= h < 1, got " + std::to_string(m.damping));
    any = any || m.damping > 0;
  }
  damp_alpha.clear();
  damp_beta.clear();
  gx_prev.clear();
  gy_prev.clear();
  gt_prev.clear();
  rayleigh_a1 = rayleigh_a2 = 0;
  if (!any) return;
  if (!(f1_hz > 0 && f2_hz > f1_hz))
    bad("rayleigh damping", "expected reference frequencies 0 < f1 < f2, got f1 = " +
                                std::to_string(f1_hz) + " Hz, f2 = " + std::to_string(f2_hz) + " Hz");
  const double pi = 3.14159265358979323846;
  const double w1 = 2 * pi * f1_hz, w2 = 2 * pi * f2_hz;
  rayleigh_a1 = 2 * w1 * w2 / (w1 + w2);
  rayleigh_a2 = 2 / (w1 + w2);
  damp_alpha.assign(stride, Real(0));
  damp_beta.assign(stride, Real(0));
  gx_prev.assign(stride, Real(0));
  gy_prev.assign(stride, Real(0));
  gt_prev.assign(stride, Real(0));
  for (std::size_t i = 0; i < n; ++i) {
    const double h = materials[std::size_t(mat[i])].damping;
    damp_alpha[i] = Real(rayleigh_a1 * h);
    damp_beta[i] = Real(rayleigh_a2 * h);
  }
}

template <class Real>
damping_view<Real> model<Real>::damping() {
  return {damp_alpha.data(), damp_beta.data(), {gx_prev.data(), gy_prev.data(), gt_prev.data()}};
}

template <class Real>
void model<Real>::reorder(std::span<const std::int32_t> perm) {
  if (perm.size() != n) throw std::invalid_argument("reorder: permutation has the wrong size");
  std::optional<particle_permutation> pp;
  try {
    pp.emplace(perm, stride);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("reorder: not a permutation");
  }
  reorder(*pp);
}

template <class Real>
void model<Real>::reorder(const particle_permutation& P) {
  if (P.size() != n) throw std::invalid_argument("reorder: permutation has the wrong size");
  for (auto* a : {&x0, &y0}) P.rows(*a);
  for (auto* a : {&id, &mat, &nbonds}) P.rows(*a);
  for (auto* a : {&inv_m, &inv_i, &mu, &lam, &vx, &vy, &om, &p, &fx, &fy, &tq}) P.rows(*a);
  if (damped())
    for (auto* a : {&damp_alpha, &damp_beta, &gx_prev, &gy_prev, &gt_prev}) P.rows(*a);
  for (int b = 0; b < 2; ++b)
    for (auto* a : {&ux[b], &uy[b], &th[b], &qs[b], &qc[b]}) P.rows(*a);
  // neighbour rows move with their particle; indices are renamed
  P.blocked_indices(nbr, slots);
  for (auto* a : {&r0x, &r0y, &inv_r0}) P.blocked(*a, slots);
  for (std::size_t k = 0; k < n; ++k) index_of_id[std::size_t(id[k])] = std::int32_t(k);
  compute_runs();
}

namespace {
// The permutation that sorts 0 .. n-1 by key(i) (a tuple), ties by index.
template <class Key>
std::vector<std::int32_t> sorted_by(std::size_t n, Key key) {
  using K = decltype(key(std::size_t(0)));
  std::vector<std::pair<K, std::int32_t>> keys(n);
  for (std::size_t i = 0; i < n; ++i) keys[i] = {key(i), std::int32_t(i)};
  std::sort(keys.begin(), keys.end());
  std::vector<std::int32_t> perm(n);
  for (std::size_t k = 0; k < n; ++k) perm[k] = keys[k].second;
  return perm;
}
}  // namespace

std::vector<std::int32_t> row_permutation(std::span<const double> x, std::span<const double> y,
                                          double D, double y_ref) {
  return sorted_by(x.size(), [&](std::size_t i) { return std::tuple{std::llround((y[i] - y_ref) / D), x[i], y[i]}; });
}

std::vector<std::int32_t> morton_permutation(std::span<const double> x, std::span<const double> y,
                                             double cell) {
  if (x.empty()) return {};
  const double xmin = *std::min_element(x.begin(), x.end());
  const double ymin = *std::min_element(y.begin(), y.end());
  const double cmax = double(std::numeric_limits<std::uint32_t>::max() - 2);
  auto c = [&](double v, double v0) { return std::uint32_t(std::min(std::floor((v - v0) / cell), cmax)); };
  return sorted_by(x.size(), [&](std::size_t i) {
    return std::tuple{morton_key(c(x[i], xmin), c(y[i], ymin)), y[i], x[i]};
  });
}

template <class Real>
void model<Real>::morton_sort(double cell) {
  order = particle_order::morton;
  if (n == 0) return;
  reorder(morton_permutation({x0.data(), n}, {y0.data(), n}, cell));
}

template <class Real>
void model<Real>::row_sort() {
  order = particle_order::rows;
  if (n == 0) return;
  const double ymin = *std::min_element(y0.begin(), y0.begin() + long(n));
  reorder(row_permutation({x0.data(), n}, {y0.data(), n}, D, ymin));
}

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
  // padding slot: itself, |r0| = re, and an inv_r0 just below 1/re so that the
  // clamped weight max(re inv_r0 - 1, 0) is exactly zero.
  const Real pad_inv = Real(1 / re) * Real(1 - 1e-3);
  for (std::size_t i = 0; i < S; ++i)
    for (int k = 0; k < m.slots; ++k) {
      const std::size_t off = m.slot(k, i);
      m.nbr[off] = index_t<Real>(i);
      m.r0x[off] = Real(re);
      m.r0y[off] = 0;
      m.inv_r0[off] = pad_inv;
    }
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
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto v : s.domain.vertices) {
    xmin = std::min(xmin, v.x);
    xmax = std::max(xmax, v.x);
    ymin = std::min(ymin, v.y);
    ymax = std::max(ymax, v.y);
  }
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
  return build_from_points<Real>(ls.points, ls.material, s.materials, s.D, s.re_over_D, s.period_x,
                                 s.period_y, s.cell_over_D, s.lattice_layout, s.order);
}

template <class To, class From>
model<To> convert(const model<From>& a) {
  model<To> b;
  b.n = a.n;
  b.stride = a.stride;
  b.slots = a.slots;
  b.D = a.D;
  b.re = a.re;
  b.n0 = a.n0;
  b.materials = a.materials;
  b.x0 = a.x0;
  b.y0 = a.y0;
  b.id = a.id;
  b.mat = a.mat;
  b.nbonds = a.nbonds;
  b.index_of_id = a.index_of_id;
  b.cur = a.cur;
  auto cv = [](const auto& src, auto& dst) { dst.assign(src.begin(), src.end()); };
  cv(a.inv_m, b.inv_m);
  cv(a.inv_i, b.inv_i);
  cv(a.mu, b.mu);
  cv(a.lam, b.lam);
  for (int k = 0; k < 2; ++k) {
    cv(a.ux[k], b.ux[k]);
    cv(a.uy[k], b.uy[k]);
    cv(a.th[k], b.th[k]);
    cv(a.qs[k], b.qs[k]);
    cv(a.qc[k], b.qc[k]);
  }
  for (auto [s, d] : {std::pair{&a.vx, &b.vx}, {&a.vy, &b.vy}, {&a.om, &b.om}, {&a.p, &b.p},
                      {&a.fx, &b.fx}, {&a.fy, &b.fy}, {&a.tq, &b.tq},
                      {&a.damp_alpha, &b.damp_alpha}, {&a.damp_beta, &b.damp_beta},
                      {&a.gx_prev, &b.gx_prev}, {&a.gy_prev, &b.gy_prev}, {&a.gt_prev, &b.gt_prev}})
    cv(*s, *d);
  b.rayleigh_a1 = a.rayleigh_a1;
  b.rayleigh_a2 = a.rayleigh_a2;
  b.nbr.resize(a.nbr.size());
  for (std::size_t k = 0; k < a.nbr.size(); ++k) b.nbr[k] = index_t<To>(a.nbr[k]);
  cv(a.r0x, b.r0x);
  cv(a.r0y, b.r0y);
  cv(a.inv_r0, b.inv_r0);
  b.lattice_layout = a.lattice_layout;
  b.order = a.order;
  b.runs = a.runs;
  cv(a.lat_r0x, b.lat_r0x);
  cv(a.lat_r0y, b.lat_r0y);
  cv(a.lat_inv_r0, b.lat_inv_r0);
  return b;
}

template class model<float>;
template class model<double>;
template model<float> build_lattice<float>(const lattice_spec&);
template model<double> build_lattice<double>(const lattice_spec&);
template model<float> build_from_points<float>(std::span<const point2>, std::span<const int>,
                                               std::vector<material>, double, double, double,
                                               double, double, bool, particle_order);
template model<double> build_from_points<double>(std::span<const point2>, std::span<const int>,
                                                 std::vector<material>, double, double, double,
                                                 double, double, bool, particle_order);
template model<double> convert<double, float>(const model<float>&);
template model<float> convert<float, double>(const model<double>&);
template model<double> convert<double, double>(const model<double>&);
template model<float> convert<float, float>(const model<float>&);

}  // namespace mpsquake
