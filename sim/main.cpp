// sim/main.cpp: the mpsquake program.
//
//   mpsquake run SCENE.toml --out DIR [--set key=value ...] [--threads N] [--isa NAME]
//       runs a scene file (docs/scene-files.md) and writes receivers.csv,
//       result.h5, result.xmf and receiver plots into DIR (docs/result-files.md).
//       DIR is locked for the run (DIR/.mpsquake.lock); one holding another
//       run's files is refused unless --overwrite. Ctrl-C or SIGTERM stops
//       after the current step and leaves valid files under their .part
//       names (exit 130).
//
//   mpsquake campaign CAMPAIGN.toml --out DIR [--threads N] [--set key=value ...]
//            [--shard k/N] [--merge DIR ...] [--report] [--list] [--only I ...]
//       runs the samples of a campaign file not done yet (docs/campaigns.md),
//       resuming: DIR/campaign.sqlite holds one row per sample. Under mpirun
//       (built with MPI) rank 0 hands samples out and writes the store.
//
//   mpsquake calibrate CALIBRATION.toml --out DIR [--threads N] [--set key=value ...]
//       searches the unknowns of a calibration file for its target (a collapse
//       stage, a metric's value); every evaluation a row of DIR/campaign.sqlite,
//       so a rerun resumes (docs/calibration.md).
//
//   mpsquake waves [--threads N] [--precision double|float] [--isa NAME] [--ppw N]...
//       the elastic wave check: standing P and S waves in a periodic block of
//       the wave-slope case's soft ground; prints the observed wave speeds
//       against sqrt((lambda+2mu)/rho) and sqrt(mu/rho).
//   mpsquake info
//       build and CPU: instruction sets, threads.
//   mpsquake [--help | --version]
//       without a subcommand: the help.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <tbb/info.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>

#include "mpsquake/sim/result_folder.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "mpsquake/verification.hpp"
#include "campaign/campaign_cli.hpp"

#ifndef MPSQUAKE_VERSION
#define MPSQUAKE_VERSION "unknown"
#endif
#ifndef MPSQUAKE_REVISION
#define MPSQUAKE_REVISION "unknown"
#endif
#ifndef MPSQUAKE_SCRIPTS_FROM_BIN
#define MPSQUAKE_SCRIPTS_FROM_BIN "../share/mpsquake/scripts"
#endif

using namespace mpsquake;

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int sig) {
  g_stop.store(true);
  std::signal(sig, SIG_DFL);  // a second signal ends the program at once
}

// The plot scripts, found relative to the program: <prefix>/bin/mpsquake
// finds <prefix>/share/mpsquake/scripts/<name> (installed, also after the
// prefix is moved); build/<preset>/sim/mpsquake finds the same path in its
// build tree, which links to the sources' scripts/ (sim/CMakeLists.txt).
std::filesystem::path plot_script(const char* argv0, const char* name = "plot_receivers.py") {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec) exe = fs::canonical(fs::path(argv0), ec);
  if (ec) return {};
  const fs::path p = exe.parent_path() / MPSQUAKE_SCRIPTS_FROM_BIN / name;
  return fs::exists(p) ? p : fs::path{};
}

// --threads above the cores: one line of warning (the results do not depend on
// the thread count, only the speed does).
void check_threads(unsigned threads) {
  const int cores = tbb::info::default_concurrency();
  if (cores > 0 && threads > unsigned(cores))
    std::fprintf(stderr, "mpsquake: warning: --threads %u is more than the %d cores available; "
                 "the run is oversubscribed (same results, slower)\n", threads, cores);
}

