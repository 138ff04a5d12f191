// Campaigns (mpsquake/sim/campaign.hpp): the designs, the content hash, the
// campaign file's expansion and its errors. The program end to end (resume
// after kill -9, MPI, shards) is tests/cli/test_campaign.sh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "mpsquake/sim/campaign.hpp"
#include "mpsquake/sim/scene.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

namespace {

const fs::path src = MPSQUAKE_SOURCE_DIR;

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string head() {
  return "[campaign]\nscene = \"" + (src / "cases/centrifuge-collapse.toml").string() +
         "\"\nset = [\"lattice.D=2\"]\n";
}
const std::string metric = "[[metrics]]\nname = \"s\"\nkind = \"collapse_stage\"\n";

std::string error_of(const fs::path& f) {
  try {
    load_campaign(f);
  } catch (const scene_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("latin hypercube: every stratum of every dimension once, the same points for the same seed", "[campaign]") {
  const std::size_t n = 37, d = 3;
  const auto u = latin_hypercube(n, d, 11);
  REQUIRE(u.size() == n * d);
  for (std::size_t k = 0; k < d; ++k) {
    std::set<std::size_t> strata;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = u[i * d + k];
      REQUIRE(x >= 0.0);
      REQUIRE(x < 1.0);
      strata.insert(std::size_t(x * double(n)));
    }
    CHECK(strata.size() == n);
  }
  CHECK(latin_hypercube(n, d, 11) == u);
  CHECK(latin_hypercube(n, d, 12) != u);
}

TEST_CASE("sobol: the unshifted sequence is the (0,m,s)-net it should be; a seed shifts it digitally", "[campaign]") {
  // the first 2^m points of a Sobol sequence have one point in every interval
  // [k / 2^m, (k + 1) / 2^m) of each dimension
  const std::size_t m = 5, n = std::size_t(1) << m, d = 4;
  for (std::uint64_t seed : {0u, 7u}) {
    const auto u = sobol_points(n, d, seed);
    for (std::size_t k = 0; k < d; ++k) {
      std::set<std::size_t> cells;
      for (std::size_t i = 0; i < n; ++i) cells.insert(std::size_t(u[i * d + k] * double(n)));
      CHECK(cells.size() == n);
    }
  }
  CHECK(sobol_points(n, d, 7) != sobol_points(n, d, 0));
  CHECK(sobol_points(n, d, 7) == sobol_points(n, d, 7));
}

TEST_CASE("content hash: the resolved scene decides it, not how it was written", "[campaign]") {
  const fs::path f = src / "cases/centrifuge-collapse.toml";
  const std::string h = scene_content_hash(load_scene(f, std::vector<std::string>{"lattice.D=2"}));
  CHECK(h.size() == 32);
  // the same value written another way, and the same key by another path
  CHECK(scene_content_hash(load_scene(f, std::vector<std::string>{"lattice.D=2.0"})) == h);
  CHECK(scene_content_hash(load_scene(f, std::vector<std::string>{"lattice.D=2", "materials.0.friction_deg=30"})) == h);
  // a comment in the file
  std::ifstream in(f);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const scene commented = parse_scene("# a comment\n" + text, "x.toml", std::vector<std::string>{"lattice.D=2"});
  CHECK(scene_content_hash(commented) == h);
  // any value that changes the run
  for (const char* o : {"materials.soil.cohesion_kPa=401", "run.dt_factor=0.45", "lattice.D=2.5", "collapse.threshold_m=0.9",
                        "gravity.g_m_s2=9.8"})
    CHECK(scene_content_hash(load_scene(f, std::vector<std::string>{"lattice.D=2", o})) != h);
}

TEST_CASE("content hash: every field of a biaxial scene decides it", "[campaign]") {
  const fs::path f = src / "cases/biaxial.toml";
  const std::string h = scene_content_hash(load_scene(f));
  for (const char* o : {"biaxial.confining_kPa=101", "biaxial.width_m=2.2", "biaxial.strain_rate_per_s=0.04",
                        "biaxial.axial_strain_end=0.05", "biaxial.peak_drop=0.3"})
    CHECK(scene_content_hash(load_scene(f, std::vector<std::string>{o})) != h);
}

TEST_CASE("campaign file: a grid expands first parameter slowest, each sample with its hash", "[campaign]") {
  const fs::path dir = fs::temp_directory_path() / "mpsq-test-campaign";
  const auto f = write(dir, "grid.toml", head() + "[[parameters]]\nkey = \"materials.soil.cohesion_kPa\"\nname = \"c\"\n"
                                                  "min = 100\nmax = 300\ncount = 3\n"
                                                  "[[parameters]]\nkey = \"materials.soil.friction_deg\"\n"
                                                  "values = [25, 35]\n" + metric);
  const campaign_spec s = load_campaign(f);
  REQUIRE(s.expanded.size() == 6);
  CHECK(s.expanded[0].values == std::vector<std::string>{"100.0", "25"});
  CHECK(s.expanded[1].values == std::vector<std::string>{"100.0", "35"});
  CHECK(s.expanded[5].values == std::vector<std::string>{"300.0", "35"});
  CHECK(s.expanded[3].overrides.back() == "materials.soil.friction_deg=35");
  CHECK(s.expanded[3].overrides.front() == "lattice.D=2");
  std::set<std::string> hashes;
  for (const auto& x : s.expanded) hashes.insert(x.hash);
  CHECK(hashes.size() == 6);
  // the same campaign read again: the same hashes (they key the store)
  const campaign_spec again = load_campaign(f);
  CHECK(again.expanded[4].hash == s.expanded[4].hash);
  // --set on top changes every sample's scene
  const campaign_spec finer = load_campaign(f, {"lattice.D=2.5"});
  CHECK(finer.expanded[4].hash != s.expanded[4].hash);
  fs::remove_all(dir);
}

TEST_CASE("campaign file: lhs within the bounds, log-uniform when asked; csv and list designs", "[campaign]") {
  const fs::path dir = fs::temp_directory_path() / "mpsq-test-campaign2";
  const auto f = write(dir, "lhs.toml", head() + "design = \"lhs\"\nsamples = 8\nseed = 4\n"
                                                 "[[parameters]]\nkey = \"materials.soil.cohesion_kPa\"\n"
                                                 "min = 10\nmax = 1000\nlog = true\n" + metric);
  const campaign_spec s = load_campaign(f);
  REQUIRE(s.expanded.size() == 8);
  std::set<int> decades;
  for (const auto& x : s.expanded) {
    const double c = std::stod(x.values[0]);
    CHECK(c >= 10);
    CHECK(c < 1000);
    decades.insert(int(std::floor(std::log10(c) * 4)));  // 8 log-strata of 1/4 decade
  }
  CHECK(decades.size() == 8);
  write(dir, "d.csv", "friction_deg, c\n30, 100\n35,  \"200\"\n");
  const auto fc = write(dir, "csv.toml", head() + "design = \"csv\"\ncsv = \"d.csv\"\n"
                                                  "[[parameters]]\nkey = \"materials.soil.cohesion_kPa\"\nname = \"c\"\n"
                                                  "[[parameters]]\nkey = \"materials.soil.friction_deg\"\n" + metric);
  CHECK_THROWS_WITH(load_campaign(fc), Catch::Contains("d.csv:1: column 1: expected a parameter's name or key, got \"friction_deg\""));
  write(dir, "d.csv", "materials.soil.friction_deg, c\n30, 100\n35, 200\n");
  const campaign_spec c = load_campaign(fc);
  REQUIRE(c.expanded.size() == 2);
  CHECK(c.expanded[1].values == std::vector<std::string>{"200", "35"});
  const auto fl = write(dir, "list.toml", head() + "design = \"list\"\nrows = [[100, 30], [200]]\n"
                                                   "[[parameters]]\nkey = \"materials.soil.cohesion_kPa\"\n"
                                                   "[[parameters]]\nkey = \"materials.soil.friction_deg\"\n" + metric);
  CHECK_THROWS_WITH(load_campaign(fl), Catch::Contains("campaign.rows[1]: expected 2 values (one per parameter), got 1"));
  fs::remove_all(dir);
}

TEST_CASE("campaign file: errors name the file, the line and the key", "[campaign]") {
  const fs::path dir = fs::temp_directory_path() / "mpsq-test-campaign3";
  CHECK_THAT(error_of(write(dir, "a.toml", head() + "[[metrics]]\nname = \"s\"\nkind = \"stage\"\n")),
             Catch::Contains("a.toml:6:8: metrics[0].kind: expected one of") && Catch::Contains("got \"stage\""));
  CHECK_THAT(error_of(write(dir, "b.toml", head() + "[[parameters]]\nkey = \"lattice.D\"\nvalues = [2, 2.0]\n" + metric)),
             Catch::Contains("got the same scene as sample 0"));
  CHECK_THAT(error_of(write(dir, "c.toml", head() + "design = \"sobol\"\n" + metric)),
             Catch::Contains("c.toml:1:1: campaign.samples: expected the number of samples"));
  CHECK_THAT(error_of(write(dir, "d.toml", head())), Catch::Contains("metrics: expected at least one [[metrics]] table"));
  CHECK_THAT(error_of(write(dir, "e.toml", head() + "[[parameters]]\nkey = \"lattice.DD\"\nvalues = [2]\n" + metric)),
             Catch::Contains("sample 0 (lattice.DD=2)") && Catch::Contains("lattice.DD"));
  CHECK_THAT(error_of(write(dir, "f.toml", head() + "[[metrics]]\nname = \"hash\"\nkind = \"collapse_stage\"\n")),
             Catch::Contains("metrics[0].name: expected a name no parameter, other metric or store column"));
  const std::string ws = "[campaign]\nscene = \"" + (src / "cases/wave-slope.toml").string() + "\"\n";
  CHECK_THAT(error_of(write(dir, "g.toml", ws + metric)),
             Catch::Contains("has no collapse criterion over table stages"));
  fs::remove_all(dir);
}
