// sim/scene/sections.hpp: one reader per section of a scene file (private to
// sim/; the schema is docs/scene-files.md). read_scene (sim/scene_file.cpp)
// calls them in this order, which is the order the checks run in (the first
// problem found is the one reported): a later section may refer to what an
// earlier one read (the materials by name, the domain, gravity, the
// container, the base, the receivers).
//
//   [lattice]                       read_lattice.cpp
//   [[materials]], [rayleigh]       read_materials.cpp
//   [geometry], [[layers]], [[regions]]   read_geometry.cpp
//   [failure], [gravity], [container], [collapse]   read_failure.cpp
//   [base], [input] (motions: read_motion.cpp)      read_base.cpp
//   [[receivers]], [run], [output]  read_run.cpp
//   [biaxial] (in place of [geometry] and what follows it)  read_biaxial.cpp
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "toml_reader.hpp"

namespace mpsquake::scene_io {

/// The materials' names in the file's order, for the keys that name one.
struct material_names {
  std::vector<std::string> names;
  /// Index of the material named `name` (the string value of `k` in `t`);
  /// refused at `k`, with the names and a hint, if there is none.
  int lookup(const table_in& t, std::string_view k, const std::string& name) const;
};

/// [lattice]: D, offset_m, re_over_D, precision, order. The table is
/// returned for the checks of D against the domain (read_geometry).
table_in read_lattice(const table_in& root, scene& sc);

/// [[materials]] into sc.lattice.materials (at least one, names unique).
material_names read_materials(const table_in& root, scene& sc);
/// [rayleigh]: required when a material is damped; f1 < f2.
void read_rayleigh(const table_in& root, scene& sc);
/// rayleigh.form = "bond" refused with failure, gravity or a container.
void check_rayleigh_form(const table_in& root, const scene& sc);

/// [geometry]: the domain (a simple polygon), D against its size, periodic
/// x. The table is returned for later sections (default_material, the
/// container's shape).
table_in read_geometry(const table_in& root, const table_in& lat, scene& sc);
/// [[layers]] (or geometry.default_material) and [[regions]] into regions of
/// the lattice.
void read_layers_and_regions(const table_in& root, const table_in& geo,
                             const material_names& mats, scene& sc);

/// [failure]: enabled, skin_over_D.
void read_failure(const table_in& root, scene& sc);
/// [gravity]: g_m_s2 or N, the static stage's limits.
void read_gravity(const table_in& root, scene& sc);
/// [container]: enabled, table_x (after [gravity]: the amplitude limit
/// scales with g; the domain must have a table and walls).
void read_container(const table_in& root, const table_in& geo, scene& sc);
/// [collapse]: a receiver and a threshold (after [[receivers]]).
void read_collapse(const table_in& root, scene& sc);

/// [base]: kind and medium (after [container]: with a container the base is
/// the table).
void read_base(const table_in& root, const material_names& mats, scene& sc);
/// [input]: x and y motions of the 2E input (after [base]).
void read_input(const table_in& root, scene& sc);

/// [[receivers]]: names usable as CSV column heads, unique; points in the
/// domain.
void read_receivers(const table_in& root, scene& sc);
/// [run]: duration_s, dt_factor.
void read_run(const table_in& root, scene& sc);
/// [output]: sample_dt_s, snapshot_dt_s (after [run]).
void read_output(const table_in& root, scene& sc);

/// Whether the scene has a [biaxial] section.
bool has_biaxial(const table_in& root);
/// [biaxial]: the specimen (its domain and material: in place of
/// [geometry], [[layers]], [[regions]]), refuses the sections a biaxial scene
/// has no use for, and sets the duration (run.duration_s is then refused).
void read_biaxial(const table_in& root, const table_in& lat, scene& sc);

// --- motion tables (read_motion.cpp)

/// The stages of a stepped-sine motion as read (for the collapse report).
struct stepped_sine_params {
  double frequency = 0;
  std::vector<sine_stage> stages;
  double t_start = 0;
};

/// Limits of a motion: |amplitude| <= max_amplitude (m/s2), described as
/// `amplitude_what` in messages.
struct motion_limits {
  std::string what = "an input motion";  ///< "an input motion", "a table motion"
  double max_amplitude = 100;
  std::string amplitude_what = "an amplitude |A| <= 100 m/s2 (about 10 g)";
};

/// One motion table (input.x, input.y, container.table_x) at `dir_key` of
/// `parent` (null if there is none); `stepped`, when given, receives a
/// stepped sine's stages.
std::shared_ptr<const motion> read_motion(const table_in& parent, std::string_view dir_key,
                                          const motion_limits& lim = {},
                                          std::optional<stepped_sine_params>* stepped = nullptr);

}  // namespace mpsquake::scene_io
