// bench/bench_kernels.cpp: throughput of the elastic kernels, of the full
// elastic step and of the STREAM triad, on the wave-slope lattice
// (mpsquake::wave_slope_spec(2): D = 2 m, re = 2.1 D).
//
// Benchmarks (names are stable; run_benchmarks.sh and summarize.py key on them):
//   BM_StreamTriad/<threads>                      a[i] = b[i] + s c[i], 3 x 256 MiB
//   BM_Kernel/<kernel>/<real>/<isa>/<threads>     one pass over all particles
//       kernel: pressure_pass, force_pass, integrate_pass, bond_pass,
//       pressure_force_integrate_pass
//   BM_ElasticStep/<real>/<threads>               elastic_solver::step() (best isa)
//   BM_ElasticStepNoGraph/double/<threads>        the same without the flow graph (diagnostic)
//   BM_SceneStep/<elastic|boundary|damping|both|damping-bond|damping-bond-1h>/<real>/<threads>
//                                                 the wave-slope step with the viscous base
//       (2E Ricker input) and/or the Table-1 Rayleigh damping: what each costs per step;
//       damping-bond: rayleigh.form = "bond" (h 7/3/3 %: full tiles about the jump),
//       damping-bond-1h: the bond form with one h (5 %) everywhere (every tile fast)
//   BM_ElasticStepLayout/<storage>/double/<threads>  the step on the general / lattice
//       layout, in row or Morton order
//   BM_L3Triad/<threads>                          the triad on 3 x 8 MiB (cache-resident:
//       the bandwidth the kernels' own working set can get)
//
// Counters: rates per second of WALL time, measured around the benchmark loop
// (the work runs on a tbb_executor of <threads> workers; the "Time" and "CPU"
// columns of Google Benchmark are the main thread's CPU time and the wall
// time per iteration, the JSON has both as cpu_time and real_time; names carry
// no /real_time suffix):
//   bonds_per_second       physical bonds (each counted once) processed per second,
//                          i.e. bond_count() per pass / time per pass
//   slot_evals_per_second  bond evaluations: the full list evaluates each bond from
//                          both ends, 2 x bond_count() per pass (0 for integrate_pass)
//   particle_steps_per_second  particles x steps / time (step benchmarks)
//   bytes_per_second       compulsory memory traffic (model below) / time
//   bytes_per_bond         that traffic per pass (or step) / bond_count()
//   stream_fraction        bytes_per_second / STREAM triad bandwidth of the same thread
//                          count, measured at start-up (printed and in the JSON context)
//
// Self-check (before the benchmarks; --skip_selfcheck to skip): library SIMD vs
// scalar (bitwise), library 1 vs 2 threads (bitwise), and the solver's
// two-sweep step against the public passes pressure + force + integrate (to
// round-off). The step designs that lost (the half-list, fused and layout
// prototypes of the former bench/alt, the tiled storage, the slot-major
// table) and their figures: bench/README.md, "Variants that lost".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <mpsquake/aligned_vector.hpp>
#include <mpsquake/diagnostics.hpp>
#include <mpsquake/executor.hpp>
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/sim/motion.hpp>
#include <mpsquake/sim/run.hpp>
#include <mpsquake/sim/scenes.hpp>
#include <mpsquake/solver.hpp>
#include <mpsquake/timestep.hpp>

using namespace mpsquake;

namespace {

// ------------------------------------------------------------------ set-up

constexpr std::size_t grain = 1024;  // particles per task, as solver_options' default

mpsquake::executor& exec(unsigned threads) {
  static tbb_executor e1(1), e2(2);
  return threads == 1 ? static_cast<executor&>(e1) : static_cast<executor&>(e2);
}

// A small random state so that every bond is stretched and does work (a state
// at rest would only multiply zeros): u, theta ~ 1e-5, v ~ 1e-2 m/s.
template <class Real>
void perturb(model<Real>& m) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    m.set_displacement(i, 1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng));
    m.vx[i] = Real(1e-2 * u(rng));
    m.vy[i] = Real(1e-2 * u(rng));
    m.om[i] = Real(5e-3 * u(rng));
  }
}

