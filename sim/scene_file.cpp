// sim/scene_file.cpp: reading and validating TOML scene files (schema in
// docs/scene-files.md): load_scene and parse_scene.
//
// The file is parsed with toml++, the --set overrides are written into the
// parsed table (sim/scene/overrides.cpp), and then every section is read by
// its reader (sim/scene/sections.hpp) through a `table_in`
// (sim/scene/toml_reader.hpp), which first rejects keys the schema does not
// know (with a "did you mean" hint) and then reads each field with its type,
// range and units checked. Nothing is built before the whole scene has been
// read; the first problem found throws a scene_error
//   "<file>[:line:col]: <key path>: expected <what>, got <value>[ (from --set ...)]".
#include "mpsquake/sim/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "scene/sections.hpp"

namespace mpsquake {
namespace {

using namespace scene_io;

bool name_ok(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
  });
}

/// The sections in the order their checks run (see sim/scene/sections.hpp).
scene read_scene(const ctx& c, const toml::table& doc) {
  scene sc;
  const table_in root(c, doc, "", "the scene",
                      {"name", "lattice", "geometry", "materials", "layers", "regions", "rayleigh",
                       "base", "input", "receivers", "run", "output", "failure", "gravity",
                       "container", "collapse", "biaxial"});
  sc.name = root.string("name", "the scene's name (string)");
  if (!name_ok(sc.name))
    root.bad("name", "a name of letters, digits, '-', '_' and '.'", in_quotes(sc.name));
  const table_in lat = read_lattice(root, sc);
  const material_names mats = read_materials(root, sc);  // before the geometry, which names them
  if (has_biaxial(root)) {  // the specimen, its platens and loading (no geometry, no container)
    read_rayleigh(root, sc);
    read_failure(root, sc);
    read_biaxial(root, lat, sc);
    check_rayleigh_form(root, sc);
    read_receivers(root, sc);
    read_run(root, sc);
    read_output(root, sc);
    return sc;
  }
  const table_in geo = read_geometry(root, lat, sc);
  read_layers_and_regions(root, geo, mats, sc);
  read_rayleigh(root, sc);
  read_failure(root, sc);
  read_gravity(root, sc);
  read_container(root, geo, sc);
  check_rayleigh_form(root, sc);
  read_base(root, mats, sc);
  read_input(root, sc);
  read_receivers(root, sc);
  read_collapse(root, sc);
  read_run(root, sc);
  read_output(root, sc);
  return sc;
}

scene parse_impl(const std::string& text, ctx c, std::span<const std::string> overrides) {
  toml::table doc;
  try {
    doc = toml::parse(text, c.source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw scene_error(c.source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": expected valid TOML, got a parse error: " + std::string(e.description()));
  }
  for (const std::string& o : overrides) apply_override(c, doc, o);
  scene sc = read_scene(c, doc);
  sc.text = text;
  sc.overrides.assign(overrides.begin(), overrides.end());
  return sc;
}

/// The text of the scene file, or a scene_error naming its path: a
/// directory, a missing file and one that cannot be read are refused before
/// anything is parsed.
std::string read_scene_text(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (std::filesystem::is_directory(st))
    throw scene_error(name + ": is a directory, expected a scene file (.toml)");
  if (!std::filesystem::exists(st))
    throw scene_error(name + ": expected a readable scene file, got no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int e = errno;
    throw scene_error(name + ": expected a readable scene file, got a file that cannot be opened" +
                      (e ? " (" + std::string(std::strerror(e)) + ")" : std::string()));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw scene_error(name + ": expected a readable scene file, got a read error");
  return ss.str();
}

}  // namespace

scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides) {
  const std::string text = read_scene_text(file);
  ctx c;
  c.source = file.string();
  c.dir = file.parent_path();
  scene sc = parse_impl(text, std::move(c), overrides);
  sc.path = file;
  return sc;
}

scene parse_scene(const std::string& text, const std::string& source,
                  std::span<const std::string> overrides) {
  ctx c;
  c.source = source;
  return parse_impl(text, std::move(c), overrides);
}

}  // namespace mpsquake
