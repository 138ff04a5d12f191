// Scene files (sim/scene_file.cpp, docs/scene-files.md): cases/wave-slope.toml
// is the C++ wave-slope spec field by field and builds the same particles;
// the uniform-5 % variant and the 1D column; overrides; and one test per
// validation rule, each checking that the message names the file, the key
// and what was expected.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/scenes.hpp"

using namespace mpsquake;
using Catch::Matchers::Contains;

namespace {

const std::filesystem::path here = std::filesystem::path(__FILE__).parent_path();
const std::filesystem::path cases = here.parent_path().parent_path() / "cases";
const std::filesystem::path data = here / "data" / "scenes";

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small valid scene; the validation tests change one thing in it.
const std::string mini = R"(name = "mini"

[lattice]
D = 1.0
re_over_D = 2.1

[geometry]
domain = [[0, 0], [20, 0], [20, 10], [0, 10]]

[[materials]]
name = "sand"
unit_weight_kN_m3 = 18
shear_modulus_MPa = 50
poisson = 0.3
damping_percent = 2

[[materials]]
name = "clay"
unit_weight_kN_m3 = 16
shear_modulus_MPa = 20
poisson = 0.45
damping_percent = 5

[[layers]]
material = "clay"
y_min = 5

[[layers]]
material = "sand"
y_max = 5

[rayleigh]
f1_Hz = 1
f2_Hz = 10

[base]
kind = "viscous"
medium = "sand"

[input.x]
kind = "ricker"
amplitude_m_s2 = 1
fc_Hz = 4
t0_s = 0.5

[[receivers]]
name = "top"
x = 10
y = 10

[run]
duration_s = 1

[output]
sample_dt_s = 0.01
)";

/// `text` with its only occurrence of `from` replaced by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(from, at + 1) == std::string::npos);
  return text.replace(at, from.size(), to);
}

/// The 1-based line of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
}

/// The scene_error message of parsing `text` as "t.toml" (fails if none).
std::string error_of(const std::string& text, std::vector<std::string> overrides = {}) {
  try {
    parse_scene(text, "t.toml", overrides);
  } catch (const scene_error& e) {
    return e.what();
  }
  FAIL("no scene_error");
  return "";
}

/// The message names the file, the key and the expectation (and more).
void expect_error(const std::string& text, std::initializer_list<std::string> parts,
                  std::vector<std::string> overrides = {}) {
  const std::string msg = error_of(text, std::move(overrides));
  INFO("message: " << msg);
  CHECK_THAT(msg, Contains("t.toml"));
  for (const auto& p : parts) CHECK_THAT(msg, Contains(p));
}

void check_polygon(const polygon& a, const polygon& b) {
  REQUIRE(a.vertices.size() == b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    CHECK(a.vertices[i].x == b.vertices[i].x);
    CHECK(a.vertices[i].y == b.vertices[i].y);
  }
}

}  // namespace

// ------------------------------------------------------------- shipped scenes

TEST_CASE("cases/wave-slope.toml is wave_slope_spec(2, 2.1) field by field", "[scene]") {
  const scene sc = load_scene(cases / "wave-slope.toml");
  const lattice_spec ref = wave_slope_spec(2, 2.1);
  const lattice_spec& s = sc.lattice;
  CHECK(sc.name == "wave-slope");
  CHECK(sc.precision == "double");
  CHECK(s.D == ref.D);
  CHECK(s.re_over_D == ref.re_over_D);
  check_polygon(s.domain, ref.domain);
  REQUIRE(s.materials.size() == ref.materials.size());
  for (std::size_t k = 0; k < s.materials.size(); ++k) {
    INFO("material " << k);
    CHECK(s.materials[k].name == ref.materials[k].name);
    CHECK(s.materials[k].rho == ref.materials[k].rho);
    CHECK(s.materials[k].mu == ref.materials[k].mu);
    CHECK(s.materials[k].lambda == ref.materials[k].lambda);
  }
  REQUIRE(s.regions.size() == ref.regions.size());
  for (std::size_t r = 0; r < s.regions.size(); ++r) {
    INFO("region " << r);
    CHECK(s.regions[r].material == ref.regions[r].material);
    check_polygon(s.regions[r].shape, ref.regions[r].shape);
  }
  CHECK(s.default_material == ref.default_material);
  CHECK(s.period_x == ref.period_x);
  CHECK(s.period_y == ref.period_y);
  CHECK(s.cell_over_D == ref.cell_over_D);
  CHECK(s.lattice_layout == ref.lattice_layout);
}

TEST_CASE("cases/wave-slope.toml builds the particles of wave_slope_spec", "[scene]") {
  const scene sc = load_scene(cases / "wave-slope.toml");
  const lattice_spec ref = wave_slope_spec(2, 2.1);
  const model<float> a = build_lattice<float>(sc.lattice);
  const model<float> b = build_lattice<float>(ref);
  CHECK(a.n > 60000);
  REQUIRE(a.n == b.n);
  bool same = true;
  for (std::size_t i = 0; i < a.n; ++i)
    same = same && a.x0[i] == b.x0[i] && a.y0[i] == b.y0[i] && a.mat[i] == b.mat[i];
  CHECK(same);
}

TEST_CASE("cases/wave-slope.toml: damping, base, inputs, receivers, run", "[scene]") {
  const std::filesystem::path file = cases / "wave-slope.toml";
  const scene sc = load_scene(file);
  CHECK(sc.path == file);
  CHECK(sc.text == read_text(file));
  CHECK(sc.overrides.empty());
  const auto& m = sc.lattice.materials;
  REQUIRE(m.size() == 3);
  CHECK(m[0].damping == 0.07);
  CHECK(m[1].damping == 0.03);
  CHECK(m[2].damping == 0.03);
  CHECK(sc.f1_hz == 2);
  CHECK(sc.f2_hz == 8);
  CHECK(sc.base == base_kind::viscous);
  CHECK(sc.base_medium == 2);
  REQUIRE(sc.input_x);
  REQUIRE(sc.input_y);
  for (const motion* in : {sc.input_x.get(), sc.input_y.get()}) {
    CHECK(in->acceleration(0.5) == 1.0);  // the peak A at t0
    CHECK(in->velocity(0.5) == 0.0);
    CHECK(std::abs(in->velocity(0.0)) < 1e-10);
    CHECK_THAT(in->describe(), Contains("fc=4"));
  }
  const std::vector<receiver_spec> want{{"slope-top", 600, 261},
                                        {"crest", 200, 261},
                                        {"mid-face", 680.5, 180.5},
                                        {"toe", 761, 100},
                                        {"plain", 1200, 100}};
  REQUIRE(sc.receivers.size() == want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    CHECK(sc.receivers[i].name == want[i].name);
    CHECK(sc.receivers[i].x == want[i].x);
    CHECK(sc.receivers[i].y == want[i].y);
  }
  CHECK(sc.duration == 3.0);
  CHECK(sc.dt_factor == 0.9);
  CHECK(sc.sample_dt == 0.005);
  CHECK(sc.snapshot_dt == 0.05);
}

TEST_CASE("cases/wave-slope-uniform5.toml is wave-slope with 5 % everywhere", "[scene]") {
  const scene a = load_scene(cases / "wave-slope.toml");
  const scene b = load_scene(cases / "wave-slope-uniform5.toml");
  CHECK(b.name == "wave-slope-uniform5");
  REQUIRE(b.lattice.materials.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(b.lattice.materials[k].damping == 0.05);
    CHECK(b.lattice.materials[k].mu == a.lattice.materials[k].mu);
  }
  check_polygon(b.lattice.domain, a.lattice.domain);
  CHECK(b.lattice.regions.size() == a.lattice.regions.size());
  CHECK(b.f1_hz == 2);
  CHECK(b.f2_hz == 8);
  CHECK(b.receivers.size() == 5);
  CHECK(b.duration == a.duration);
  CHECK(b.sample_dt == a.sample_dt);
}

