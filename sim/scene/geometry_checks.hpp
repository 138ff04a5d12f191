// sim/scene/geometry_checks.hpp: the geometry of a scene as read (private to
// sim/): simple polygons, bounding boxes, lattice alignment and the shape a
// container needs.
#pragma once
#include <limits>
#include <string_view>

#include "toml_reader.hpp"

namespace mpsquake::scene_io {

/// Is v a multiple of D (to 1e-9 relative)?
bool is_multiple(double v, double D);

/// The polygon at key `k` of `t`: a simple polygon (at least 3 vertices, no
/// repeated neighbours, edges meeting only at their shared vertex, an area).
polygon read_polygon(const table_in& t, std::string_view k);

/// A container's table is the domain's bottom edge over its whole width, its
/// walls the vertical edges rising from both ends of it (refused at
/// geometry.domain otherwise).
void check_container_domain(const table_in& geo, const polygon& p, const polygon::box& b);

}  // namespace mpsquake::scene_io
