// bench/surface_wave/surface_wave.cpp: speed of a surface (Rayleigh) pulse
// along a free surface of the MPS lattice, on a surface along a lattice axis
// (angle 0) and on a 45-degree staircase cut of the lattice (angle 45, the
// slope face of the wave-slope case).
//
//   mpsquake_surface_wave [--D 2] [--angle 0|45] [--re 2.1] [--threads 2] [--out FILE.csv]
//   (default out: bench/results/surface_wave_D<D>_a<angle>.csv, a run output git ignores)
//
// The body is a half-space block of soft ground (the wave-slope case's
// soft layer: 720 MPa, nu = 0.40, 20 kN/m3), 900 m along the surface and
// 500 m deep, undamped, free on every side. Its surface line passes through
// (600, 261), the case's slope top, so the lattice sites fall on it as in the
// case (the face x + y = 861 and the crest y = 261). A vertical (surface-
// normal) velocity pulse, a Gaussian of radius sigma = 10 m about a surface
// point, starts a Lamb pulse; the surface particles nearest the points 100,
// 200, 300 and 400 m from the source record the surface-normal and
// tangential displacement every step. FILE.csv holds
//   t, n100, t100, n200, t200, ...
// and its header comment the scene; bench/surface_wave/speed.py fits the
// arrival-time differences (the Rayleigh pulse speed) and compares it with
// the exact Rayleigh speed.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/executor.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

using namespace mpsquake;

#ifndef MPSQUAKE_RESULTS_DIR
#define MPSQUAKE_RESULTS_DIR "bench/results"
#endif