// The wave-slope lattice as the scene stores it (row order, lattice layout),
// with the small random state.
template <class Real>
const model<Real>& base_model() {
  static const model<Real> m = [] {
    model<Real> b = build_lattice<Real>(wave_slope_spec(2));
    perturb(b);
    return b;
  }();
  return m;
}

// The same scene in the library's storage options (BM_ElasticStepLayout):
// general layout (per-slot r0 arrays) and lattice layout (the default of
// wave_slope_spec), each in row order (the default, lattice_spec::order)
// and, with the suffix _morton, in the Morton order of cells of re.
struct storage_variant {
  const char* name;
  bool lattice;
  particle_order order = particle_order::rows;
};
const storage_variant storage_variants[] = {
    {"general", false},
    {"lattice", true},
    {"general_morton", false, particle_order::morton},
    {"lattice_morton", true, particle_order::morton},
};
template <class Real>
model<Real> storage_model(const storage_variant& v) {
  lattice_spec s = wave_slope_spec(2);
  s.lattice_layout = v.lattice;
  s.order = v.order;
  model<Real> m = build_lattice<Real>(s);
  perturb(m);
  return m;
}

const dt_estimate& dt_limit() {
  static const dt_estimate e = estimate_stable_dt(base_model<double>());
  return e;
}
double step_dt() { return 0.5 * dt_limit().dt_limit; }

// -------------------------------------------------- compulsory traffic model
//
// Bytes that must cross the memory interface per pass, from the layout
// (Sr = sizeof(Real), Si = sizeof(index_t<Real>), K = slots, S = stride):
//   slot tables, streamed once per pass, per particle:
//     general layout  T = K (Si + 3 Sr)   (j, r0x, r0y, inv_r0 per slot)
//     lattice layout  T = K Si            (j only; r0 is a per-direction constant)
//     plus 4 K / 16 for the run table (neighbour_view::runs)
//   pressure_pass         S [T +  6 Sr]   reads ux uy qs qc lam, writes p
//   force_pass            S [T +  9 Sr]   reads ux uy qs qc mu p, writes fx fy tq
//   integrate_pass        S [    19 Sr]   reads fx fy tq vx vy om inv_m inv_i ux uy th,
//                                          writes vx vy om ux uy th qs qc
//   bond_pass             S [T + 10 Sr]   reads ux uy qs qc mu lam, writes p fx fy tq
//   pressure_force_integrate_pass
//                         S [T + 23 Sr]   reads ux uy p fx fy tq vx vy om inv_m inv_i th,
//                                          writes fx fy tq vx vy om ux uy th qs qc
//   elastic step (library, two sweeps)  bond_pass + pressure_force_integrate_pass
// Neighbour values fetched by the gathers or loaded as runs are counted as
// cache hits (the row order keeps a batch's neighbours within a few cache
// lines of the streamed arrays), and stores are counted once (no write-allocate), as in
// STREAM's own byte count (triad: 24 bytes per element). Divide by
// bond_count() for bytes per bond.
enum class kern { pressure, force, integrate, bond, pressure_force_integrate };
const char* kern_name(kern k) {
  switch (k) {
    case kern::pressure: return "pressure_pass";
    case kern::force: return "force_pass";
    case kern::integrate: return "integrate_pass";
    case kern::bond: return "bond_pass";
    case kern::pressure_force_integrate: return "pressure_force_integrate_pass";
  }
  return "?";
}

