// kernels/model.cpp: the model's storage and views, Rayleigh coefficients,
// row and Morton order (re-sorts), conversion between precisions. Building a
// model (lattice points, bonds within re) is in kernels/lattice_build.cpp.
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

polygon::box polygon::bounds() const {
  box b;
  for (point2 v : vertices) {
    b.xmin = std::min(b.xmin, v.x);
    b.xmax = std::max(b.xmax, v.x);
    b.ymin = std::min(b.ymin, v.y);
    b.ymax = std::max(b.ymax, v.y);
  }
  return b;
}

double polygon::area() const {
  double a = 0;
  const std::size_t n = vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const point2 u = vertices[k], v = vertices[(k + 1) % n];
    a += u.x * v.y - v.x * u.y;
  }
  return std::abs(a) / 2;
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
  neighbour_view<Real> v{stride, slots, nbr.data(), r0x.data(), r0y.data(), inv_r0.data()};
  if (!bond_factor.empty()) {
    v.factor = bond_factor.data();
    v.pfactor = press_factor.data();
    v.pfactor_j = press_factor_j.data();
    if (!skin_groups.empty()) v.skin = skin_groups.data();
  }
  return v;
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
void model<Real>::set_rayleigh(double f1_hz, double f2_hz, rayleigh_form form) {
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
  for (auto* a : {&damp_mu, &damp_lam, &damp_p, &damp_fx, &damp_fy, &damp_tq}) a->clear();
  damp_full.clear();
  damping_form = form;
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
  if (form == rayleigh_form::bond) {
    // the damping model: moduli beta_i mu_i, beta_i lam_i (padding: 0)
    for (auto* a : {&damp_mu, &damp_lam, &damp_p, &damp_fx, &damp_fy, &damp_tq}) a->assign(stride, Real(0));
    for (std::size_t i = 0; i < n; ++i) {
      damp_mu[i] = damp_beta[i] * mu[i];
      damp_lam[i] = damp_beta[i] * lam[i];
    }
    compute_bond_tiles();
  }
}

// A tile is full when one of its particles has a neighbour (any slot: the
// pair and the pressure terms use the same table; padding slots point at
// the particle itself) with another beta, compared bitwise. Elsewhere the
// bond form's g_beta,i equals beta_i g_i in exact arithmetic (views.hpp,
// damping_view), so the tile runs the particle form's arithmetic; a fast
// tile holding a neighbour of a full tile's particle also writes p_beta.
template <class Real>
void model<Real>::compute_bond_tiles() {
  damp_full.clear();
  if (!bond_damped()) return;
  damp_full.assign(stride / max_lanes, bond_all_full ? tile_full : tile_fast);
  if (bond_all_full) return;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < slots; ++k) {
      const std::size_t j = std::size_t(nbr[slot(k, i)]);
      if (damp_beta[j] != damp_beta[i]) {
        damp_full[i / max_lanes] = tile_full;
        break;
      }
    }
  for (std::size_t i = 0; i < n; ++i) {
    if (damp_full[i / max_lanes] != tile_full) continue;
    for (int k = 0; k < slots; ++k) {
      const std::size_t t = std::size_t(nbr[slot(k, i)]) / max_lanes;
      if (damp_full[t] == tile_fast) damp_full[t] = tile_fast_pbeta;
    }
  }
}

template <class Real>
double model<Real>::bond_full_fraction() const {
  const std::size_t tiles = (n + max_lanes - 1) / max_lanes;
  if (damp_full.empty() || tiles == 0) return 0;
  std::size_t c = 0;
  for (std::size_t t = 0; t < tiles; ++t) c += damp_full[t] == tile_full;
  return double(c) / double(tiles);
}

template <class Real>
material_view<Real> model<Real>::damping_material() const {
  material_view<Real> v = material_data();
  v.mu = damp_mu.data();
  v.lam = damp_lam.data();
  return v;
}

template <class Real>
damping_view<Real> model<Real>::damping() {
  damping_view<Real> d;
  d.alpha = damp_alpha.data();
  d.beta = damp_beta.data();
  d.prev = {gx_prev.data(), gy_prev.data(), gt_prev.data()};
  if (bond_damped()) {
    d.mu = damp_mu.data();
    d.lam = damp_lam.data();
    d.p = damp_p.data();
    d.g = {damp_fx.data(), damp_fy.data(), damp_tq.data()};
    if (!damp_full.empty()) d.full = damp_full.data();
  }
  return d;
}