int run_file(const std::string& file, const std::string& out, const std::vector<std::string>& sets,
             unsigned threads, const std::string& isa_s, bool plots, bool quiet, bool overwrite,
             bool limits, const char* argv0) {
  // the result directory and the scene are checked before any work: an
  // empty --out, a file in its place, a directory in use or holding another
  // run's files are refused here (result_folder), in well under a second
  // a signal from here on stops the run and leaves its files (as .part)
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (out.empty()) throw std::runtime_error("--out is empty: give the result directory");
  {
    std::error_code ec;
    const auto st = std::filesystem::status(out, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_directory(st))
      throw std::runtime_error("--out " + out + ": exists and is not a directory");
  }
  const scene sc = load_scene(file, sets);
  // what the run will cost, before the folder is taken: a refusal must not
  // cost an earlier run its files (--overwrite removes them when it takes it)
  if (limits) check_fits(estimate_run(sc), sc, machine_limits(out));
  run_options o;
  o.check_limits = limits;
  o.threads = threads;
  o.kernels = parse_isa(isa_s);
  o.out = out;
  o.overwrite = overwrite;
  // held until the program ends: the plots below are written under the lock
  o.folder = result_folder::acquire(out, overwrite);
  o.progress = !quiet;
  o.stop = &g_stop;
  const run_result r = run_scene(sc, o);
  const auto& rh = r.receivers;
  std::printf("%s: %zu particles, dt %.6g s (limit %.6g s), %zu steps, %.2f s wall (setup %.2f s), "
              "%.3g particle-steps/s%s\n",
              sc.name.c_str(), r.particles, r.dt, r.limit.dt_limit, r.stats.steps,
              r.stats.wall_seconds, r.setup_seconds, r.stats.particle_steps_per_second,
              r.stats.completed ? "" : " (interrupted)");
  std::printf("%-12s %9s %9s %11s %11s\n", "receiver", "x m", "y m", "peak |ax|", "peak |ay|");
  for (std::size_t q = 0; q < rh.names.size(); ++q) {
    double px = 0, py = 0;
    for (std::size_t s = 0; s < rh.t.size(); ++s) {
      px = std::max(px, std::abs(rh.ax(s, q)));
      py = std::max(py, std::abs(rh.ay(s, q)));
    }
    std::printf("%-12s %9.2f %9.2f %11.4f %11.4f\n", rh.names[q].c_str(), rh.at[q].x, rh.at[q].y, px,
                py);
  }
  if (plots && r.stats.completed) {  // no pictures beside partial files
    const auto script = plot_script(argv0);
    if (sc.receivers.empty() && sc.biaxial.enabled) {
      // a biaxial scene without receivers: no receiver plot
    } else if (script.empty() || !std::filesystem::exists("/usr/bin/python3")) {
      std::fprintf(stderr, "mpsquake: no plots (share/mpsquake/scripts/plot_receivers.py beside the "
                   "program, or /usr/bin/python3, not found)\n");
    } else {
      const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + out + "'";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "mpsquake: warning: plotting failed (%s)\n", cmd.c_str());
    }
    // a biaxial scene: its curves and the shear band (biaxial.png, biaxial_band.png)
    const auto biaxial = plot_script(argv0, "plot_biaxial.py");
    if (sc.biaxial.enabled && !biaxial.empty() && std::filesystem::exists("/usr/bin/python3")) {
      const std::string cmd = "/usr/bin/python3 '" + biaxial.string() + "' '" + out + "'";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "mpsquake: warning: plotting failed (%s)\n", cmd.c_str());
    }
    // a scene with failure: the deformed body with the broken bonds at every stage end
    const auto collapse = plot_script(argv0, "plot_collapse.py");
    if (r.failure && !sc.biaxial.enabled && !collapse.empty() && std::filesystem::exists("/usr/bin/python3")) {
      const std::string cmd = "/usr/bin/python3 '" + collapse.string() + "' '" + out +
                              "' --all-stages --out '" + out + "'";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "mpsquake: warning: plotting failed (%s)\n", cmd.c_str());
    }
  }
  if (r.biaxial.enabled)
    std::printf("biaxial: sigma3 %.6g kPa, q_peak %.6g kPa at axial strain %.5g, initial modulus %.6g "
                "MPa, max kinetic / work %.3g (%.3g up to the peak)\n",
                r.biaxial.sigma3 / 1e3, r.biaxial.q_peak / 1e3, r.biaxial.strain_at_peak,
                r.biaxial.initial_modulus / 1e6, r.biaxial.max_kinetic_over_work,
                r.biaxial.max_kinetic_over_work_to_peak);
  if (r.failure && !r.collapse.stage.empty()) {
    std::printf("%-6s %9s %12s %9s %9s\n", "stage", "gal", "slope top m", "broken", "contacts");
    for (std::size_t k = 0; k < r.collapse.stage.size(); ++k)
      std::printf("%-6d %9.0f %12.4f %9lld %9lld%s\n", r.collapse.stage[k],
                  r.collapse.amplitude[k] * 100, r.collapse.slope_top_ux[k],
                  (long long)r.collapse.broken[k], (long long)r.collapse.contacts[k],
                  r.collapse.collapse_stage == r.collapse.stage[k] ? "  collapse" : "");
    if (r.collapse.collapse_stage == 0) std::printf("no collapse (threshold %.3g m)\n", r.collapse.threshold);
  }
  if (!r.stats.completed) {
    // the files keep their .part names: nothing incomplete looks complete
    std::printf("partial results of the stopped run in %s (receivers.csv.part, result.h5.part%s; "
                "readable, not renamed: see docs/result-files.md)\n",
                out.c_str(), std::filesystem::exists(std::filesystem::path(out) / "result.xmf.part")
                                 ? ", result.xmf.part" : "");
    return 130;
  }
  std::printf("results in %s\n", out.c_str());
  return 0;
}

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
  quiet_hdf5_for_program();
  CLI::App app{"mpsquake: MPS earthquake response and collapse of ground"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "mpsquake " MPSQUAKE_VERSION " (revision " MPSQUAKE_REVISION ")");
  constexpr unsigned max_threads = 1024;  // above it, refused: not a thread count of any machine
  unsigned threads = 0;
  std::string precision = "double", isa_s = "best";
  std::vector<int> ppws{10, 20, 40, 80};
  double re_over_D = 2.1;
  auto* waves = app.add_subcommand("waves", "observed P- and S-wave speeds against theory");
  for (auto* c : {waves}) {
    c->add_option("--threads", threads, "worker threads (0: all cores)")->check(CLI::Range(0u, max_threads));
    c->add_option("--precision", precision, "float or double")->check(CLI::IsMember({"float", "double"}));
    c->add_option("--isa", isa_s, "kernels: best, scalar, sse2, avx2, avx512");
    c->add_option("--ppw", ppws, "particles per wavelength to run");
    c->add_option("--re", re_over_D, "influence radius re / D")->check(CLI::Range(1.5, 6.0));
  }
  auto* info = app.add_subcommand("info", "instruction sets and threads of this machine");
  auto* run = app.add_subcommand("run", "run a scene file (TOML) and write its results");
  std::string scene_file, out_dir;
  std::vector<std::string> sets;
  bool no_plots = false, quiet = false, overwrite = false, no_limits = false;
  run->add_option("scene", scene_file, "scene file (TOML)")->required();
  run->add_option("--out", out_dir, "result directory")->required();
  run->add_option("--set", sets, "override a scene value: key=value (dotted TOML path)");
  run->add_option("--threads", threads, "worker threads (0: all cores)")->check(CLI::Range(0u, max_threads));
  run->add_option("--isa", isa_s, "kernels: best, scalar, sse2, avx2, avx512");
  run->add_flag("--no-plots", no_plots, "do not write PNG plots");
  run->add_flag("--quiet", quiet, "no progress lines");
  run->add_flag("--overwrite", overwrite,
                "replace the files of an earlier run in --out (without it such a directory is refused)");
  run->add_flag("--no-limits", no_limits,
                "run even when the estimate (memory, steps, output size) exceeds this machine's limits");
  auto* camp = app.add_subcommand("campaign", "run the samples of a campaign file (TOML), resuming, into a store");
  campaign_cli cc;
  camp->add_option("campaign", cc.file, "campaign file (TOML); may be left out with --report");
  camp->add_option("--out", cc.out, "campaign folder (campaign.sqlite, series/, checkpoints/)")->required();
  camp->add_option("--set", cc.sets, "override a value of the base scene for every sample: key=value");
  camp->add_option("--threads", threads, "worker threads of the one arena (0: all cores)")
      ->check(CLI::Range(0u, max_threads));
  camp->add_option("--shard", cc.shard, "run only the k-th of N shards (k/N; job arrays), merged later with --merge");
  camp->add_option("--merge", cc.merge, "merge the stores of these campaign folders (shards) into --out");
  camp->add_option("--only", cc.only, "run only these sample indices (recorded like the others)");
  camp->add_option("--limit", cc.limit, "run at most this many samples now (the rest stay pending)");
  camp->add_option("--checkpoint-every", cc.checkpoint_s, "wall seconds between a sample's checkpoints (0: none)")
      ->check(CLI::NonNegativeNumber);
  camp->add_flag("--report", cc.report, "write DIR/report.csv and plots of each metric against each parameter");
  camp->add_flag("--list", cc.list, "print the samples (index, hash, overrides) and stop");
  camp->add_flag("--retry-failed", cc.retry_failed, "run the samples that failed before again");
  camp->add_flag("--quiet", cc.quiet, "no progress lines");