template <class Real>
double pass_bytes(kern k, const model<Real>& m) {
  const double Sr = sizeof(Real), Si = sizeof(index_t<Real>), K = m.slots, S = double(m.stride);
  const auto nv = m.neighbours();
  double slot = nv.lattice_r0x ? K * Si : K * (Si + 3 * Sr);
  if (nv.runs) slot += 4 * K / double(max_lanes);
  switch (k) {
    case kern::pressure: return S * (slot + 6 * Sr);
    case kern::force: return S * (slot + 9 * Sr);
    case kern::integrate: return S * 19 * Sr;
    case kern::bond: return S * (slot + 10 * Sr);
    case kern::pressure_force_integrate: return S * (slot + 23 * Sr);
  }
  return 0;
}
template <class Real>
double step_bytes(const model<Real>& m) {
  return pass_bytes(kern::bond, m) + pass_bytes(kern::pressure_force_integrate, m);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// STREAM triad bandwidth (bytes/s) per thread count, measured in main()
std::map<unsigned, double> g_stream;

void add_traffic_counters(benchmark::State& st, double bytes_per_iter, double bonds, double sec) {
  const double it = double(st.iterations());
  st.counters["bytes_per_second"] = (bytes_per_iter * it) / sec;
  st.counters["bytes_per_bond"] = bytes_per_iter / bonds;
}
void add_stream_fraction(benchmark::State& st, double bytes_per_iter, unsigned threads, double sec) {
  const auto s = g_stream.find(threads);
  if (s == g_stream.end() || s->second <= 0) return;
  st.counters["stream_fraction"] =
      (bytes_per_iter * double(st.iterations()) / s->second) / sec;
}

// ------------------------------------------------------------- STREAM triad

constexpr std::size_t triad_n = std::size_t(1) << 25;  // 32 Mi doubles = 256 MiB per array

struct triad_arrays {
  avector<double> a, b, c;
  triad_arrays() : a(triad_n), b(triad_n), c(triad_n) {
    // first touch by the workers that will use the pages
    exec(2).parallel_for(triad_n, std::size_t(1) << 16, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) {
        a[i] = 0;
        b[i] = 1;
        c[i] = 2;
      }
    });
  }
};
triad_arrays& triad() {
  static triad_arrays t;
  return t;
}

void triad_once(unsigned threads, double s) {
  auto& t = triad();
  double* a = t.a.data();
  const double* b = t.b.data();
  const double* c = t.c.data();
  exec(threads).parallel_for(triad_n, std::size_t(1) << 16, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) a[i] = b[i] + s * c[i];
  });
  benchmark::DoNotOptimize(a);
  benchmark::ClobberMemory();
}

double calibrate_stream(unsigned threads) {
  triad_once(threads, 3.0);
  double best = 1e300;
  for (int r = 0; r < 7; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    triad_once(threads, 3.0);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 24.0 * double(triad_n) / best;
}

// the same triad on a cache-resident working set (3 x 8 MiB, about the size
// of the elastic step's streamed arrays): the bandwidth the kernels can get
// from the cache hierarchy when the lattice fits in L3
constexpr std::size_t l3_n = std::size_t(1) << 20;
void BM_L3Triad(benchmark::State& st, unsigned threads) {
  avector<double> a(l3_n, 0.0), b(l3_n, 1.0), c(l3_n, 2.0);
  double* pa = a.data();
  const double* pb = b.data();
  const double* pc = c.data();
  auto once = [&] {
    exec(threads).parallel_for(l3_n, std::size_t(1) << 14, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) pa[i] = pb[i] + 3.0 * pc[i];
    });
    benchmark::DoNotOptimize(pa);
    benchmark::ClobberMemory();
  };
  once();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) once();
  const double sec = seconds_since(t0);
  st.counters["bytes_per_second"] =
      (24.0 * double(l3_n) * double(st.iterations())) / sec;
  st.counters["elements"] = double(l3_n);
}

void BM_StreamTriad(benchmark::State& st, unsigned threads) {
  triad_once(threads, 3.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) triad_once(threads, 3.0);
  const double sec = seconds_since(t0);
  st.counters["bytes_per_second"] =
      (24.0 * double(triad_n) * double(st.iterations())) / sec;
  st.counters["elements"] = double(triad_n);
}

// ----------------------------------------------------------------- kernels