const char* to_string(surface_correction c) noexcept {
  switch (c) {
    case surface_correction::none: return "none";
    case surface_correction::volume: return "volume";
    case surface_correction::moment: return "moment";
  }
  return "?";
}

// The factors of surface_correction. n_i from the weights exactly as the
// kernels compute them (max(re inv_r0 - 1, 0) in Real, 0 for a slot pointing
// at its own particle), summed in double in slot order; a particle is bulk
// when |n_i - n0| <= 1e-9 n0 (1e-5 in float, whose weights sum to n0 within
// ~1e-6; a missing bond removes at least 0.7 %). Every factor of a bond
// between two bulk particles is exactly 1; f_ij = f_ji bitwise (both ends
// evaluate a symmetric expression of the same doubles).
template <class Real>
void model<Real>::compute_skin() {
  skin_groups.clear();
  if (bond_factor.empty()) return;
  const std::size_t G = stride / max_lanes;
  skin_groups.assign(G, 0);
  for (std::size_t i = 0; i < stride; ++i)
    for (int k = 0; k < slots; ++k) {
      const std::size_t off = slot(k, i);
      if (bond_factor[off] != Real(1) || press_factor[off] != Real(1) || press_factor_j[off] != Real(1))
        skin_groups[i / max_lanes] = 1;
    }
}