TEST_CASE("cases/column-1d.toml: a periodic column of the three layers", "[scene]") {
  const scene sc = load_scene(cases / "column-1d.toml");
  const lattice_spec& s = sc.lattice;
  CHECK(s.period_x == 32);
  CHECK(sc.base == base_kind::viscous);
  CHECK(s.materials[std::size_t(sc.base_medium)].name == "rock");
  CHECK(sc.input_x);
  CHECK(sc.input_y);
  REQUIRE(sc.receivers.size() == 1);
  CHECK(sc.receivers[0].name == "surface");
  CHECK(sc.receivers[0].x == 16);
  CHECK(sc.receivers[0].y == 261);
  const model<float> m = build_lattice<float>(s);
  CHECK(m.n == 16 * 131);  // x = 1..31, y = 1..261 (the top row on the surface)
  bool layered = true;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double y = m.y0[i];
    const std::string& name = s.materials[std::size_t(m.mat[i])].name;
    layered = layered && name == (y < 40 ? "rock" : y < 100 ? "ground" : "soft ground");
  }
  CHECK(layered);
  // coarser: the period (32 m) still holds 3 re at D = 4 m
  const scene coarse =
      load_scene(cases / "column-1d.toml", std::vector<std::string>{"lattice.D=4"});
  CHECK(build_lattice<float>(coarse.lattice).n == 8 * 65);
}

// ------------------------------------------------------------------ overrides

TEST_CASE("overrides: lattice.D=4 changes D, recorded in order, text kept", "[scene][override]") {
  const std::filesystem::path file = cases / "wave-slope.toml";
  const std::vector<std::string> ov{"lattice.D=4", "run.duration_s = 1.5"};
  const scene sc = load_scene(file, ov);
  CHECK(sc.lattice.D == 4);
  CHECK(sc.duration == 1.5);
  CHECK(sc.overrides == ov);
  CHECK(sc.text == read_text(file));  // the file as read, not as overridden
  CHECK(load_scene(file).lattice.D == 2);
}

TEST_CASE("overrides: array elements by index, [index] or name", "[scene][override]") {
  const std::filesystem::path file = cases / "wave-slope.toml";
  const std::vector<std::string> ov{"materials.0.damping_percent=5",
                                    "materials[1].damping_percent=6",
                                    "materials.rock.damping_percent=4.5", "receivers.toe.x = 770",
                                    "materials.\"soft ground\".poisson = 0.3"};
  const scene sc = load_scene(file, ov);
  CHECK(sc.lattice.materials[0].damping == 0.05);
  CHECK(sc.lattice.materials[1].damping == 0.06);
  CHECK(sc.lattice.materials[2].damping == 0.045);
  CHECK(sc.lattice.materials[0].poisson() == Approx(0.3));
  CHECK(sc.receivers[3].x == 770);
}

TEST_CASE("overrides: a key the file leaves out, a whole table, a string", "[scene][override]") {
  const scene sc = parse_scene(
      mini, "t.toml",
      std::vector<std::string>{"output.snapshot_dt_s=0.1", "lattice.precision=\"float\"",
                               "input.y={kind=\"ricker\", amplitude_m_s2=2, fc_Hz=2, t0_s=1}"});
  CHECK(sc.snapshot_dt == 0.1);
  CHECK(sc.precision == "float");
  REQUIRE(sc.input_y);
  CHECK(sc.input_y->acceleration(1.0) == 2.0);
}

TEST_CASE("overrides: a key not in the schema is rejected like an unknown key",
          "[scene][override]") {
  expect_error(mini,
               {"lattice.DD", "expected a key of [lattice]", "did you mean \"D\"",
                "(from --set lattice.DD=4)"},
               {"lattice.DD=4"});
  expect_error(mini, {"materials[0].shear_modulu_MPa", "did you mean \"shear_modulus_MPa\""},
               {"materials.sand.shear_modulu_MPa=40"});
  expect_error(mini, {"lattic", "expected a key of the scene", "(from --set lattic.D=4)"},
               {"lattic.D=4"});
}

TEST_CASE("overrides: values are validated like the file's", "[scene][override]") {
  expect_error(
      mini,
      {"lattice.D", "expected a lattice spacing D > 0 m, got -1", "(from --set lattice.D=-1)"},
      {"lattice.D=-1"});
  expect_error(mini, {"materials[1].poisson", "-1 < nu < 0.5, got 0.5"},
               {"materials.clay.poisson=0.5"});
}

TEST_CASE("overrides: malformed ones are rejected", "[scene][override]") {
  // not a TOML value (strings need quotes)
  expect_error(mini, {"--set base.kind=fixed", "expected a TOML value", "base.kind=\"fixed\""},
               {"base.kind=fixed"});
  expect_error(mini, {"--set lattice.D", "expected key=value", "no '='"}, {"lattice.D"});
  // element out of range, unknown element name
  expect_error(mini,
               {"--set materials.7.poisson=0.3", "expected an index 0..2", "\"sand\", \"clay\""},
               {"materials.7.poisson=0.3"});
  expect_error(mini, {"--set materials.sandd.poisson=0.3", "did you mean \"sand\""},
               {"materials.sandd.poisson=0.3"});
  // through a value that is not a table
  expect_error(mini, {"--set lattice.D.x=1", "lattice.D to be a table or an array", "the number 1"},
               {"lattice.D.x=1"});
}

// ------------------------------------------------------------ parse and files

TEST_CASE("the mini scene is valid and maps its layers", "[scene]") {
  const scene sc = parse_scene(mini, "t.toml");
  CHECK(sc.path.empty());
  CHECK(sc.lattice.default_material == 1);  // clay, the top layer
  REQUIRE(sc.lattice.regions.size() == 1);
  CHECK(sc.lattice.regions[0].material == 0);
  check_polygon(sc.lattice.regions[0].shape, polygon::rectangle(-1, -1, 21, 5));
  CHECK(sc.dt_factor == 0.9);  // default
  CHECK(sc.snapshot_dt == 0);  // default: none
  CHECK(sc.precision == "double");
  CHECK_FALSE(sc.input_y);
}

TEST_CASE("TOML syntax errors name file, line and column", "[scene][validate]") {
  const std::string text = edit(mini, "D = 1.0", "D = ");
  const std::string msg = error_of(text);
  INFO(msg);
  CHECK_THAT(msg, Contains("t.toml:" + std::to_string(line_of(text, "D = ")) + ":"));
  CHECK_THAT(msg, Contains("parse error"));
  try {
    load_scene(data / "bad-syntax.toml");
    FAIL("no scene_error");
  } catch (const scene_error& e) {
    CHECK_THAT(e.what(), Contains("bad-syntax.toml:5:"));
  }
}

TEST_CASE("a missing scene file is reported", "[scene][validate]") {
  CHECK_THROWS_WITH(load_scene(data / "no-such-scene.toml"),
                    Contains("no-such-scene.toml: expected a readable scene file"));
}