template <class Real>
void BM_Kernel(benchmark::State& st, kern k, isa which, unsigned threads) {
  model<Real> m = base_model<Real>();
  executor& ex = exec(threads);
  const auto nv = m.neighbours();
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  const auto vv = m.velocities();
  const auto out = m.next_state();
  const auto fv = m.forces();
  const step_params<Real> sp{Real(step_dt())};
  Real* p = m.p.data();
  const force_view<Real> nostore{};
  // inputs of the later passes: p, then f of the current state
  ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { pressure_pass<Real>(which, nv, mv, sv, pc, p, b, e); });
  ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { force_pass<Real>(which, nv, mv, sv, pc, p, fv, b, e); });
  // the elastic part of f from the bond pass (input of pressure_force_integrate_pass)
  struct { avector<Real> fx, fy, tq; } fe;
  if (k == kern::pressure_force_integrate) {
    ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { bond_pass<Real>(which, nv, mv, sv, pc, p, fv, b, e); });
    fe.fx = m.fx;
    fe.fy = m.fy;
    fe.tq = m.tq;
  }
  auto run = [&] {
    switch (k) {
      case kern::pressure:
        ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { pressure_pass<Real>(which, nv, mv, sv, pc, p, b, e); });
        break;
      case kern::force:
        ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { force_pass<Real>(which, nv, mv, sv, pc, p, fv, b, e); });
        break;
      case kern::integrate:
        ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { integrate_pass<Real>(which, mv, sv, fv, vv, out, sp, b, e); });
        break;
      case kern::bond:
        ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { bond_pass<Real>(which, nv, mv, sv, pc, p, fv, b, e); });
        break;
      case kern::pressure_force_integrate:
        // f is completed in place: restore the bond pass's elastic part each time
        ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) {
          std::copy(fe.fx.begin() + long(b), fe.fx.begin() + long(e), m.fx.begin() + long(b));
          std::copy(fe.fy.begin() + long(b), fe.fy.begin() + long(e), m.fy.begin() + long(b));
          std::copy(fe.tq.begin() + long(b), fe.tq.begin() + long(e), m.tq.begin() + long(b));
          pressure_force_integrate_pass<Real>(which, nv, mv, sv, pc, p, fv, vv, out, sp, nostore, b, e);
        });
        break;
    }
  };
  run();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    run();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double bonds = double(m.bond_count());
  const double it = double(st.iterations());
  st.counters["bonds_per_second"] = (bonds * it) / sec;
  st.counters["slot_evals_per_second"] =
      (k == kern::integrate ? 0.0 : 2 * bonds * it) / sec;
  st.counters["particles_per_second"] = (double(m.particles()) * it) / sec;
  add_traffic_counters(st, pass_bytes(k, m), bonds, sec);
  add_stream_fraction(st, pass_bytes(k, m), threads, sec);
}

// ------------------------------------------------------------ elastic step

template <class Real>
void BM_ElasticStep(benchmark::State& st, unsigned threads) {
  model<Real> m = base_model<Real>();
  elastic_solver<Real> sol(m, step_dt(), dt_limit(), exec(threads), {best_isa(), grain});
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double it = double(st.iterations());
  const double bonds = double(m.bond_count());
  st.counters["particle_steps_per_second"] = (double(m.particles()) * it) / sec;
  st.counters["bonds_per_second"] = (bonds * it) / sec;
  add_traffic_counters(st, step_bytes(m), bonds, sec);
  add_stream_fraction(st, step_bytes(m), threads, sec);
  st.SetLabel(std::string(isa_name(best_isa())));
}

// The wave-slope step with the scene's extras: the viscous base (dashpots and
// 2E input on the bottom row) and particle-wise Rayleigh damping (7/3/3 %,
// or 5 % everywhere with one_h). All variants run the same dt (below the
// damped limit); the cost per step is what differs. The bond form reports
// the fraction of its tiles that run the full bond form (full_tiles).
template <class Real>
void BM_SceneStep(benchmark::State& st, bool boundary, bool damping, unsigned threads,
                  rayleigh_form form = rayleigh_form::particle, bool one_h = false) {
  model<Real> m = base_model<Real>();
  if (damping) {
    const double h[3] = {0.07, 0.03, 0.03};
    for (std::size_t k = 0; k < 3; ++k) m.materials[k].damping = one_h ? 0.05 : h[k];
    m.set_rayleigh(2, 8, form);
  }
  std::vector<viscous_boundary> vb;
  if (boundary) {
    viscous_boundary b;
    b.ids = base_row(m);
    const material& rock = m.materials[2];
    b.rate_x = rock.vs() / m.D;
    b.rate_y = rock.vp() / m.D;
    std::shared_ptr<const motion> r = make_ricker(1.0, 4.0, 0.5);
    b.input_x = r;
    b.input_y = r;
    vb.push_back(std::move(b));
  }
  elastic_solver<Real> sol(m, 0.2 * step_dt(), dt_limit(), exec(threads), {best_isa(), grain},
                           std::move(vb));
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double it = double(st.iterations());
  st.counters["particle_steps_per_second"] = (double(m.particles()) * it) / sec;
  st.counters["bonds_per_second"] = (double(m.bond_count()) * it) / sec;
  if (m.bond_damped()) st.counters["full_tiles"] = m.bond_full_fraction();
  st.SetLabel(std::string(isa_name(best_isa())));
}

