// bench/campaign/checkpoint.cpp: what a campaign checkpoint costs (issue 16):
// the centrifuge case at D = 2, 1 and 0.5 m brought past its static stage
// and 2,000 steps into shaking, then saved (simulation::save, the file a
// campaign's checkpoint is) and restored, each timed; the file's size; and
// the same 2,000 steps' wall time, against which a checkpoint every
// checkpoint_s seconds is a share. Runs clean without arguments:
//   build/release/bench/campaign/mpsquake_checkpoint_bench
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

int main() {
  const fs::path scene_file = fs::path(MPSQUAKE_SOURCE_DIR) / "cases/centrifuge-collapse.toml";
  const fs::path tmp = fs::temp_directory_path() / "mpsq-checkpoint-bench.state";
  using clock = std::chrono::steady_clock;
  const auto secs = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  std::printf("%6s %10s %12s %10s %10s %12s %14s\n", "D m", "particles", "steps/s", "save s", "restore s", "file MB",
              "save MB/s");
  for (double D : {2.0, 1.0, 0.5}) {
    simulation_options so;
    so.threads = 2;
    simulation s(load_scene(scene_file, std::vector<std::string>{"lattice.D=" + std::to_string(D)}), so);
    s.step(1);  // the static stage
    auto t = clock::now();
    s.step(2000);
    const double step_s = secs(t) / 2000;
    t = clock::now();
    s.save(tmp);
    const double save_s = secs(t);
    const double mb = double(fs::file_size(tmp)) / 1e6;
    t = clock::now();
    simulation r = simulation::restore(tmp, so);
    const double restore_s = secs(t);
    std::printf("%6.2f %10zu %12.0f %10.4f %10.4f %12.2f %14.0f\n", D, r.particles().n, 1 / step_s, save_s, restore_s,
                mb, mb / save_s);
  }
  fs::remove(tmp);
  return 0;
}