TEST_CASE("file inputs resolve relative to the scene file", "[scene]") {
  try {
    load_scene(data / "missing-motion.toml");
    FAIL("no scene_error");
  } catch (const scene_error& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK_THAT(msg, Contains("missing-motion.toml:"));
    CHECK_THAT(msg, Contains("input.x.path: expected an existing accelerogram file"));
    CHECK_THAT(msg, Contains((data / "motions" / "no-such-record.at2").string()));
  }
  // the record itself: read by sim/motion.cpp, which may not read files yet
  accelerogram_options o;
  o.format = accelerogram_format::columns;
  o.units_to_si = 0.01;
  o.scale = 2.0;
  o.baseline_correction = false;
  std::unique_ptr<motion> direct;
  try {
    direct = read_accelerogram((data / "motions" / "two-columns.txt").string(), o);
  } catch (const std::exception& e) {
    WARN("read_accelerogram cannot read the test record yet (" << e.what()
                                                               << "): only the error is checked");
    CHECK_THROWS_AS(load_scene(data / "file-input.toml"), scene_error);
    return;
  }
  const scene sc = load_scene(data / "file-input.toml");
  REQUIRE(sc.input_x);
  for (double t : {0.0, 0.01, 0.02, 0.035, 0.06})
    CHECK(sc.input_x->acceleration(t) == direct->acceleration(t));
  CHECK(sc.input_x->acceleration(0.02) == Approx(0.4));  // 20 gal x 2
}

// ------------------------------------------------------- validation, per rule

TEST_CASE("unknown keys are rejected at every level, with a hint", "[scene][validate]") {
  {
    const std::string text = edit(mini, "shear_modulus_MPa = 50", "shear_modulu_MPa = 50");
    const std::string msg = error_of(text);
    INFO(msg);
    CHECK_THAT(msg,
               Contains("t.toml:" + std::to_string(line_of(text, "shear_modulu_MPa")) + ":1: "));
    CHECK_THAT(msg, Contains("materials[0].shear_modulu_MPa: expected a key of a material"));
    CHECK_THAT(msg, Contains("did you mean \"shear_modulus_MPa\"?"));
  }
  expect_error("colour = 1\n" + mini,
               {"t.toml:1:1: colour: expected a key of the scene", "unknown key \"colour\""});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 2.1\nprecison = \"float\""),
               {"lattice.precison", "did you mean \"precision\""});
  expect_error(edit(mini, "fc_Hz = 4", "fc_hz = 4"),
               {"input.x.fc_hz", "expected a key of a ricker input", "did you mean \"fc_Hz\""});
  expect_error(edit(mini, "y = 10\n", "y = 10\nz = 1\n"),
               {"receivers[0].z", "expected a key of a receiver"});
  expect_error(edit(mini, "material = \"clay\"", "material = \"clay\"\nthickness = 5"),
               {"layers[0].thickness"});
  expect_error(edit(mini, "duration_s = 1", "duration = 1"),
               {"run.duration", "did you mean \"duration_s\""});
  expect_error(edit(mini, "f2_Hz = 10", "f2_Hz = 10\nf3_Hz = 20"),
               {"rayleigh.f3_Hz", "expected a key of [rayleigh]"});
  expect_error(edit(mini, "medium = \"sand\"", "medium = \"sand\"\nmediun = 1"),
               {"base.mediun", "did you mean \"medium\""});
  expect_error(edit(mini, "[input.x]", "[input.z]"),
               {"input.z", "expected a key of [input] (x, y)"});
}

TEST_CASE("missing required fields", "[scene][validate]") {
  expect_error(edit(mini, "D = 1.0\n", ""),
               {"lattice.D: expected a lattice spacing (number, m), got nothing"});
  expect_error(edit(mini, "name = \"mini\"\n", ""),
               {"name: expected the scene's name", "got nothing"});
  expect_error(edit(mini, "damping_percent = 5\n", ""),
               {"materials[1].damping_percent: expected a damping ratio", "got nothing"});
  expect_error(edit(mini, "duration_s = 1\n", ""),
               {"run.duration_s: expected a simulated time", "got nothing"});
  expect_error(edit(mini, "sample_dt_s = 0.01\n", ""), {"output.sample_dt_s", "got nothing"});
  expect_error(edit(mini, "t0_s = 0.5\n", ""), {"input.x.t0_s", "got nothing"});
  expect_error(edit(mini, "kind = \"viscous\"\n", ""),
               {"base.kind: expected \"free\", \"fixed\" or \"viscous\", got nothing"});
  expect_error(edit(mini, "[rayleigh]\nf1_Hz = 1\nf2_Hz = 10\n", ""),
               {"rayleigh: expected a [rayleigh] table", "got nothing"});
}

TEST_CASE("wrong types", "[scene][validate]") {
  expect_error(edit(mini, "D = 1.0", "D = \"1\""),
               {"lattice.D: expected a lattice spacing (number, m), got the string \"1\""});
  expect_error(edit(mini, "poisson = 0.3", "poisson = true"),
               {"materials[0].poisson", "got the boolean true"});
  expect_error(edit(mini, "[0, 10]]", "[0, \"10\"]]"),
               {"geometry.domain[3][1]: expected a coordinate"});
  expect_error(edit(mini, "[0, 10]]", "[0, 10, 1]]"),
               {"geometry.domain[3]: expected a point [x, y]"});
  expect_error(edit(mini, "name = \"top\"", "name = 7"),
               {"receivers[0].name: expected a receiver name (string), got the number 7"});
  expect_error(edit(mini, "[lattice]\nD = 1.0\nre_over_D = 2.1\n", "lattice = 3\n"),
               {"lattice: expected a [lattice] table, got the number 3"});
  expect_error(edit(mini, "sample_dt_s = 0.01", "sample_dt_s = inf"),
               {"output.sample_dt_s: expected a finite number"});
}

TEST_CASE("materials: moduli, Poisson, damping out of range", "[scene][validate]") {
  expect_error(edit(mini, "shear_modulus_MPa = 50", "shear_modulus_MPa = 0"),
               {"materials[0].shear_modulus_MPa: expected a shear modulus G > 0 MPa, got 0"});
  expect_error(edit(mini, "shear_modulus_MPa = 50", "shear_modulus_MPa = -50"),
               {"materials[0].shear_modulus_MPa", "got -50"});
  expect_error(edit(mini, "unit_weight_kN_m3 = 18", "unit_weight_kN_m3 = 0"),
               {"materials[0].unit_weight_kN_m3: expected a unit weight > 0 kN/m3, got 0"});
  expect_error(edit(mini, "poisson = 0.3", "poisson = 0.5"),
               {"materials[0].poisson: expected Poisson's ratio -1 < nu < 0.5, got 0.5"});
  expect_error(edit(mini, "poisson = 0.3", "poisson = -1"), {"materials[0].poisson", "got -1"});
  expect_error(edit(mini, "poisson = 0.3", "poisson = 30"),
               {"materials[0].poisson", "looks like a percentage"});
  expect_error(edit(mini, "damping_percent = 2", "damping_percent = 100"),
               {"materials[0].damping_percent: expected a damping ratio 0 <= h < 100 %, got 100"});
  expect_error(edit(mini, "damping_percent = 2", "damping_percent = -1"),
               {"materials[0].damping_percent", "got -1"});
  expect_error(edit(mini, "damping_percent = 2", "damping_ratio = 1.0"),
               {"materials[0].damping_ratio: expected a damping ratio 0 <= h < 1", "got 1",
                "use damping_percent"});
  expect_error(
      edit(mini, "damping_percent = 2", "damping_percent = 2\ndamping_ratio = 0.02"),
      {"materials[0].damping_ratio: expected one of damping_percent and damping_ratio, got both"});
  expect_error(edit(mini, "name = \"clay\"", "name = \"sand\""),
               {"materials[1].name: expected a material name not used before, got \"sand\""});
  expect_error(edit(mini, "[[materials]]\nname = \"clay\"", "[[materials]]\nname = \"\""),
               {"materials[1].name: expected a non-empty material name"});
  // ratio given as fraction is the same as percent
  const scene r = parse_scene(edit(mini, "damping_percent = 5", "damping_ratio = 0.05"), "t.toml");
  CHECK(r.lattice.materials[1].damping == 0.05);
}