// Diagnostic: the same solver step through the default executor::plan. This
// forwarding executor does not override plan, so the solver's stages run in
// table order, each through executor::parallel_for on the same tbb_executor
// (each loop entering the arena on its own), where tbb_executor's own plan
// runs this chain of stages inside one entry into its arena.
class forwarding_executor final : public executor {
 public:
  explicit forwarding_executor(executor& e) : e_(e) {}
  unsigned concurrency() const noexcept override { return e_.concurrency(); }
  void parallel_for(std::size_t n, std::size_t g, range_fn body) override { e_.parallel_for(n, g, body); }

 private:
  executor& e_;
};

void BM_ElasticStepNoGraph(benchmark::State& st, unsigned threads) {
  model<double> m = base_model<double>();
  forwarding_executor fx(exec(threads));
  elastic_solver<double> sol(m, step_dt(), dt_limit(), fx, {best_isa(), grain});
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double it = double(st.iterations());
  st.counters["particle_steps_per_second"] = (double(m.particles()) * it) / sec;
  st.counters["bonds_per_second"] = (double(m.bond_count()) * it) / sec;
  st.SetLabel(std::string(isa_name(best_isa())) + ", no flow graph");
}

// Same step on the library's storage options.
void BM_ElasticStepLayout(benchmark::State& st, storage_variant v, unsigned threads) {
  model<double> m = storage_model<double>(v);
  elastic_solver<double> sol(m, step_dt(), dt_limit(), exec(threads), {best_isa(), grain});
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double it = double(st.iterations());
  const double bonds = double(m.bond_count());
  st.counters["particle_steps_per_second"] = (double(m.particles()) * it) / sec;
  st.counters["bonds_per_second"] = (bonds * it) / sec;
  add_traffic_counters(st, step_bytes(m), bonds, sec);
  add_stream_fraction(st, step_bytes(m), threads, sec);
  st.SetLabel(std::string(isa_name(best_isa())) + ", " + std::to_string(m.particles()) + " particles");
}

// -------------------------------------------------------------- self-check

template <class Real>
double max_abs(const avector<Real>& a, std::size_t n) {
  double r = 0;
  for (std::size_t i = 0; i < n; ++i) r = std::max(r, std::abs(double(a[i])));
  return r;
}
template <class Real>
double max_rel_diff(const avector<Real>& a, const avector<Real>& b, std::size_t n) {
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) d = std::max(d, std::abs(double(a[i]) - double(b[i])));
  const double s = max_abs(a, n);
  return s > 0 ? d / s : d;
}

template <class Real>
void library_eval(model<Real>& m, isa which, executor& ex) {
  const auto nv = m.neighbours();
  const auto mv = m.material_data();
  const auto sv = m.state();
  const auto pc = m.coeffs();
  const auto fv = m.forces();
  Real* p = m.p.data();
  ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { pressure_pass<Real>(which, nv, mv, sv, pc, p, b, e); });
  ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) { force_pass<Real>(which, nv, mv, sv, pc, p, fv, b, e); });
}

// The step from the public passes pressure_pass, force_pass, integrate_pass
// (three evaluations of the bond kinematics): the solver's two-sweep step
// sums in another order, so it agrees to round-off.
void library_pass_steps(model<double>& m, std::size_t n, executor& ex) {
  const isa which = best_isa();
  const step_params<double> sp{step_dt()};
  for (std::size_t k = 0; k < n; ++k) {
    library_eval(m, which, ex);
    const auto mv = m.material_data();
    const auto sv = m.state();
    const auto fv = m.forces();
    const auto vv = m.velocities();
    const auto out = m.next_state();
    ex.parallel_for(m.stride, grain, [&](std::size_t b, std::size_t e) {
      integrate_pass<double>(which, mv, sv, fv, vv, out, sp, b, e);
    });
    m.swap_state();
  }
}