template <class Real>
void model<Real>::set_surface_correction(surface_correction c) {
  correction = c;
  skin_groups.clear();
  for (auto* a : {&bond_factor, &press_factor, &press_factor_j}) a->clear();
  if (c == surface_correction::none || n == 0 || slots == 0) return;
  const double tol = (sizeof(Real) == sizeof(float) ? 1e-5 : 1e-9) * n0;
  const Real rr = Real(re);
  auto w_of = [&](std::size_t off) {
    const Real w0 = rr * inv_r0[off] - Real(1);
    return double(w0 > Real(0) ? w0 : Real(0));
  };
  // per particle: n_i, and (moment) H_i = [hxx, hyy, hxy]
  std::vector<double> ni(n, 0.0);
  std::vector<std::array<double, 3>> H(n, {1.0, 1.0, 0.0});
  for (std::size_t i = 0; i < n; ++i) {
    double m4[5] = {0, 0, 0, 0, 0};  // sum w nx^4, nx^3 ny, nx^2 ny^2, nx ny^3, ny^4
    for (int k = 0; k < slots; ++k) {
      const std::size_t off = slot(k, i);
      if (std::size_t(nbr[off]) == i) continue;
      const double w = w_of(off);
      ni[i] += w;
      const double nx = double(r0x[off]) * double(inv_r0[off]), ny = double(r0y[off]) * double(inv_r0[off]);
      m4[0] += w * nx * nx * nx * nx;
      m4[1] += w * nx * nx * nx * ny;
      m4[2] += w * nx * nx * ny * ny;
      m4[3] += w * nx * ny * ny * ny;
      m4[4] += w * ny * ny * ny * ny;
    }
    if (c != surface_correction::moment || std::abs(ni[i] - n0) <= tol) continue;
    // sum_j w (hxx nx^2 + hyy ny^2 + 2 hxy nx ny) (nx^2, ny^2, nx ny) = (n0/2, n0/2, 0)
    const double A[3][3] = {{m4[0], m4[2], 2 * m4[1]}, {m4[2], m4[4], 2 * m4[3]}, {m4[1], m4[3], 2 * m4[2]}};
    const double b[3] = {n0 / dim, n0 / dim, 0};
    const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                       A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                       A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    double scale = 0;
    for (auto& row : A)
      for (double v : row) scale = std::max(scale, std::abs(v));
    if (!(std::abs(det) > 1e-9 * scale * scale * scale)) {
      // a degenerate neighbourhood (a line of particles): the scalar n0 / n_i
      const double g = ni[i] > 0 ? n0 / ni[i] : 1.0;
      H[i] = {g, g, 0.0};
      continue;
    }
    std::array<double, 3> x{};
    for (int col = 0; col < 3; ++col) {  // Cramer's rule
      double M[3][3];
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) M[r][q] = q == col ? b[r] : A[r][q];
      x[std::size_t(col)] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
    H[i] = x;
  }
  std::vector<char> bulk(n);
  for (std::size_t i = 0; i < n; ++i) bulk[i] = std::abs(ni[i] - n0) <= tol;
  for (auto* a : {&bond_factor, &press_factor, &press_factor_j}) a->assign(nbr.size(), Real(1));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < slots; ++k) {
      const std::size_t off = slot(k, i);
      const std::size_t j = std::size_t(nbr[off]);
      if (j == i || j >= n || (bulk[i] && bulk[j])) continue;
      if (c == surface_correction::volume) {
        const Real f = Real(2 * n0 / (ni[i] + ni[j]));
        bond_factor[off] = press_factor[off] = press_factor_j[off] = f;
      } else {
        const double nx = double(r0x[off]) * double(inv_r0[off]), ny = double(r0y[off]) * double(inv_r0[off]);
        // n H n is even in n: j's end (direction -n) gives the same form
        auto quad = [&](const std::array<double, 3>& h) {
          return bulk[&h - H.data()] ? 1.0 : h[0] * nx * nx + h[1] * ny * ny + 2 * h[2] * nx * ny;
        };
        const double ai = quad(H[i]), aj = quad(H[j]);
        press_factor[off] = Real(ai);
        press_factor_j[off] = Real(aj);
        bond_factor[off] = Real(0.5 * (ai + aj));  // not bitwise symmetric yet: see below
      }
    }
  if (c == surface_correction::moment) {
    // f_ij = (a_ij + a_ji) / 2 from the two a as stored in i's slot; j's slot
    // holds the same two values swapped (n H n is even in n), and the sum
    // commutes: f_ij = f_ji bitwise. (Fitting f itself so that every
    // particle's pair moment sum_j f w n n^T is exactly the bulk one, a
    // coupled system solved by Jacobi sweeps, measured worse: Rayleigh
    // -3.7 % instead of -0.5 % at 20 ppw, nu 0.25.)
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < slots; ++k) {
        const std::size_t off = slot(k, i);
        bond_factor[off] = Real(0.5 * (double(press_factor[off]) + double(press_factor_j[off])));
      }
  }
  compute_skin();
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
  if (bond_damped())
    for (auto* a : {&damp_mu, &damp_lam, &damp_p, &damp_fx, &damp_fy, &damp_tq}) P.rows(*a);
  for (int b = 0; b < 2; ++b)
    for (auto* a : {&ux[b], &uy[b], &th[b], &qs[b], &qc[b]}) P.rows(*a);
  // neighbour rows move with their particle; indices are renamed
  P.blocked_indices(nbr, slots);
  for (auto* a : {&r0x, &r0y, &inv_r0}) P.blocked(*a, slots);
  if (!bond_factor.empty())
    for (auto* a : {&bond_factor, &press_factor, &press_factor_j}) P.blocked(*a, slots);
  compute_skin();
  compute_bond_tiles();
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
                      {&a.gx_prev, &b.gx_prev}, {&a.gy_prev, &b.gy_prev}, {&a.gt_prev, &b.gt_prev},
                      {&a.damp_mu, &b.damp_mu}, {&a.damp_lam, &b.damp_lam}, {&a.damp_p, &b.damp_p},
                      {&a.damp_fx, &b.damp_fx}, {&a.damp_fy, &b.damp_fy}, {&a.damp_tq, &b.damp_tq}})
    cv(*s, *d);
  b.damping_form = a.damping_form;
  b.damp_full = a.damp_full;
  b.bond_all_full = a.bond_all_full;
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
  b.correction = a.correction;
  cv(a.bond_factor, b.bond_factor);
  cv(a.press_factor, b.press_factor);
  cv(a.press_factor_j, b.press_factor_j);
  b.skin_groups = a.skin_groups;
  return b;
}

template class model<float>;
template class model<double>;
template model<double> convert<double, float>(const model<float>&);
template model<float> convert<float, double>(const model<double>&);
template model<double> convert<double, double>(const model<double>&);
template model<float> convert<float, float>(const model<float>&);

}  // namespace mpsquake