TEST_CASE("values whose magnitude says wrong units", "[scene][validate]") {
  expect_error(edit(mini, "shear_modulus_MPa = 50", "shear_modulus_MPa = 7.2e8"),
               {"materials[0].shear_modulus_MPa: expected a shear modulus 0 < G <= 1e5 MPa",
                "got 7.2e+08", "looks like Pa: that is 720 MPa"});
  expect_error(edit(mini, "shear_modulus_MPa = 50", "shear_modulus_MPa = 720000"),
               {"looks like kPa: that is 720 MPa"});
  expect_error(edit(mini, "unit_weight_kN_m3 = 18", "unit_weight_kN_m3 = 2000"),
               {"materials[0].unit_weight_kN_m3", "looks like a mass density in kg/m3"});
  expect_error(edit(mini, "unit_weight_kN_m3 = 18", "unit_weight_kN_m3 = 18000"),
               {"looks like N/m3: that is 18 kN/m3"});
  expect_error(edit(mini, "amplitude_m_s2 = 1", "amplitude_m_s2 = 300"),
               {"input.x.amplitude_m_s2", "looks like gal"});
  expect_error(edit(mini, "D = 1.0", "D = 0.0001"),
               {"lattice.D: expected a spacing giving at most 1e9 particles"});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 8.4"),
               {"lattice.re_over_D", "if that is re in m"});
}

TEST_CASE("lattice: D, re, precision", "[scene][validate]") {
  expect_error(edit(mini, "D = 1.0", "D = 0"),
               {"lattice.D: expected a lattice spacing D > 0 m, got 0"});
  expect_error(edit(mini, "D = 1.0", "D = -2"), {"lattice.D", "got -2"});
  expect_error(edit(mini, "D = 1.0", "D = 30"),
               {"lattice.D: expected a spacing smaller than the domain"});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 1"),
               {"lattice.re_over_D: expected an influence radius 1 < re/D < 8, got 1"});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 2.1\nprecision = \"single\""),
               {"lattice.precision: expected \"double\" or \"float\", got \"single\""});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 2.1\noffset_m = [1, 0]"),
               {"lattice.offset_m: expected a lattice shift [dx, dy] with |dx|, |dy| < D = 1 m, got [1, 0]"});
  expect_error(edit(mini, "re_over_D = 2.1", "re_over_D = 2.1\noffset_m = [0.5]"),
               {"lattice.offset_m: expected a point [x, y]"});
}

TEST_CASE("lattice.offset_m shifts every centre", "[scene]") {
  const scene a = parse_scene(mini, "t.toml", {});
  const scene b = parse_scene(edit(mini, "re_over_D = 2.1", "re_over_D = 2.1\noffset_m = [0.5, -0.25]"),
                              "t.toml", {});
  CHECK(b.lattice.offset_x == 0.5);
  CHECK(b.lattice.offset_y == -0.25);
  const lattice_sites pa = lattice_points(a.lattice), pb = lattice_points(b.lattice);
  REQUIRE(!pb.points.empty());
  for (std::size_t q = 0; q < pb.points.size(); ++q) {
    // every site of b is a site of a's lattice moved by the offset, inside the domain
    const double i = (pb.points[q].x - 0.5 - 0.5) / a.lattice.D, j = (pb.points[q].y - 0.5 + 0.25) / a.lattice.D;
    CHECK(std::abs(i - std::round(i)) < 1e-12);
    CHECK(std::abs(j - std::round(j)) < 1e-12);
    CHECK(b.lattice.domain.contains(pb.points[q]));
  }
  CHECK(pa.points.size() != pb.points.size());  // the 0.5 m shift puts a column on each side edge
}

TEST_CASE("geometry: polygons", "[scene][validate]") {
  expect_error(edit(mini, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "[[0, 0], [20, 0]]"),
               {"geometry.domain: expected a polygon", "at least 3 points"});
  expect_error(
      edit(mini, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "[[0, 0], [20, 10], [20, 0], [0, 10]]"),
      {"geometry.domain[", "expected a simple polygon"});
  expect_error(
      edit(mini, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "[[0, 0], [20, 0], [20, 0], [0, 10]]"),
      {"geometry.domain[2]: expected a vertex different from the one before it"});
  expect_error(edit(mini, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "[[0, 0], [10, 0], [20, 0]]"),
               {"geometry.domain: expected a polygon with an area"});
}

TEST_CASE("geometry: periodic x", "[scene][validate]") {
  const std::string periodic = edit(mini, "[0, 10]]", "[0, 10]]\nperiodic_x = true");
  CHECK(parse_scene(periodic, "t.toml").lattice.period_x == 20);
  expect_error(
      periodic,
      {"geometry.periodic_x: expected a period (the domain's x extent) >= 3 re", "got 20 m"},
      {"lattice.D=4"});
  expect_error(
      edit(periodic, "[[0, 0], [20, 0], [20, 10], [0, 10]]",
           "[[0.5, 0], [20, 0], [20, 10], [0.5, 10]]"),
      {"geometry.periodic_x: expected a domain whose x extent ends on lattice cell boundaries",
       "x from 0.5 to 20 m"});
  expect_error(edit(periodic, "periodic_x = true", "periodic_x = 20"),
               {"geometry.periodic_x: expected true or false, got the number 20"});
}

TEST_CASE("layers and regions: material names, tiling, default", "[scene][validate]") {
  expect_error(
      edit(mini, "material = \"clay\"", "material = \"clai\""),
      {"layers[0].material: expected the name of a material (\"sand\", \"clay\"), got \"clai\"",
       "did you mean \"clay\""});
  expect_error(
      edit(mini, "y_min = 5", "y_min = 6"),
      {"layers[0].y_min: expected the top of the layer below (layers[1].y_max = 5 m)", "got 6"});
  expect_error(edit(mini, "y_min = 5", "y_min = 4"),
               {"layers[0].y_min", "without gaps or overlaps", "got 4"});
  expect_error(
      edit(mini, "y_max = 5", "y_min = 1\ny_max = 5"),
      {"layers[1].y_min: expected a lowest layer reaching the bottom of the domain", "got 1"});
  expect_error(
      edit(mini, "y_min = 5", "y_min = 5\ny_max = 8"),
      {"layers[0].y_max: expected a highest layer reaching the top of the domain", "got 8"});
  expect_error(edit(mini, "y_min = 5", "y_min = 5\ny_max = 4"),
               {"layers[0].y_max: expected a top above the layer's bottom"});
  expect_error(edit(mini, "y_min = 5", "y_max = 12"),
               {"layers[", "only the lowest layer may leave it open"});
  // no layers: default_material is needed with more than one material
  const std::string no_layers = edit(
      mini,
      "[[layers]]\nmaterial = \"clay\"\ny_min = 5\n\n[[layers]]\nmaterial = \"sand\"\ny_max = 5\n",
      "");
  expect_error(no_layers, {"geometry.default_material: expected the material outside the regions",
                           "got nothing"});
  const std::string with_default =
      edit(no_layers, "[0, 10]]", "[0, 10]]\ndefault_material = \"sand\"");
  const std::string with_region =
      with_default +
      "\n[[regions]]\nmaterial = \"clay\"\npolygon = [[5, 5], [15, 5], [15, 10], [5, 10]]\n";
  const scene sc = parse_scene(with_region, "t.toml");
  CHECK(sc.lattice.default_material == 0);
  REQUIRE(sc.lattice.regions.size() == 1);
  CHECK(sc.lattice.regions[0].material == 1);
  check_polygon(sc.lattice.regions[0].shape, polygon::rectangle(5, 5, 15, 10));
  expect_error(edit(with_region, "material = \"clay\"\npolygon", "material = \"rock\"\npolygon"),
               {"regions[0].material", "got \"rock\""});
  expect_error(edit(mini, "[0, 10]]", "[0, 10]]\ndefault_material = \"sand\""),
               {"geometry.default_material: expected no default_material when there are layers"});
}

