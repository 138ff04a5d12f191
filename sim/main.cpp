// sim/main.cpp: the mpsquake program.
//
//   mpsquake waves [--threads N] [--precision double|float] [--isa NAME] [--ppw N]...
//       the default elastic job: standing P and S waves in a periodic block of
//       the wave-slope case's soft ground; prints the observed wave speeds
//       against sqrt((lambda+2mu)/rho) and sqrt(mu/rho).
//   mpsquake info
//       build and CPU: instruction sets, threads.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <tbb/info.h>

#include "mpsquake/verification.hpp"

using namespace mpsquake;

namespace {
int run_waves(unsigned threads, const std::string& precision, const std::string& isa_s,
              std::vector<int> ppws, double re_over_D) {
  const isa k = parse_isa(isa_s);
  tbb_executor ex(threads);
  const material soft = material::from_engineering("soft ground", 20, 720, 0.40);
  std::printf("mpsquake waves: material '%s' (rho %.1f kg/m3, G %.0f MPa, nu %.2f), re = %.2f D, "
              "%s, kernels %s, %u threads\n",
              soft.name.c_str(), soft.rho, soft.mu / 1e6, soft.poisson(), re_over_D,
              precision.c_str(), std::string(isa_name(k)).c_str(), ex.concurrency());
  std::printf("%6s %4s %12s %12s %10s %8s %8s\n", "wave", "ppw", "observed m/s", "theory m/s",
              "error %", "steps", "wall s");
  wave_options o;
  o.D = 2;
  o.re_over_D = re_over_D;
  o.kernels = k;
  int worst = 0;
  for (wave_kind w : {wave_kind::p, wave_kind::s})
    for (int ppw : ppws) {
      const auto t0 = std::chrono::steady_clock::now();
      const wave_measurement r = precision == "float"
                                     ? measure_plane_wave<float>(soft, w, ppw, o, ex)
                                     : measure_plane_wave<double>(soft, w, ppw, o, ex);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%6s %4d %12.3f %12.3f %10.4f %8zu %8.3f\n", w == wave_kind::p ? "P" : "S", ppw,
                  r.speed, r.theory, 100 * r.rel_error, r.steps, wall);
      if (ppw >= 40 && std::abs(r.rel_error) > 0.01) worst = 1;
    }
  std::printf(worst ? "FAIL: a wave at >= 40 particles per wavelength is off by more than 1 %%\n"
                    : "ok: every wave at >= 40 particles per wavelength within 1 %% of theory\n");
  return worst;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mpsquake: MPS earthquake response and collapse of ground"};
  app.require_subcommand(0, 1);
  unsigned threads = 0;
  std::string precision = "double", isa_s = "best";
  std::vector<int> ppws{10, 20, 40, 80};
  double re_over_D = 2.1;
  auto* waves = app.add_subcommand("waves", "observed P- and S-wave speeds against theory (default)");
  for (auto* c : {waves}) {
    c->add_option("--threads", threads, "worker threads (0: all cores)");
    c->add_option("--precision", precision, "float or double")->check(CLI::IsMember({"float", "double"}));
    c->add_option("--isa", isa_s, "kernels: best, scalar, sse2, avx2, avx512");
    c->add_option("--ppw", ppws, "particles per wavelength to run");
    c->add_option("--re", re_over_D, "influence radius re / D")->check(CLI::Range(1.5, 6.0));
  }
  auto* info = app.add_subcommand("info", "instruction sets and threads of this machine");
  CLI11_PARSE(app, argc, argv);
  try {
    if (*info) {
      std::printf("instruction sets:");
      for (isa i : available_isas()) std::printf(" %s", std::string(isa_name(i)).c_str());
      std::printf("\nbest: %s\nthreads: %d\n", std::string(isa_name(best_isa())).c_str(),
                  tbb::info::default_concurrency());
      return 0;
    }
    return run_waves(threads, precision, isa_s, ppws, re_over_D);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpsquake: error: %s\n", e.what());
    return 2;
  }
}