bool self_check() {
  bool ok = true;
  auto report = [&](const char* what, double v, double tol) {
    const bool pass = v <= tol;
    ok = ok && pass;
    std::printf("  %-62s %10.3e  (tol %.0e) %s\n", what, v, tol, pass ? "ok" : "FAIL");
  };
  auto same = [&](const char* what, bool eq, bool must) {
    if (must) ok = ok && eq;
    std::printf("  %-62s %10s  %s\n", what, eq ? "bitwise" : "differs",
                must ? (eq ? "ok" : "FAIL") : "(expected to differ)");
  };
  const model<double>& base = base_model<double>();
  std::printf("self-check on the wave-slope lattice: %zu particles, %zu bonds, %d slots, stride %zu\n",
              base.n, base.bond_count(), base.slots, base.stride);

  // library: every isa against the scalar twin (pressure, force), double and float
  {
    model<double> ref = base;
    library_eval(ref, isa::scalar, exec(1));
    for (isa i : available_isas()) {
      if (i == isa::scalar) continue;
      model<double> m = base;
      library_eval(m, i, exec(2));
      const std::string w = "library double " + std::string(isa_name(i)) + " vs scalar: p, f, t";
      const double d = std::max({max_rel_diff(ref.p, m.p, m.n), max_rel_diff(ref.fx, m.fx, m.n),
                                 max_rel_diff(ref.fy, m.fy, m.n), max_rel_diff(ref.tq, m.tq, m.n)});
      report(w.c_str(), d, 0.0);
    }
  }
  // library: 1 vs 2 threads, bitwise
  const std::size_t nsteps = 50;
  model<double> lib1 = base, lib2 = base;
  {
    elastic_solver<double> s1(lib1, step_dt(), dt_limit(), exec(1), {best_isa(), grain});
    elastic_solver<double> s2(lib2, step_dt(), dt_limit(), exec(2), {best_isa(), grain});
    s1.step(nsteps);
    s2.step(nsteps);
    same("library step x50: 1 vs 2 threads", state_hash(lib1) == state_hash(lib2), true);
  }
  model<double> old1 = base;  // the three-evaluation step of the public passes
  library_pass_steps(old1, nsteps, exec(2));
  {
    double du = 0;
    for (std::size_t i = 0; i < base.n; ++i)
      du = std::max({du, std::abs(old1.ux[old1.cur][i] - lib1.ux[lib1.cur][i]),
                     std::abs(old1.uy[old1.cur][i] - lib1.uy[lib1.cur][i])});
    report("library solver step x50 vs pressure+force+integrate passes: max |du| / max |u|",
           du / max_abs(lib1.ux[lib1.cur], lib1.n), 1e-10);
  }
  return ok;
}

// ---------------------------------------------------------- registration

