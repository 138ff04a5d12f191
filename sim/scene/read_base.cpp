// sim/scene/read_base.cpp: [base], the bottom row of particles (free, fixed,
// or viscous over a medium), and [input], the incident motions of the 2E
// input of a viscous base.
#include "sections.hpp"

namespace mpsquake::scene_io {
namespace {

const char* kind_name(base_kind k) {
  switch (k) {
    case base_kind::free: return "free";
    case base_kind::fixed: return "fixed";
    case base_kind::viscous: return "viscous";
  }
  return "?";
}

}  // namespace

// With a container the base is the table, bonded to the body: "fixed" or
// left out.
void read_base(const table_in& root, const material_names& mats, scene& sc) {
  const ctx& c = root.context();
  std::string kind;
  const toml::table* bt = root.opt_table("base", "a [base] table");
  if (!bt && !sc.container.enabled) root.missing("base", "a [base] table");
  if (bt) {
    const table_in base(c, *bt, "base", "[base]", {"kind", "medium"});
    if (sc.container.enabled) {
      kind = base.opt_string("kind", "\"fixed\" or no kind with a container").value_or("fixed");
      if (kind != "fixed")
        base.bad("kind",
                 "\"fixed\" or no kind with container.enabled = true (the base is the shaking "
                 "table, bonded to the body)",
                 in_quotes(kind));
    } else {
      kind = base.string("kind", "\"free\", \"fixed\" or \"viscous\"");
    }
    if (kind == "free")
      sc.base = base_kind::free;
    else if (kind == "fixed")
      sc.base = base_kind::fixed;
    else if (kind == "viscous")
      sc.base = base_kind::viscous;
    else
      base.bad("kind", "\"free\", \"fixed\" or \"viscous\"",
               in_quotes(kind) + suggestion(kind, {"free", "fixed", "viscous"}));
    if (auto medium = base.opt_string("medium", "the material below the base (string)"))
      sc.base_medium = mats.lookup(base, "medium", *medium);
    else if (sc.base == base_kind::viscous)
      base.missing("medium",
                   "the material below a viscous base (its rho Vp and rho Vs make the dashpots)");
  } else {
    sc.base = base_kind::fixed;
  }
}

void read_input(const table_in& root, scene& sc) {
  const ctx& c = root.context();
  const std::string kind = kind_name(sc.base);  // of the base
  if (const toml::table* it = root.opt_table("input", "an [input] table")) {
    const table_in in(c, *it, "input", "[input]", {"x", "y"});
    sc.input_x = read_motion(in, "x");
    sc.input_y = read_motion(in, "y");
    if (sc.container.enabled && (sc.input_x || sc.input_y))
      in.bad(sc.input_x ? "x" : "y",
             "no input motion with container.enabled = true (the table motion "
             "container.table_x drives the scene)",
             "a motion");
    if (sc.base != base_kind::viscous && (sc.input_x || sc.input_y))
      in.bad(sc.input_x ? "x" : "y",
             "no input motion unless base.kind = \"viscous\" (the 2E input of the viscous base)",
             "a motion with base.kind = " + in_quotes(kind));
  }
}

}  // namespace mpsquake::scene_io