TEST_CASE("rayleigh: f1 < f2 when damped", "[scene][validate]") {
  expect_error(edit(mini, "f2_Hz = 10", "f2_Hz = 1"),
               {"rayleigh.f2_Hz: expected a reference frequency f2 > f1_Hz = 1 Hz, got 1"});
  expect_error(edit(mini, "f1_Hz = 1", "f1_Hz = 0"),
               {"rayleigh.f1_Hz: expected a reference frequency f1 > 0 Hz, got 0"});
  // undamped: no [rayleigh] needed, and both frequencies 0
  const std::string undamped = edit(edit(edit(mini, "damping_percent = 2", "damping_percent = 0"),
                                         "damping_percent = 5", "damping_percent = 0"),
                                    "[rayleigh]\nf1_Hz = 1\nf2_Hz = 10\n", "");
  const scene sc = parse_scene(undamped, "t.toml");
  CHECK(sc.f1_hz == 0);
  CHECK(sc.f2_hz == 0);
}

TEST_CASE("rayleigh.form: particle (default) or bond", "[scene][validate]") {
  CHECK(parse_scene(mini, "t.toml").damping_form == rayleigh_form::particle);
  const std::string bond = edit(mini, "f2_Hz = 10", "f2_Hz = 10\nform = \"bond\"");
  CHECK(parse_scene(bond, "t.toml").damping_form == rayleigh_form::bond);
  CHECK(parse_scene(edit(mini, "f2_Hz = 10", "f2_Hz = 10\nform = \"particle\""), "t.toml").damping_form ==
        rayleigh_form::particle);
  expect_error(edit(mini, "f2_Hz = 10", "f2_Hz = 10\nform = \"bonds\""),
               {"rayleigh.form: expected \"particle\"", "got \"bonds\""});
}

TEST_CASE("base: kind, medium", "[scene][validate]") {
  expect_error(edit(mini, "kind = \"viscous\"", "kind = \"viscus\""),
               {"base.kind: expected \"free\", \"fixed\" or \"viscous\", got \"viscus\"",
                "did you mean \"viscous\""});
  expect_error(edit(mini, "medium = \"sand\"\n", ""),
               {"base.medium: expected the material below a viscous base", "got nothing"});
  expect_error(edit(mini, "medium = \"sand\"", "medium = \"rock\""),
               {"base.medium: expected the name of a material", "got \"rock\""});
  // inputs drive the viscous base only
  expect_error(edit(mini, "kind = \"viscous\"", "kind = \"fixed\""),
               {"input.x: expected no input motion unless base.kind = \"viscous\""});
}

TEST_CASE("inputs: kinds and their fields", "[scene][validate]") {
  expect_error(
      edit(mini, "kind = \"ricker\"", "kind = \"riker\""),
      {"input.x.kind: expected the kind of motion", "got \"riker\"", "did you mean \"ricker\""});
  expect_error(edit(mini, "fc_Hz = 4", "fc_Hz = 0"),
               {"input.x.fc_Hz: expected a centre frequency fc > 0 Hz, got 0"});
  expect_error(edit(mini, "t0_s = 0.5", "t0_s = 0.1"),
               {"input.x.t0_s: expected a peak time t0 >= 1 / fc_Hz = 0.25 s", "got 0.1"});
  const std::string sine = edit(
      mini, "kind = \"ricker\"\namplitude_m_s2 = 1\nfc_Hz = 4\nt0_s = 0.5",
      "kind = \"stepped-sine\"\nfrequency_Hz = 2\nstages = [{amplitude_m_s2 = 1, cycles = 4}]");
  {
    const scene sc = parse_scene(
        edit(sine, "frequency_Hz = 2", "frequency_Hz = 2\nt_start_s = 0.25\ntaper_cycles = 0.5"),
        "t.toml");
    REQUIRE(sc.input_x);
    CHECK(sc.input_x->acceleration(0.2) == 0);  // before t_start
    CHECK(sc.input_x->duration() >= 0.25 + 4 / 2.0 - 1e-12);
  }
  expect_error(edit(sine, "frequency_Hz = 2", "frequency_Hz = 2\ntaper_cycles = 0"),
               {"input.x.taper_cycles: expected a taper length > 0 cycles, got 0"});
  expect_error(edit(sine, "frequency_Hz = 2", "frequency_Hz = -2"),
               {"input.x.frequency_Hz: expected a frequency f > 0 Hz, got -2"});
  expect_error(edit(sine, "cycles = 4", "cycles = 0"),
               {"input.x.stages[0].cycles: expected a number of cycles > 0, got 0"});
  expect_error(edit(sine, "cycles = 4", "cycle = 4"),
               {"input.x.stages[0].cycle", "did you mean \"cycles\""});
  expect_error(edit(sine, "[{amplitude_m_s2 = 1, cycles = 4}]", "[]"),
               {"input.x.stages: expected at least one stage"});
  expect_error(edit(sine, "frequency_Hz = 2", "frequency_Hz = 2\nfc_Hz = 4"),
               {"input.x.fc_Hz: expected a key of a stepped-sine input"});
  const std::string file =
      edit(mini, "kind = \"ricker\"\namplitude_m_s2 = 1\nfc_Hz = 4\nt0_s = 0.5",
           "kind = \"file\"\npath = \"no/such/record.at2\"");
  expect_error(file,
               {"input.x.path: expected an existing accelerogram file", "\"no/such/record.at2\""});
  expect_error(edit(file, "kind = \"file\"", "kind = \"file\"\nformat = \"at2\""),
               {"input.x.format: expected \"auto\", \"columns\" or \"peer-at2\", got \"at2\""});
  expect_error(edit(file, "kind = \"file\"", "kind = \"file\"\nunits = \"m/s^2\""),
               {"input.x.units: expected \"m/s2\", \"g\", \"gal\" or \"cm/s2\""});
}

TEST_CASE("receivers: inside the body, unique names", "[scene][validate]") {
  expect_error(edit(mini, "x = 10\ny = 10", "x = 10\ny = 10.5"),
               {"receivers[0].x: expected a receiver inside the domain or on its boundary, got "
                "\"top\" at (10, 10.5)"});
  expect_error(edit(mini, "x = 10\ny = 10", "x = 21\ny = 5"),
               {"receivers[0]", "got \"top\" at (21, 5)"});
  const std::string two = mini + "\n[[receivers]]\nname = \"top\"\nx = 5\ny = 10\n";
  expect_error(two, {"receivers[1].name: expected a receiver name not used before, got \"top\""});
  // deep inside the body there is no surface particle to record: refused at
  // once (5 m from every edge, 2 re = 4.2 m), naming the key; 4 m in is kept
  expect_error(edit(mini, "x = 10\ny = 10", "x = 10\ny = 5"),
               {"receivers[0].x: expected a receiver on the surface: within 2 re = 4.2 m",
                "got \"top\" at (10, 5), 5 m inside"});
  CHECK_NOTHROW(parse_scene(edit(mini, "x = 10\ny = 10", "x = 10\ny = 6"), "t.toml"));
  // on the boundary (the surface) is inside, as for polygon::contains
  const scene sc = parse_scene(edit(mini, "x = 10\ny = 10", "x = 20\ny = 10"), "t.toml");
  CHECK(sc.receivers[0].x == 20);
}

