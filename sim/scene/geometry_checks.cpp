// sim/scene/geometry_checks.cpp: simple polygons, bounding boxes, lattice
// alignment and the container's shape (see geometry_checks.hpp).
#include "geometry_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mpsquake::scene_io {
namespace {

double cross(point2 o, point2 a, point2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool segments_meet(point2 p1, point2 p2, point2 q1, point2 q2) {
  auto sgn = [](double v) { return (v > 0) - (v < 0); };
  const int d1 = sgn(cross(q1, q2, p1)), d2 = sgn(cross(q1, q2, p2));
  const int d3 = sgn(cross(p1, p2, q1)), d4 = sgn(cross(p1, p2, q2));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto on = [](point2 a, point2 b, point2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
  };
  return (d1 == 0 && on(q1, q2, p1)) || (d2 == 0 && on(q1, q2, p2)) ||
         (d3 == 0 && on(p1, p2, q1)) || (d4 == 0 && on(p1, p2, q2));
}

}  // namespace

/// A simple polygon: at least 3 vertices, no repeated neighbours, edges
/// meeting only at their shared vertex, an area.
polygon read_polygon(const table_in& t, std::string_view k) {
  const ctx& c = t.context();
  const std::string what = "a polygon: an array of at least 3 points [x, y] (m)";
  const toml::array* a = t.opt_array(k, what);
  if (!a) t.missing(k, what);
  if (a->size() < 3) t.bad(k, what, describe(*a));
  polygon p;
  for (std::size_t i = 0; i < a->size(); ++i)
    p.vertices.push_back(read_point(c, *a->get(i), elem(t.key(k), i)));
  const std::size_t n = p.vertices.size();
  auto at = [&](std::size_t i) -> std::string {
    std::string v = "(";  // (appended piecewise: "(" + std::string trips g++ 12's -Wrestrict)
    v += num(p.vertices[i].x);
    v += ", ";
    v += num(p.vertices[i].y);
    v += ")";
    return v;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (p.vertices[i].x == p.vertices[j].x && p.vertices[i].y == p.vertices[j].y)
      fail(c, a->get(j), elem(t.key(k), j), "a vertex different from the one before it",
           at(j) + " twice");
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
      if (segments_meet(p.vertices[i], p.vertices[(i + 1) % n], p.vertices[j],
                        p.vertices[(j + 1) % n]))
        fail(c, a->get(j), elem(t.key(k), j),
             "a simple polygon (edges meeting only at their shared vertices)",
             "the edge " + at(j) + "-" + at((j + 1) % n) + " meeting the edge " + at(i) + "-" +
                 at((i + 1) % n));
    }
  if (!(p.area() > 0)) t.bad(k, "a polygon with an area", "collinear vertices");
  return p;
}

bool is_multiple(double v, double D) {
  const double r = v / D;
  return std::abs(r - std::round(r)) <= 1e-9 * std::max(1.0, std::abs(r));
}

void check_container_domain(const table_in& geo, const polygon& p, const polygon::box& b) {
  const std::size_t n = p.vertices.size();
  auto find = [&](double x, double y) {
    for (std::size_t i = 0; i < n; ++i)
      if (p.vertices[i].x == x && p.vertices[i].y == y) return i;
    return n;
  };
  const std::size_t i = find(b.xmin, b.ymin), j = find(b.xmax, b.ymin);
  const std::string what =
      "a domain whose bottom edge spans its whole width (the shaking table, from (" +
      num(b.xmin) + ", " + num(b.ymin) + ") to (" + num(b.xmax) + ", " + num(b.ymin) +
      ")) with vertical edges rising from both its ends (the walls), as container.enabled = true "
      "needs";
  if (i == n || j == n)
    geo.bad("domain", what, "no vertex at the corner (" + num(i == n ? b.xmin : b.xmax) + ", " +
                                num(b.ymin) + ")");
  const std::size_t next_i = (i + 1) % n, prev_i = (i + n - 1) % n;
  std::size_t other_i, other_j;  // the neighbours of the bottom corners off the bottom edge
  if (next_i == j) {
    other_i = prev_i;
    other_j = (j + 1) % n;
  } else if (prev_i == j) {
    other_i = next_i;
    other_j = (j + n - 1) % n;
  } else {
    geo.bad("domain", what, "the corners joined by more than one edge (a bottom that is not flat)");
  }
  auto at = [&](std::size_t k) {
    std::string o(1, '(');
    o += num(p.vertices[k].x);
    o += ", ";
    o += num(p.vertices[k].y);
    return o + ')';
  };
  if (p.vertices[other_i].x != b.xmin)
    geo.bad("domain", what, "the edge " + at(i) + "-" + at(other_i) + " (not vertical)");
  if (p.vertices[other_j].x != b.xmax)
    geo.bad("domain", what, "the edge " + at(j) + "-" + at(other_j) + " (not vertical)");
}

}  // namespace mpsquake::scene_io