#ifdef MPSQUAKE_MPI
  camp->footer("Across machines: mpirun -np N mpsquake campaign FILE --out DIR (rank 0 records, the others run samples).");
#else
  camp->footer("Built without MPI (MPSQUAKE_MPI=OFF or no MPI found): one process; --shard k/N for job arrays.");
#endif
  auto* cal = app.add_subcommand("calibrate", "search scene values that meet a target (a collapse stage, a metric)");
  calibrate_cli kc;
  cal->add_option("calibration", kc.file, "calibration file (TOML)")->required();
  cal->add_option("--out", kc.out, "calibration folder (campaign.sqlite of every evaluation, answer.toml, ...)")
      ->required();
  cal->add_option("--set", kc.sets, "override a value of the base scene for every evaluation: key=value");
  cal->add_option("--threads", threads, "worker threads (0: all cores)")->check(CLI::Range(0u, max_threads));
  cal->add_flag("--quiet", kc.quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);
  if (!*run && !*info && !*waves && !*camp && !*cal) {  // no subcommand: the help, not a run
    std::printf("%s", app.help().c_str());
    return 0;
  }
  check_threads(threads);
  try {
    if (*run) return run_file(scene_file, out_dir, sets, threads, isa_s, !no_plots, quiet, overwrite,
                              !no_limits, argv[0]);
    if (*camp) {
      if (cc.file.empty() && !cc.report) throw std::runtime_error("campaign: give the campaign file (or --report alone)");
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      cc.threads = threads;
      cc.stop = &g_stop;
      cc.plot_script = plot_script(argv[0], "plot_campaign.py");
      return campaign_command(cc, argc, argv);
    }
    if (*cal) {
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      kc.threads = threads;
      kc.stop = &g_stop;
      kc.plot_script = plot_script(argv[0], "plot_calibration.py");
      return calibrate_command(kc);
    }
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