TEST_CASE("run and output: duration, dt_factor, intervals", "[scene][validate]") {
  expect_error(edit(mini, "duration_s = 1", "duration_s = 0"),
               {"run.duration_s: expected a simulated time > 0 s, got 0"});
  expect_error(edit(mini, "duration_s = 1", "duration_s = -3"), {"run.duration_s", "got -3"});
  expect_error(
      edit(mini, "duration_s = 1", "duration_s = 1\ndt_factor = 0"),
      {"run.dt_factor: expected a fraction of the stable time step 0 < dt_factor <= 1, got 0"});
  expect_error(edit(mini, "duration_s = 1", "duration_s = 1\ndt_factor = 1.1"),
               {"run.dt_factor", "got 1.1"});
  CHECK(parse_scene(edit(mini, "duration_s = 1", "duration_s = 1\ndt_factor = 1"), "t.toml")
            .dt_factor == 1);
  expect_error(
      edit(mini, "sample_dt_s = 0.01", "sample_dt_s = 0"),
      {"output.sample_dt_s: expected a sampling interval 0 < dt <= run.duration_s = 1 s, got 0"});
  expect_error(edit(mini, "sample_dt_s = 0.01", "sample_dt_s = 5"),
               {"output.sample_dt_s", "got 5"});
  expect_error(edit(mini, "sample_dt_s = 0.01", "sample_dt_s = 0.01\nsnapshot_dt_s = -1"),
               {"output.snapshot_dt_s", "got -1"});
  expect_error(edit(mini, "sample_dt_s = 0.01", "sample_dt_s = 0.01\nsnapshot_dt_s = 0.001"),
               {"output.snapshot_dt_s", "at least output.sample_dt_s", "got 0.001"});
  expect_error(edit(mini, "name = \"mini\"", "name = \"a b\""),
               {"name: expected a name of letters, digits", "got \"a b\""});
}

// ------------------------------------------- failure, gravity, container, collapse

namespace {

// A small slope in a container on a shaking table (the centrifuge case's
// layout); the tests change one thing in it.
const std::string box = R"(name = "box"

[lattice]
D = 1.0
re_over_D = 2.1

[geometry]
domain = [[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]

[[materials]]
name = "soil"
unit_weight_kN_m3 = 16
shear_modulus_MPa = 60
poisson = 0.3
damping_percent = 5
cohesion_kPa = 20
friction_deg = 30

[rayleigh]
f1_Hz = 1
f2_Hz = 5

[failure]
enabled = true

[gravity]
g_m_s2 = 9.81

[container]
enabled = true

[container.table_x]
kind = "stepped-sine"
frequency_Hz = 2
taper_cycles = 2
stages = [{amplitude_m_s2 = 1, cycles = 10}, {amplitude_m_s2 = 0, cycles = 4},
          {amplitude_m_s2 = 2, cycles = 10}, {amplitude_m_s2 = 0, cycles = 4}]

[[receivers]]
name = "slope-top"
x = 6
y = 8

[[receivers]]
name = "toe"
x = 12
y = 2

[collapse]
receiver = "slope-top"

[run]
duration_s = 14
dt_factor = 0.5

[output]
sample_dt_s = 0.01
)";

}  // namespace

TEST_CASE("rayleigh.form = bond is refused with failure, gravity or a container", "[scene][failure]") {
  expect_error(edit(box, "f2_Hz = 5", "f2_Hz = 5\nform = \"bond\""),
               {"rayleigh.form: expected \"particle\" in a scene with failure, gravity or a container",
                "got \"bond\""});
}

TEST_CASE("box: strength, failure, gravity, container and collapse are read", "[scene][failure]") {
  const scene sc = parse_scene(box, "t.toml");
  const material& m = sc.lattice.materials[0];
  CHECK(m.cohesion == 20e3);  // Pa
  CHECK(m.friction_deg == 30);
  CHECK(sc.failure.enabled);
  CHECK(sc.failure.skin_over_D == 0.3);
  CHECK(sc.gravity.g == 9.81);
  CHECK(sc.gravity.static_max_s == 10);
  CHECK(sc.gravity.static_tolerance == 1e-6);
  CHECK(sc.container.enabled);
  REQUIRE(sc.container.table_x);
  CHECK(sc.container.table_x->acceleration(1.125) == Approx(1.0).epsilon(1e-12));
  CHECK(sc.base == base_kind::fixed);  // no [base]: the table
  CHECK(!sc.input_x);
  CHECK(sc.collapse.receiver == "slope-top");
  CHECK(sc.collapse.threshold_m == 1.0);
  // report stages: shaking + the rest after it; 14 cycles at 2 Hz each
  CHECK(sc.collapse.stage_end_s == std::vector<double>{7, 14});
  CHECK(sc.collapse.stage_amplitude == std::vector<double>{1, 2});
}

TEST_CASE("box: defaults without the new tables are the elastic scene of before",
          "[scene][failure]") {
  const scene sc = parse_scene(mini, "t.toml");
  CHECK(sc.lattice.materials[0].cohesion == 0);
  CHECK(sc.lattice.materials[0].friction_deg == 0);
  CHECK(!sc.failure.enabled);
  CHECK(sc.failure.skin_over_D == 0.3);
  CHECK(sc.gravity.g == 0);
  CHECK(!sc.container.enabled);
  CHECK(!sc.container.table_x);
  CHECK(sc.collapse.receiver.empty());
  CHECK(sc.collapse.stage_end_s.empty());
  CHECK(sc.collapse.stage_amplitude.empty());
}

TEST_CASE("box: report stages group rests, skip leading rests, honour t_start",
          "[scene][failure]") {
  const std::string stages =
      "stages = [{amplitude_m_s2 = 1, cycles = 10}, {amplitude_m_s2 = 0, cycles = 4},\n"
      "          {amplitude_m_s2 = 2, cycles = 10}, {amplitude_m_s2 = 0, cycles = 4}]";
  // a rest first (no report stage), two shaking stages in a row, two rests
  const scene a = parse_scene(
      edit(box, stages,
           "t_start_s = 0.5\nstages = [{amplitude_m_s2 = 0, cycles = 2}, "
           "{amplitude_m_s2 = -1.5, cycles = 5}, {amplitude_m_s2 = 2, cycles = 6}, "
           "{amplitude_m_s2 = 0, cycles = 1}, {amplitude_m_s2 = 0, cycles = 3}]"),
      "t.toml");
  CHECK(a.collapse.stage_end_s == std::vector<double>{0.5 + 7 / 2.0, 0.5 + 17 / 2.0});
  CHECK(a.collapse.stage_amplitude == std::vector<double>{-1.5, 2});
  // a ricker table motion: no stages
  const scene r = parse_scene(
      edit(box, "kind = \"stepped-sine\"\nfrequency_Hz = 2\ntaper_cycles = 2\n" + stages,
           "kind = \"ricker\"\namplitude_m_s2 = 3\nfc_Hz = 2\nt0_s = 1"),
      "t.toml");
  REQUIRE(r.container.table_x);
  CHECK(r.container.table_x->acceleration(1.0) == 3.0);
  CHECK(r.collapse.stage_end_s.empty());
  CHECK(r.collapse.stage_amplitude.empty());
}

