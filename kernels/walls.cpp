// kernels/walls.cpp: plane-wall contacts (mpsquake/contacts.hpp, "Plane
// walls"). Serial and in a fixed order, so the forces do not depend on the
// thread count.
#include <algorithm>
#include <cmath>
#include <utility>

#include "mpsquake/contacts.hpp"

namespace mpsquake {

template <class Real>
void wall_candidates(plane_wall& wl, const contact_geometry<Real>& g, const state_view<Real>& s,
                     std::size_t n, double D, double skin) {
  wl.near.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!g.real[i] || g.fixed[i]) continue;
    const double x = g.x0[i] + double(s.ux[i]) - wl.px, y = g.y0[i] + double(s.uy[i]) - wl.py;
    if (x * wl.nx + y * wl.ny < 0.5 * D + skin) wl.near.push_back(std::int32_t(i));
  }
}

template <class Real>
wall_counts wall_pass(std::span<plane_wall> walls, const double* x0, const double* y0,
                      const state_view<Real>& s, const Real* mu, double k_normal, double D,
                      double re, const force_view<Real>& f) {
  const double r = 0.5 * D;
  const double w = std::max(re / D - 1.0, 0.0);
  const double kcoef = k_normal * w / (D * D);
  wall_counts c;
  for (plane_wall& wl : walls) {
    std::vector<std::int32_t> active;
    std::vector<double> anchor;
    std::size_t q = 0;  // walks wl.active (sorted) alongside wl.near (sorted)
    for (std::int32_t ii : wl.near) {
      const std::size_t i = std::size_t(ii);
      while (q < wl.active.size() && wl.active[q] < ii) ++q;
      const bool was = q < wl.active.size() && wl.active[q] == ii;
      const double x = x0[i] + double(s.ux[i]) - wl.px, y = y0[i] + double(s.uy[i]) - wl.py;
      const double d = x * wl.nx + y * wl.ny;  // centre's distance from the wall
      const double delta = r - d;
      if (!(delta > 0)) continue;  // not touching (or released)
      const double t = -x * wl.ny + y * wl.nx;  // tangential coordinate
      double a = was ? wl.anchor[q] : t;
      const double k = kcoef * double(mu[i]);
      const double fn = k * delta;
      double ft = -k * (t - a);
      const double cap = wl.tanphi * fn;
      if (std::abs(ft) > cap) {
        ft = ft > 0 ? cap : -cap;
        a = t + ft / k;  // the anchor slides: -k (t - a) = ft
        ++c.slipping;
      }
      f.fx[i] = f.fx[i] + Real(fn * wl.nx - ft * wl.ny);
      f.fy[i] = f.fy[i] + Real(fn * wl.ny + ft * wl.nx);
      active.push_back(ii);
      anchor.push_back(a);
    }
    wl.active = std::move(active);
    wl.anchor = std::move(anchor);
    c.contacts += std::int64_t(wl.active.size());
  }
  return c;
}

void wall_rename(plane_wall& wl, const particle_permutation& p) {
  std::vector<std::pair<std::int32_t, double>> act;
  act.reserve(wl.active.size());
  for (std::size_t q = 0; q < wl.active.size(); ++q) act.push_back({p.index(wl.active[q]), wl.anchor[q]});
  std::sort(act.begin(), act.end());
  wl.active.clear();
  wl.anchor.clear();
  for (auto& [i, a] : act) {
    wl.active.push_back(i);
    wl.anchor.push_back(a);
  }
}

#define MPSQUAKE_INST(R)                                                                         \
  template void wall_candidates<R>(plane_wall&, const contact_geometry<R>&, const state_view<R>&, \
                                   std::size_t, double, double);                                 \
  template wall_counts wall_pass<R>(std::span<plane_wall>, const double*, const double*,        \
                                    const state_view<R>&, const R*, double, double, double,      \
                                    const force_view<R>&);
MPSQUAKE_INST(float)
MPSQUAKE_INST(double)
#undef MPSQUAKE_INST

}  // namespace mpsquake