int main(int argc, char** argv) {
  double D = 2, angle = 0, re = 2.1, duration = 0.9;
  unsigned threads = 2;
  std::string out;
  surface_correction sc = surface_correction::none;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) throw std::invalid_argument(s + ": expected a value");
      return argv[++a];
    };
    if (s == "--D") D = std::stod(next());
    else if (s == "--angle") angle = std::stod(next());
    else if (s == "--re") re = std::stod(next());
    else if (s == "--threads") threads = unsigned(std::stoul(next()));
    else if (s == "--duration") duration = std::stod(next());
    else if (s == "--out") out = next();
    else if (s == "--surface") {
      const std::string v = next();
      if (v == "none") sc = surface_correction::none;
      else if (v == "volume") sc = surface_correction::volume;
      else if (v == "moment") sc = surface_correction::moment;
      else throw std::invalid_argument("--surface: expected none, volume or moment, got " + v);
    }
    else {
      std::fprintf(stderr, "usage: %s --D D --angle 0|45 [--re 2.1] [--threads N] [--duration s] [--surface none|volume|moment] [--out FILE.csv]\n",
                   argv[0]);
      return 2;
    }
  }
  if (out.empty()) {  // by default beside the records, as a run output (not committed)
    char name[96];
    std::snprintf(name, sizeof name, "/surface_wave_D%g_a%g.csv", D, angle);
    out = std::string(MPSQUAKE_RESULTS_DIR) + name;
  }
  const double al = angle * std::numbers::pi / 180;
  const point2 O{600, 261};
  const point2 t{std::cos(al), -std::sin(al)};      // along the surface
  const point2 nin{-std::sin(al), -std::cos(al)};   // into the body
  auto at = [&](double s, double d) { return point2{O.x + s * t.x + d * nin.x, O.y + s * t.y + d * nin.y}; };
  const double s0 = -300, s1 = 600, depth = 500;
  // shift the frame so that every site has positive coordinates (the lattice
  // origin stays where it is: sites at D/2 + i D)
  lattice_spec spec;
  spec.D = D;
  spec.re_over_D = re;
  spec.domain.vertices = {at(s0, 0), at(s0, depth), at(s1, depth), at(s1, 0)};
  // the block reaches below y = 0 when turned: move it up and right by a
  // whole number of D so that the sites' relation to the surface is kept
  double minx = 1e300, miny = 1e300;
  for (auto& v : spec.domain.vertices) minx = std::min(minx, v.x), miny = std::min(miny, v.y);
  const double sx = minx < 0 ? std::ceil(-minx / D + 1) * D : 0;
  const double sy = miny < 0 ? std::ceil(-miny / D + 1) * D : 0;
  for (auto& v : spec.domain.vertices) v.x += sx, v.y += sy;
  const point2 Os{O.x + sx, O.y + sy};
  spec.materials = {material::from_engineering("soft ground", 20, 720, 0.40)};
  // the lattice, then the correction's factors (timed apart: the set-up cost)
  const auto tb = std::chrono::steady_clock::now();
  model<double> m = build_lattice<double>(spec);
  const auto tf = std::chrono::steady_clock::now();
  m.set_surface_correction(sc);
  const auto te = std::chrono::steady_clock::now();
  const double build_s = std::chrono::duration<double>(te - tb).count();
  const double factor_s = std::chrono::duration<double>(te - tf).count();
  std::fprintf(stderr, "build (surface %s): %zu particles, %.3f s, of which the factors %.3f s\n",
               to_string(sc), m.n, build_s, factor_s);
  tbb_executor ex(threads);
  const dt_estimate est = estimate_stable_dt(m, {}, &ex);
  const double dt = 0.9 * est.dt_limit;

  // source: surface-normal velocity pulse about the surface point s = 0
  const double sigma = 10, v0 = 1e-3;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double dx = m.x0[i] - Os.x, dy = m.y0[i] - Os.y;
    const double g = v0 * std::exp(-(dx * dx + dy * dy) / (sigma * sigma));
    m.vx[i] = g * nin.x;
    m.vy[i] = g * nin.y;
  }
  // receivers: the particle nearest each surface point (inside the body)
  const std::array<double, 4> dist{100, 200, 300, 400};
  std::vector<std::size_t> rec;
  for (double s : dist) {
    const point2 p{Os.x + s * t.x, Os.y + s * t.y};
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t i = 0; i < m.n; ++i) {
      const double d2 = (m.x0[i] - p.x) * (m.x0[i] - p.x) + (m.y0[i] - p.y) * (m.y0[i] - p.y);
      if (d2 < bd) bd = d2, best = i;
    }
    rec.push_back(best);
  }
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 2;
  }
  const material& mt = spec.materials[0];
  std::fprintf(f, "# surface_wave D=%g angle=%g re=%g surface=%s particles=%zu dt=%.9g vs=%.9g vp=%.9g nu=%.6f sigma=%g\n",
               D, angle, re, to_string(sc), m.particles(), dt, mt.vs(), mt.vp(), mt.poisson(), sigma);
  for (std::size_t r = 0; r < rec.size(); ++r) {
    const double ds = (m.x0[rec[r]] - Os.x) * t.x + (m.y0[rec[r]] - Os.y) * t.y;
    const double dn = (m.x0[rec[r]] - Os.x) * nin.x + (m.y0[rec[r]] - Os.y) * nin.y;
    std::fprintf(f, "# receiver %g m: particle at s = %.4f m, depth %.4f m\n", dist[r], ds, dn);
  }
  std::fprintf(f, "t");
  for (double s : dist) std::fprintf(f, ",n%g,t%g", s, s);
  std::fprintf(f, "\n");
  elastic_solver<double> sol(m, dt, est, ex);
  const auto nsteps = std::size_t(std::ceil(duration / dt));
  double step_s = 0;  // the solver's steps alone (the records' writing aside)
  for (std::size_t k = 0; k <= nsteps; ++k) {
    const auto st = m.state();
    std::fprintf(f, "%.9g", double(k) * dt);
    for (std::size_t i : rec)
      std::fprintf(f, ",%.9e,%.9e", st.ux[i] * nin.x + st.uy[i] * nin.y, st.ux[i] * t.x + st.uy[i] * t.y);
    std::fprintf(f, "\n");
    if (k < nsteps) {
      const auto t0 = std::chrono::steady_clock::now();
      sol.step();
      step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  std::fclose(f);
  std::printf("D = %g, angle %g, surface %s: %zu particles, dt %.6g s, %zu steps, build %.3f s, "
              "steps %.3f s = %.3f ns per particle-step -> %s\n",
              D, angle, to_string(sc), m.particles(), dt, nsteps, build_s, step_s,
              1e9 * step_s / (double(nsteps) * double(m.particles())), out.c_str());
  return 0;
}