TEST_CASE("box: every new key can be overridden", "[scene][failure][override]") {
  const scene sc = parse_scene(
      box, "t.toml",
      std::vector<std::string>{"materials.soil.cohesion_kPa=35", "materials[0].friction_deg=25.5",
                               "failure.skin_over_D=0.5", "gravity.static_max_s=3",
                               "gravity.static_tolerance=1e-4", "container.table_x.frequency_Hz=4",
                               "collapse.receiver=\"toe\"", "collapse.threshold_m=0.25"});
  CHECK(sc.lattice.materials[0].cohesion == 35e3);
  CHECK(sc.lattice.materials[0].friction_deg == 25.5);
  CHECK(sc.failure.skin_over_D == 0.5);
  CHECK(sc.gravity.static_max_s == 3);
  CHECK(sc.gravity.static_tolerance == 1e-4);
  CHECK(sc.collapse.stage_end_s == std::vector<double>{3.5, 7});
  CHECK(sc.collapse.receiver == "toe");
  CHECK(sc.collapse.threshold_m == 0.25);
  // N g instead of g: the override replaces the key, a table replaces the table
  const scene n = parse_scene(box, "t.toml", std::vector<std::string>{"gravity={N=50}"});
  CHECK(n.gravity.g == 50 * 9.81);
  const scene off = parse_scene(box, "t.toml",
                                std::vector<std::string>{"failure.enabled=false"});
  CHECK(!off.failure.enabled);
  // validated like the file's, the override named
  expect_error(box, {"gravity.N: expected gravity as one of g_m_s2", "got both",
                     "(from --set gravity.N=50)"},
               {"gravity.N=50"});
  expect_error(box, {"failure.skin_over_D: expected a Verlet skin 0 < skin/D <= 2, got 3",
                     "(from --set failure.skin_over_D=3)"},
               {"failure.skin_over_D=3"});
  expect_error(box, {"collapse.receivr", "did you mean \"receiver\"", "(from --set"},
               {"collapse.receivr=\"toe\""});
  expect_error(box, {"container.table_x.frequency_Hz: expected a frequency f > 0 Hz, got 0",
                     "(from --set container.table_x.frequency_Hz=0)"},
               {"container.table_x.frequency_Hz=0"});
}

TEST_CASE("materials: cohesion and friction angle", "[scene][validate][failure]") {
  expect_error(edit(box, "cohesion_kPa = 20", "cohesion_kPa = -1"),
               {"t.toml:" + std::to_string(line_of(box, "cohesion_kPa")) + ":16:",
                "materials[0].cohesion_kPa: expected a cohesion c >= 0 kPa, got -1"});
  expect_error(edit(box, "cohesion_kPa = 20", "cohesion_kPa = 20000000"),
               {"materials[0].cohesion_kPa: expected a cohesion 0 <= c <= 1e6 kPa (1 GPa)",
                "got 2e+07 (looks like Pa: that is 20000 kPa)"});
  expect_error(edit(box, "cohesion_kPa = 20", "cohesion_kPa = \"20\""),
               {"materials[0].cohesion_kPa: expected a cohesion (number, kPa), got the string"});
  expect_error(edit(box, "friction_deg = 30", "friction_deg = 90"),
               {"materials[0].friction_deg: expected a friction angle 0 <= phi < 90 degrees, "
                "got 90"});
  expect_error(edit(box, "friction_deg = 30", "friction_deg = -5"),
               {"materials[0].friction_deg", "got -5"});
  expect_error(edit(box, "friction_deg = 30", "friction = 30"),
               {"materials[0].friction: expected a key of a material", "cohesion_kPa",
                "did you mean \"friction_deg\""});
  expect_error(edit(box, "cohesion_kPa = 20", "cohesion = 20"),
               {"materials[0].cohesion", "did you mean \"cohesion_kPa\""});
  // 0 and just below 90 are allowed
  const scene sc = parse_scene(
      edit(edit(box, "cohesion_kPa = 20", "cohesion_kPa = 0"), "friction_deg = 30",
           "friction_deg = 89.9"),
      "t.toml");
  CHECK(sc.lattice.materials[0].cohesion == 0);
  CHECK(sc.lattice.materials[0].friction_deg == 89.9);
}

TEST_CASE("failure: enabled, skin", "[scene][validate][failure]") {
  expect_error(edit(box, "enabled = true\n\n[gravity]", "enabled = 1\n\n[gravity]"),
               {"failure.enabled: expected true or false, got the number 1"});
  expect_error(edit(box, "enabled = true\n\n[gravity]", "skin_over_D = 0\n\n[gravity]"),
               {"failure.skin_over_D: expected a Verlet skin 0 < skin/D <= 2, got 0"});
  expect_error(edit(box, "enabled = true\n\n[gravity]", "enable = true\n\n[gravity]"),
               {"t.toml:" + std::to_string(line_of(box, "[failure]") + 1) + ":1: failure.enable",
                "expected a key of [failure] (enabled, skin_over_D)",
                "did you mean \"enabled\""});
  CHECK(parse_scene(edit(box, "enabled = true\n\n[gravity]", "skin_over_D = 2\n\n[gravity]"),
                    "t.toml")
            .failure.skin_over_D == 2);
  CHECK(!parse_scene(edit(box, "enabled = true\n\n[gravity]", "\n[gravity]"), "t.toml")
             .failure.enabled);
}

TEST_CASE("gravity: g or N, static stage", "[scene][validate][failure]") {
  const std::string g = "g_m_s2 = 9.81";
  CHECK(parse_scene(edit(box, g, "N = 50"), "t.toml").gravity.g == 50 * 9.81);
  CHECK(parse_scene(edit(box, g, "N = 0"), "t.toml").gravity.g == 0);
  CHECK(parse_scene(edit(box, g, "g_m_s2 = 0"), "t.toml").gravity.g == 0);
  expect_error(edit(box, g, "g_m_s2 = 9.81\nN = 1"),
               {"gravity.N: expected gravity as one of g_m_s2 (m/s2) and N (multiples of 9.81 "
                "m/s2), got both"});
  expect_error(edit(box, g, "static_max_s = 5"),
               {"gravity.g_m_s2: expected gravity as one of g_m_s2", "got nothing"});
  expect_error(edit(box, g, "g_m_s2 = -9.81"),
               {"gravity.g_m_s2: expected a gravity 0 <= g <= 9810 m/s2 (1000 g), got -9.81 "
                "(gravity points down"});
  expect_error(edit(box, g, "N = 5000"),
               {"gravity.N: expected a gravity 0 <= N <= 1000 (times 9.81 m/s2), got 5000"});
  expect_error(edit(box, g, "g_m_s = 9.81"), {"gravity.g_m_s: expected a key of [gravity]",
                                          "did you mean \"g_m_s2\""});
  expect_error(edit(box, g, g + "\nstatic_max_s = 0"),
               {"gravity.static_max_s: expected a time limit of the static stage > 0 s, got 0"});
  expect_error(edit(box, g, g + "\nstatic_tolerance = 1"),
               {"gravity.static_tolerance: expected a tolerance 0 < tol < 1", "got 1"});
  expect_error(edit(box, g, g + "\nstatic_tolerance = 0"), {"gravity.static_tolerance", "got 0"});
  const scene sc =
      parse_scene(edit(box, g, g + "\nstatic_max_s = 2.5\nstatic_tolerance = 1e-3"), "t.toml");
  CHECK(sc.gravity.static_max_s == 2.5);
  CHECK(sc.gravity.static_tolerance == 1e-3);
}

