// bench/dispersion/dispersion.cpp: dispersion of the MPS lattice, P- and
// S-wave phase speed against particles per wavelength.
//
//   mpsquake_dispersion [--out DIR] [--threads N] [--precision double|float]
//
// For re = 2.1 D and 3.1 D, Poisson ratio 0.25, 0.40, 0.49, P and S, and
// 5 ... 80 particles per wavelength, runs the standing plane wave of
// measure_plane_wave (kernels/verification/verification.cpp) and writes
//   DIR/dispersion.csv            re_over_D,poisson,kind,ppw,speed,theory,rel_error
//   DIR/dispersion_modecheck.csv  the same runs against the eigenfrequency of the
//                                 linearised discrete lattice (lattice_plane_wave_speed):
//                                 semi-discrete (dt -> 0) and with the leapfrog step used.
// The mode check shows that the period measured is that of the intended mode,
// also at small ppw, where the box repeats the wavelength to be >= 3 re long.
// Exit status 1 if a measured speed differs from the lattice eigenmode by more
// than 0.2 %, or if a wave at >= 40 ppw is off theory by more than 1 %.
// DIR defaults to the source tree's bench/results.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "mpsquake/verification.hpp"

#ifndef MPSQUAKE_RESULTS_DIR
#define MPSQUAKE_RESULTS_DIR "bench/results"
#endif

using namespace mpsquake;

int main(int argc, char** argv) {
  std::string out = MPSQUAKE_RESULTS_DIR;
  unsigned threads = 2;
  std::string precision = "double";
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--out" && a + 1 < argc) out = argv[++a];
    else if (s == "--threads" && a + 1 < argc) threads = unsigned(std::stoul(argv[++a]));
    else if (s == "--precision" && a + 1 < argc) precision = argv[++a];
    else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--threads N] [--precision double|float]\n", argv[0]);
      return 2;
    }
  }
  if (precision != "double" && precision != "float") {
    std::fprintf(stderr, "--precision: double or float\n");
    return 2;
  }
  std::filesystem::create_directories(out);
  const std::string f1 = out + "/dispersion.csv", f2 = out + "/dispersion_modecheck.csv";
  std::FILE* csv = std::fopen(f1.c_str(), "w");
  std::FILE* chk = std::fopen(f2.c_str(), "w");
  if (!csv || !chk) {
    std::fprintf(stderr, "cannot write to %s\n", out.c_str());
    return 2;
  }
  std::fprintf(csv, "re_over_D,poisson,kind,ppw,speed,theory,rel_error\n");
  std::fprintf(chk,
               "re_over_D,poisson,kind,ppw,box_wavelengths,speed,lattice_speed_semidiscrete,"
               "lattice_speed_leapfrog,measured_over_lattice_minus_1,dt,steps\n");
  tbb_executor ex(threads);
  const int ppws[] = {5, 6, 8, 10, 15, 20, 30, 40, 60, 80};
  std::printf("%4s %5s %4s %4s %12s %12s %10s %12s %12s %10s\n", "re/D", "nu", "wave", "ppw",
              "speed m/s", "theory m/s", "error %", "lattice0 %", "lattice_dt %", "meas/lat-1");
  int bad = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (double re : {2.1, 3.1})
    for (double nu : {0.25, 0.40, 0.49}) {
      // the soft ground of the wave-slope case, with the Poisson ratio varied
      const material mat = material::from_engineering("ground", 20, 720, nu);
      for (wave_kind kind : {wave_kind::p, wave_kind::s})
        for (int ppw : ppws) {
          wave_options o;
          o.D = 2;
          o.re_over_D = re;
          const wave_measurement r = precision == "float"
                                         ? measure_plane_wave<float>(mat, kind, ppw, o, ex)
                                         : measure_plane_wave<double>(mat, kind, ppw, o, ex);
          const double l0 = lattice_plane_wave_speed<double>(mat, kind, ppw, o, 0);
          const double l1 = lattice_plane_wave_speed<double>(mat, kind, ppw, o, r.dt);
          const int reps = std::max(int(std::ceil(3 * re / ppw)), 1);
          const char* kn = kind == wave_kind::p ? "P" : "S";
          const double dev = r.speed / l1 - 1;
          std::fprintf(csv, "%.1f,%.2f,%s,%d,%.9g,%.9g,%.9g\n", re, nu, kn, ppw, r.speed, r.theory,
                       r.rel_error);
          std::fprintf(chk, "%.1f,%.2f,%s,%d,%d,%.9g,%.9g,%.9g,%.3e,%.6g,%zu\n", re, nu, kn, ppw,
                       reps, r.speed, l0, l1, dev, r.dt, r.steps);
          std::printf("%4.1f %5.2f %4s %4d %12.3f %12.3f %10.4f %12.4f %12.4f %10.2e%s\n", re, nu, kn,
                      ppw, r.speed, r.theory, 100 * r.rel_error, 100 * (l0 / r.theory - 1),
                      100 * (l1 / r.theory - 1), dev, std::abs(dev) > 2e-3 ? "  MODE?" : "");
          if (std::abs(dev) > 2e-3) bad = 1;
          if (ppw >= 40 && std::abs(r.rel_error) > 0.01) bad = 1;
        }
    }
  std::fclose(csv);
  std::fclose(chk);
  std::printf("wrote %s and %s (%s, %.1f s)\n", f1.c_str(), f2.c_str(), precision.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (bad) std::printf("FAIL: see MODE? marks or >= 40 ppw errors above 1 %%\n");
  return bad;
}