// best-of-N: "min" of the times and "max" of the rates are the least disturbed
// repetitions (the statistic is applied to every field, so read "min" for
// times and "max" for counters).
benchmark::internal::Benchmark* common(benchmark::internal::Benchmark* b, benchmark::TimeUnit u) {
  return b->Unit(u)
      ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
      ->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

void register_all() {
  for (unsigned t : {1u, 2u})
    common(benchmark::RegisterBenchmark(("BM_StreamTriad/" + std::to_string(t)).c_str(), BM_StreamTriad, t), benchmark::kMillisecond);
  for (unsigned t : {1u, 2u})
    common(benchmark::RegisterBenchmark(("BM_L3Triad/" + std::to_string(t)).c_str(), BM_L3Triad, t), benchmark::kMicrosecond);
  for (kern k : {kern::pressure, kern::force, kern::integrate, kern::bond, kern::pressure_force_integrate})
    for (const char* real : {"float", "double"})
      for (isa i : available_isas())
        for (unsigned t : {1u, 2u}) {
          const std::string name = std::string("BM_Kernel/") + kern_name(k) + "/" + real + "/" +
                                   std::string(isa_name(i)) + "/" + std::to_string(t);
          auto* b = std::string(real) == "float"
                        ? benchmark::RegisterBenchmark(name.c_str(), BM_Kernel<float>, k, i, t)
                        : benchmark::RegisterBenchmark(name.c_str(), BM_Kernel<double>, k, i, t);
          common(b, benchmark::kMicrosecond);
        }
  for (unsigned t : {1u, 2u})
    common(benchmark::RegisterBenchmark(("BM_ElasticStepNoGraph/double/" + std::to_string(t)).c_str(), BM_ElasticStepNoGraph, t),
           benchmark::kMicrosecond);
  for (const storage_variant& v : storage_variants)
    for (unsigned t : {1u, 2u})
      common(benchmark::RegisterBenchmark((std::string("BM_ElasticStepLayout/") + v.name + "/double/" + std::to_string(t)).c_str(),
                                          BM_ElasticStepLayout, v, t), benchmark::kMicrosecond);
  for (unsigned t : {1u, 2u}) {
    common(benchmark::RegisterBenchmark(("BM_ElasticStep/float/" + std::to_string(t)).c_str(), BM_ElasticStep<float>, t), benchmark::kMicrosecond);
    common(benchmark::RegisterBenchmark(("BM_ElasticStep/double/" + std::to_string(t)).c_str(), BM_ElasticStep<double>, t), benchmark::kMicrosecond);
  }
  for (unsigned t : {1u, 2u})
    for (const char* prec : {"float", "double"})
      for (int v = 0; v < 6; ++v) {
        // damping-bond: the damping with rayleigh.form = "bond"; -1h: one h
        const char* vn[] = {"elastic", "boundary", "damping", "both", "damping-bond", "damping-bond-1h"};
        const bool b = v == 1 || v == 3, d = v >= 2, one_h = v == 5;
        const rayleigh_form f = v >= 4 ? rayleigh_form::bond : rayleigh_form::particle;
        const std::string name = std::string("BM_SceneStep/") + vn[v] + "/" + prec + "/" + std::to_string(t);
        common(std::string(prec) == "float"
                   ? benchmark::RegisterBenchmark(name.c_str(), BM_SceneStep<float>, b, d, t, f, one_h)
                   : benchmark::RegisterBenchmark(name.c_str(), BM_SceneStep<double>, b, d, t, f, one_h),
               benchmark::kMicrosecond);
      }
}

}  // namespace

int main(int argc, char** argv) {
  bool skip_check = false, check_only = false;
  std::vector<char*> args;
  for (int a = 0; a < argc; ++a) {
    if (std::strcmp(argv[a], "--skip_selfcheck") == 0)
      skip_check = true;
    else if (std::strcmp(argv[a], "--selfcheck_only") == 0)
      check_only = true;
    else
      args.push_back(argv[a]);
  }
  int n = int(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

  const model<double>& m = base_model<double>();
  std::printf("wave-slope lattice: %zu particles, %zu bonds, %d slots, stride %zu; dt = %.4e s (0.5 x limit)\n",
              m.n, m.bond_count(), m.slots, m.stride, step_dt());
  benchmark::AddCustomContext("lattice", "wave_slope_spec(2): " + std::to_string(m.n) + " particles, " +
                                             std::to_string(m.bond_count()) + " bonds, " +
                                             std::to_string(m.slots) + " slots");
  benchmark::AddCustomContext("particles", std::to_string(m.n));
  benchmark::AddCustomContext("bonds", std::to_string(m.bond_count()));
  benchmark::AddCustomContext("best_isa", std::string(isa_name(best_isa())));
  if (!skip_check) {
    const bool ok = self_check();
    std::printf("self-check: %s\n", ok ? "PASS" : "FAIL");
    benchmark::AddCustomContext("selfcheck", ok ? "pass" : "FAIL");
    if (!ok) return 1;
    if (check_only) return 0;
  }
  for (unsigned t : {1u, 2u}) {
    g_stream[t] = calibrate_stream(t);
    std::printf("STREAM triad calibration, %u thread(s): %.2f GB/s\n", t, g_stream[t] / 1e9);
    benchmark::AddCustomContext("stream_triad_" + std::to_string(t) + "t_GBps", std::to_string(g_stream[t] / 1e9));
  }
  std::fflush(stdout);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
