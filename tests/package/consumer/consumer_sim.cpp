// Uses the simulation layer of an installed package: reads a scene file,
// runs it (a fraction of a second) and writes its result files, which links
// libhdf5 and toml++ through the package's dependencies.
//   consumer_sim SCENE.toml OUT_DIR
#include <mpsquake/sim/run.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer_sim SCENE.toml OUT_DIR\n");
    return 2;
  }
  using namespace mpsquake;
  const std::vector<std::string> sets{"lattice.D=4", "run.duration_s=0.05"};
  const scene sc = load_scene(argv[1], sets);
  run_options o;
  o.threads = 1;
  o.out = argv[2];
  const run_result r = run_scene(sc, o);
  const bool ok = r.stats.completed && std::filesystem::exists(o.out / "result.h5");
  std::printf("consumer_sim: %s, %zu particles, %zu steps, result.h5 %s\n", sc.name.c_str(),
              r.particles, r.stats.steps, ok ? "written" : "MISSING");
  return ok ? 0 : 1;
}