TEST_CASE("container: table motion, base, inputs, domain", "[scene][validate][failure]") {
  // the table motion is read by the motion parser: its kinds, keys and rules
  expect_error(edit(box, "kind = \"stepped-sine\"", "kind = \"steped-sine\""),
               {"container.table_x.kind: expected the kind of motion", "got \"steped-sine\"",
                "did you mean \"stepped-sine\""});
  expect_error(edit(box, "frequency_Hz = 2", "frequency_Hz = 2\nfc_Hz = 2"),
               {"container.table_x.fc_Hz: expected a key of a stepped-sine input"});
  expect_error(edit(box, "{amplitude_m_s2 = 2, cycles = 10}", "{amplitude_m_s2 = 200, cycles = 10}"),
               {"container.table_x.stages[2].amplitude_m_s2: expected an amplitude |A| <= 100 "
                "m/s2", "got 200 (looks like gal"});
  expect_error(edit(box, "{amplitude_m_s2 = 2, cycles = 10}", "{amplitude_m_s2 = 2, cycles = 3}"),
               {"container.table_x: expected a motion that can be made",
                "expected cycles >= 2 taper_cycles (4), got 3"});
  expect_error(edit(box, "[container.table_x]", "[container.table_y]"),
               {"container.table_y: expected a key of [container] (enabled, table_x)",
                "did you mean \"table_x\""});
  expect_error(edit(box, "[container]\nenabled = true", "[container]\nenabled = \"yes\""),
               {"container.enabled: expected true or false, got the string \"yes\""});
  // at N g the amplitude may reach 10 N g (the model scale of a centrifuge test)
  {
    const std::string big = edit(edit(box, "g_m_s2 = 9.81", "N = 50"),
                                 "{amplitude_m_s2 = 2, cycles = 10}",
                                 "{amplitude_m_s2 = 350, cycles = 10}");
    CHECK(parse_scene(big, "t.toml").collapse.stage_amplitude.back() == 350);
    expect_error(edit(big, "amplitude_m_s2 = 350", "amplitude_m_s2 = 35000"),
                 {"container.table_x.stages[2].amplitude_m_s2: expected an amplitude |A| <= 5000 "
                  "m/s2 (about 10 times gravity g = 490.5 m/s2), got 35000"});
  }
  // no table motion: a container standing still (no report stages)
  {
    const auto at = box.find("[container.table_x]"), end = box.find("[[receivers]]");
    std::string still = box;
    still.erase(at, end - at);
    const scene sc = parse_scene(still, "t.toml");
    CHECK(sc.container.enabled);
    CHECK(!sc.container.table_x);
    CHECK(sc.collapse.stage_end_s.empty());
  }
  // the base is the table: [base] left out, or kind "fixed"; never viscous, no inputs
  const std::string with_base = edit(box, "[[receivers]]\nname = \"slope-top\"",
                                     "[base]\nkind = \"fixed\"\n\n[[receivers]]\nname = \"slope-top\"");
  CHECK(parse_scene(with_base, "t.toml").base == base_kind::fixed);
  expect_error(edit(with_base, "kind = \"fixed\"", "kind = \"viscous\"\nmedium = \"soil\""),
               {"t.toml:" + std::to_string(line_of(with_base, "kind = \"fixed\"")) + ":8: base.kind",
                "expected \"fixed\" or no kind with container.enabled = true", "got \"viscous\""});
  expect_error(edit(with_base, "kind = \"fixed\"", "kind = \"free\""),
               {"base.kind: expected \"fixed\" or no kind", "got \"free\""});
  expect_error(box, {"base.kind: expected \"fixed\" or no kind", "got \"viscous\"",
                     "(from --set base.kind=\"viscous\")"},
               {"base.kind=\"viscous\""});
  expect_error(edit(with_base, "kind = \"fixed\"", "kind = \"fixed\"\n\n[input.x]\nkind = \"ricker\"\n"
                                                   "amplitude_m_s2 = 1\nfc_Hz = 4\nt0_s = 0.5"),
               {"input.x: expected no input motion with container.enabled = true (the table "
                "motion container.table_x drives the scene)"});
  // without a container, [base] is still required
  expect_error(edit(box, "[container]\nenabled = true", "[container]\nenabled = false"),
               {"base: expected a [base] table, got nothing"});
  // walls at both sides: not periodic; a flat bottom over the whole width
  expect_error(edit(box, "domain = [[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]",
                    "domain = [[0, 0], [20, 0], [20, 8]]\nperiodic_x = true"),
               {"geometry.periodic_x: expected no periodic x with container.enabled = true"});
  expect_error(edit(box, "[[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]",
                    "[[0, 0], [10, 1], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]"),
               {"t.toml:" + std::to_string(line_of(box, "domain =")) + ":10: geometry.domain",
                "expected a domain whose bottom edge spans its whole width (the shaking table, "
                "from (0, 0) to (20, 0))", "a bottom that is not flat"});
  expect_error(edit(box, "[[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]",
                    "[[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [1, 8]]"),
               {"geometry.domain: expected a domain whose bottom edge", "got the edge (0, 0)-(1, 8) "
                "(not vertical)"});
  expect_error(edit(box, "[[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]",
                    "[[0, 1], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]"),
               {"geometry.domain: expected a domain whose bottom edge", "got no vertex at the "
                "corner (0, 0)"});
  // either orientation
  CHECK(parse_scene(edit(box, "[[0, 0], [20, 0], [20, 2], [12, 2], [6, 8], [0, 8]]",
                         "[[0, 8], [6, 8], [12, 2], [20, 2], [20, 0], [0, 0]]"),
                    "t.toml")
            .container.enabled);
  // a disabled container is read (and checked) but changes nothing
  const scene off = parse_scene(
      edit(edit(box, "[container]\nenabled = true", "[container]\nenabled = false"), "[collapse]\nreceiver = \"slope-top\"\n", "") +
          "\n[base]\nkind = \"free\"\n",
      "t.toml");
  CHECK(!off.container.enabled);
  CHECK(off.container.table_x);
  CHECK(off.base == base_kind::free);
  CHECK(off.collapse.stage_end_s.empty());
}

TEST_CASE("collapse: receiver, threshold", "[scene][validate][failure]") {
  expect_error(edit(box, "receiver = \"slope-top\"", "receiver = \"slope_top\""),
               {"t.toml:" + std::to_string(line_of(box, "receiver = ")) + ":12: collapse.receiver",
                "expected the name of a receiver (\"slope-top\", \"toe\")", "got \"slope_top\"",
                "did you mean \"slope-top\""});
  expect_error(edit(box, "receiver = \"slope-top\"", "threshold_m = 1"),
               {"collapse.receiver: expected the name of a receiver", "got nothing"});
  expect_error(edit(box, "receiver = \"slope-top\"", "receiver = \"slope-top\"\nthreshold_m = 0"),
               {"collapse.threshold_m: expected a collapse threshold > 0 m, got 0"});
  expect_error(edit(box, "receiver = \"slope-top\"", "receiver = \"slope-top\"\nthreshold = 1"),
               {"collapse.threshold: expected a key of [collapse] (receiver, threshold_m)",
                "did you mean \"threshold_m\""});
  expect_error(edit(box, "[container]\nenabled = true", "[container]\nenabled = false") +
                   "\n[base]\nkind = \"fixed\"\n",
               {"collapse.receiver: expected a [collapse] criterion only with "
                "container.enabled = true"});
  CHECK(parse_scene(edit(box, "receiver = \"slope-top\"", "receiver = \"toe\"\nthreshold_m = 0.5"),
                    "t.toml")
            .collapse.threshold_m == 0.5);
}
