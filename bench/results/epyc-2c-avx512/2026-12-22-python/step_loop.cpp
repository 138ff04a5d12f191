// The C++ side of measure.py: simulation::step(1) called N times from a C++
// loop (threads = 1), three repetitions on new simulations; prints the
// seconds per step of each. Built by build_step_loop.sh.
//   step_loop SCENE N [key=value ...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  std::vector<std::string> sets(argv + 3, argv + argc);
  const auto sc = mpsquake::load_scene(argv[1], sets);
  const std::size_t n = std::strtoull(argv[2], nullptr, 10);
  for (int rep = 0; rep < 3; ++rep) {
    mpsquake::simulation_options opt;
    opt.threads = 1;
    mpsquake::simulation s(sc, opt);
    s.step(1);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < n; ++k) s.step(1);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%.9g\n", took / double(n));
  }
}
