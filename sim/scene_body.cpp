// sim/scene_body.cpp: the particles of a scene: the base row, the surface
// particle nearest a receiver, and the body of a scene with failure, gravity
// or a container (its lattice sites and the rigid table), or a biaxial
// specimen (its rigid platens).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mpsquake/sim/run.hpp"

namespace mpsquake {

template <class Real>
std::vector<std::int32_t> base_row(const model<Real>& m) {
  double ymin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.n; ++i)
    ymin = std::min(ymin, m.y0[i]);
  std::vector<std::int32_t> ids;
  for (std::size_t i = 0; i < m.n; ++i)
    if (m.y0[i] < ymin + 0.5 * m.D) ids.push_back(m.id[i]);
  std::sort(ids.begin(), ids.end());
  return ids;
}

template <class Real>
std::int32_t nearest_surface_particle(const model<Real>& m, double x, double y) {
  const int interior = lattice_neighbours(m.re / m.D);
  double best = std::numeric_limits<double>::infinity();
  std::int32_t id = -1;
  for (std::size_t i = 0; i < m.n; ++i) {
    if (m.nbonds[i] >= interior) continue;
    const double d = std::hypot(m.x0[i] - x, m.y0[i] - y);
    // ties (a point midway between two particles): the smaller identity
    if (d < best - 1e-9 * m.D || (std::abs(d - best) <= 1e-9 * m.D && m.id[i] < id)) {
      best = d;
      id = m.id[i];
    }
  }
  if (id < 0 || best > 2 * m.re) {
    std::ostringstream o;
    o << "receiver at (" << x << ", " << y << "): no surface particle within 2 re = " << 2 * m.re
      << " m";
    throw std::invalid_argument(o.str());
  }
  return id;
}

template <class Real>
scene_body<Real> build_scene_body(const scene& sc) {
  const lattice_spec& s = sc.lattice;
  std::vector<material> mats = s.materials;
  lattice_sites ls = lattice_points(s);
  if (ls.points.empty()) throw std::invalid_argument("geometry.domain: no lattice point lies inside it");
  scene_body<Real> out;
  const polygon::box bb = s.domain.bounds();
  out.xmin = bb.xmin;
  out.xmax = bb.xmax;
  out.ymin = bb.ymin;
  out.ymax = bb.ymax;
  out.body_particles = ls.points.size();
  if (sc.container.enabled) {
    // the bottom row's material (the first site: rows go up)
    material t = mats[std::size_t(ls.material.front())];
    t.name = "table";
    t.cohesion = 1e30;  // bonds to the table never slip or break
    mats.push_back(t);
    const int tm = int(mats.size()) - 1;
    const double D = s.D;
    const long jb = ls.site.front()[1];  // the body's bottom row
    for (long j = jb - 2; j < jb; ++j)
      for (long i = long(std::floor(out.xmin / D)) - 2; i <= long(std::ceil(out.xmax / D)) + 1; ++i) {
        const point2 p{D / 2 + double(i) * D, D / 2 + double(j) * D};
        if (p.x < out.xmin - 2 * D || p.x > out.xmax + 2 * D) continue;
        ls.points.push_back(p);
        ls.material.push_back(tm);
      }
  }
  if (sc.biaxial.enabled) {
    // rigid platens: two rows of fixed particles below and two above the
    // specimen, as wide as it, bonded to it (the specimen's elastic
    // constants; bonds that never slip or break), like a container's table
    material t = mats.front();
    t.name = "platen";
    t.cohesion = 1e30;
    mats.push_back(t);
    const int tm = int(mats.size()) - 1;
    const double D = s.D;
    const long nx = std::lround(sc.biaxial.width / D), ny = 2 * nx;
    for (long j : {-2L, -1L, ny, ny + 1})
      for (long i = 0; i < nx; ++i) {
        ls.points.push_back({D / 2 + double(i) * D, D / 2 + double(j) * D});
        ls.material.push_back(tm);
      }
  }
  out.m = build_from_points<Real>(ls.points, ls.material, mats, s.D, s.re_over_D, 0, 0, 0, true,
                                 s.order);
  // the surface correction's factors from the reference configuration (the
  // table included: its bonds to the body are bonds like any other)
  out.m.set_surface_correction(s.surface);
  // identities are the points' order: the table's are >= body_particles
  for (std::size_t i = 0; i < out.m.n; ++i)
    if (std::size_t(out.m.id[i]) >= out.body_particles) {
      out.m.fix(i);
      ++out.table_particles;
    }
  if (!sc.container.enabled && sc.base == base_kind::fixed)
    for (std::int32_t pid : base_row(out.m)) out.m.fix(std::size_t(out.m.index_of_id[std::size_t(pid)]));
  out.m.set_rayleigh(sc.f1_hz, sc.f2_hz, sc.damping_form);
  return out;
}

template scene_body<float> build_scene_body<float>(const scene&);
template scene_body<double> build_scene_body<double>(const scene&);

template std::vector<std::int32_t> base_row<float>(const model<float>&);
template std::vector<std::int32_t> base_row<double>(const model<double>&);
template std::int32_t nearest_surface_particle<float>(const model<float>&, double, double);
template std::int32_t nearest_surface_particle<double>(const model<double>&, double, double);

}  // namespace mpsquake
