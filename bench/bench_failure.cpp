// bench/bench_failure.cpp: the cost of failure and contacts (issue 4, "What
// must be measured"): the elastic step against the step of a scene with
// failure, per particle-step, from 5 k to 320 k particles, and contact
// detection's share of the failing step; plus the centrifuge-collapse scene's
// particles (cases/centrifuge-collapse.toml) under the elastic and the
// failure step.
//
// Bodies: a rectangular block of nx x ny particles (D = 1 m, re = 2.1 D, one
// soil material: 16 kN/m3, G = 60 MPa, nu = 0.30, phi = 30 deg), built with
// build_lattice with lattice_layout = false, the general layout that the
// failure solver's scenes use (run_failure.cpp builds from points with it).
// N = 100x50, 200x100, 400x200, 800x400 = 5,000, 20,000, 80,000, 320,000.
//
// Benchmarks:
//   BM_StepScaling/<variant>/<N>/<threads>
//     elastic          elastic_solver on the block (general layout, undamped);
//                      the state: u, theta ~ 1e-5, v ~ 1e-2 m/s, random
//     elastic_lattice  the same on the lattice layout (what build_lattice gives an
//                      elastic scene by default): for reference
//     failure          failure_solver on the body of elastic_lattice (the lattice
//                      layout, as the failure scenes build theirs: build_scene_body),
//                      failure on but nothing failing (cohesion 1e12 Pa), no
//                      gravity: the cost of having failure enabled
//     failing          failure_solver on a body that is failing (lattice layout): every batch
//                      starts from the same saved state (u uniform in +-2 % of D
//                      per component, theta in +-0.02, v = 0; cohesion 0.3 MPa,
//                      phi = 30 deg), takes one untimed step (the first build of
//                      the contact candidates, the first wave of breaks) and then
//                      times `failing_batch` steps; re-creating the state is not
//                      timed (PauseTiming). Counters: slipping bonds per step,
//                      bonds broken per step, contacts (mean over the timed
//                      steps), candidate builds per step, as fractions of the bonds
//     failing_twopass  failing with the pressure, force and contact passes run one
//                      after the other over all particles (failure_solver_options::
//                      fused = false) instead of as one sweep (the default)
//     <variant>_morton the same four on the block stored in the Morton order of
//                      cells of re (particle_order::morton) instead of row by row
//                      (particle_order::rows, the default): the neighbours of a
//                      batch gathered instead of loaded as contiguous runs
//   BM_ContactShare/<failure|failing|failing_twopass>/<N>/<threads>
//     the same workloads; counters: the share of the step's wall time in each
//     node from failure_solver::timings() (share_candidates, share_pressure,
//     share_force, share_contacts, share_walls, share_integrate, share_counts;
//     the fused sweep's time split among pressure, force and contacts by its
//     tasks' time in each) and
//     contact_share = share_candidates + share_contacts (as the collapse report
//     of mpsquake run computes it)
//   BM_Centrifuge/<elastic|failure>/<threads>
//     the particles of cases/centrifuge-collapse.toml as mpsquake run builds them
//     (the body's lattice points plus two rows of fixed table particles, general
//     layout, Rayleigh damping of the scene): elastic_solver (the damped elastic
//     step) against failure_solver with the scene's gravity, walls and table
//     motion, stepping on from rest (the quiet stage: the body settles under
//     gravity). The scene file: $MPSQUAKE_CENTRIFUGE_SCENE or the source tree's.
//
// Counters are per second of WALL time measured around the timed steps (the
// work runs on a tbb_executor of <threads> workers; Google Benchmark's CPU column
// is the main thread only):
//   particle_steps_per_second   particles x steps / time
//   ns_per_particle_step        1e9 / particle_steps_per_second
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <tuple>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <mpsquake/executor.hpp>
#include <mpsquake/failure_solver.hpp>
#include <mpsquake/model.hpp>
#include <mpsquake/sim/run.hpp>
#include <mpsquake/sim/scene.hpp>
#include <mpsquake/solver.hpp>
#include <mpsquake/timestep.hpp>

#ifndef MPSQUAKE_SOURCE_DIR
#define MPSQUAKE_SOURCE_DIR "."
#endif

using namespace mpsquake;

namespace {

constexpr std::size_t grain = 1024;          // particles per task, the solvers' default
constexpr std::size_t failing_batch = 16;    // timed steps per batch of the failing body
constexpr double failing_strain = 0.02;      // u in +-2 % of D per component
constexpr double failing_cohesion = 0.3e6;   // Pa
constexpr double friction_deg = 30;

executor& exec(unsigned threads) {
  static tbb_executor e1(1), e2(2);
  return threads == 1 ? static_cast<executor&>(e1) : static_cast<executor&>(e2);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct block_size {
  std::size_t nx, ny;
  std::size_t n() const { return nx * ny; }
};
const block_size block_sizes[] = {{100, 50}, {200, 100}, {400, 200}, {800, 400}};

material soil(double cohesion) {
  material m = material::from_engineering("soil", 16, 60, 0.30);
  m.cohesion = cohesion;
  m.friction_deg = friction_deg;
  return m;
}

model<double> block(block_size b, double cohesion, bool lattice_layout,
                    particle_order order = particle_order::rows) {
  lattice_spec s;
  s.order = order;
  s.D = 1;
  s.re_over_D = 2.1;
  s.domain = polygon::rectangle(0, 0, double(b.nx), double(b.ny));
  s.materials = {soil(cohesion)};
  s.lattice_layout = lattice_layout;
  return build_lattice<double>(s);
}

// The elastic benchmarks' state (as bench_kernels): every bond stretched a
// little, u, theta ~ 1e-5, v ~ 1e-2 m/s.
void perturb_small(model<double>& m) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i) {
    m.set_displacement(i, 1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng));
    m.vx[i] = 1e-2 * u(rng);
    m.vy[i] = 1e-2 * u(rng);
    m.om[i] = 5e-3 * u(rng);
  }
}

// The failing body's saved state: strains of a few percent, at rest.
void perturb_large(model<double>& m) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < m.n; ++i)
    m.set_displacement(i, failing_strain * m.D * u(rng), failing_strain * m.D * u(rng),
                       failing_strain * u(rng));
}

// One model per (kind, N), built on first use and copied by each benchmark.
enum class body_kind { small_general, small_lattice, failing };
const model<double>& cached_body(body_kind k, block_size b, particle_order o) {
  static std::map<std::tuple<int, std::size_t, int>, std::unique_ptr<model<double>>> cache;
  auto& slot = cache[{int(k), b.n(), int(o)}];
  if (!slot) {
    switch (k) {
      case body_kind::small_general:
        slot = std::make_unique<model<double>>(block(b, 1e12, false, o));
        perturb_small(*slot);
        break;
      case body_kind::small_lattice:
        slot = std::make_unique<model<double>>(block(b, 1e12, true, o));
        perturb_small(*slot);
        break;
      case body_kind::failing:
        slot = std::make_unique<model<double>>(block(b, failing_cohesion, true, o));
        perturb_large(*slot);
        break;
    }
  }
  return *slot;
}

// The stable step of the block at rest (the same for every N: the interior
// lattice sets it); dt = 0.5 x the limit.
const dt_estimate& block_limit() {
  static const dt_estimate e = [] {
    model<double> m = block(block_sizes[0], 1e12, false);
    return estimate_stable_dt(m);
  }();
  return e;
}
double block_dt() { return 0.5 * block_limit().dt_limit; }

void rate_counters(benchmark::State& st, double particles, double steps, double sec) {
  const double r = particles * steps / sec;
  st.counters["particle_steps_per_second"] = r;
  st.counters["ns_per_particle_step"] = 1e9 / r;
  st.counters["particles"] = particles;
}

void share_counters(benchmark::State& st, const failure_timings& a, const failure_timings& b) {
  const double tot = b.total() - a.total();
  if (!(tot > 0)) return;
  st.counters["share_candidates"] = (b.candidates - a.candidates) / tot;
  st.counters["share_pressure"] = (b.pressure - a.pressure) / tot;
  st.counters["share_force"] = (b.force - a.force) / tot;
  st.counters["share_contacts"] = (b.contacts - a.contacts) / tot;
  st.counters["share_walls"] = (b.walls - a.walls) / tot;
  st.counters["share_integrate"] = (b.integrate - a.integrate) / tot;
  st.counters["share_counts"] = (b.counts - a.counts) / tot;
  st.counters["contact_share"] =
      ((b.candidates - a.candidates) + (b.contacts - a.contacts)) / tot;
}

// ------------------------------------------------------------ step scaling

const char* order_name(particle_order o) { return o == particle_order::rows ? "rows" : "Morton"; }

void BM_Elastic(benchmark::State& st, block_size b, bool lattice, unsigned threads, particle_order o) {
  model<double> m = cached_body(lattice ? body_kind::small_lattice : body_kind::small_general, b, o);
  elastic_solver<double> sol(m, block_dt(), block_limit(), exec(threads), {best_isa(), grain});
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  rate_counters(st, double(m.particles()), double(st.iterations()), sec);
  st.counters["bonds"] = double(m.bond_count());
  st.SetLabel(std::string(isa_name(best_isa())) + (lattice ? ", lattice layout" : ", general layout") +
              ", " + order_name(o) + " order");
}

// failure on, nothing failing: the state stays the small elastic one
void BM_FailureQuiet(benchmark::State& st, block_size b, bool shares, unsigned threads,
                     particle_order o) {
  model<double> m = cached_body(body_kind::small_lattice, b, o);
  failure_solver_options fo;
  fo.grain = grain;
  failure_solver<double> sol(m, block_dt(), block_limit(), exec(threads), fo);
  sol.step(2);
  const failure_timings t_start = sol.timings();
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t slipping = 0;
  for (auto _ : st) {
    sol.step();
    slipping += sol.stats().slipping;
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  const double steps = double(st.iterations());
  rate_counters(st, double(m.particles()), steps, sec);
  st.counters["bonds"] = double(m.bond_count());
  st.counters["slipping_per_step"] = double(slipping) / steps;
  st.counters["broken_total"] = double(sol.stats().broken);
  st.counters["contacts"] = double(sol.stats().contacts);
  st.counters["candidate_builds"] = double(sol.stats().candidate_builds);
  if (shares) share_counters(st, t_start, sol.timings());
  st.SetLabel(std::string(isa_name(best_isa())) + ", cohesion 1e12 Pa, no gravity, " + order_name(o) +
              " order");
}

// actively failing: batches of `failing_batch` timed steps from the saved state
void BM_Failing(benchmark::State& st, block_size b, bool shares, unsigned threads, particle_order o,
                bool fused) {
  const model<double>& saved = cached_body(body_kind::failing, b, o);
  failure_solver_options fo;
  fo.grain = grain;
  fo.fused = fused;
  double sec = 0;
  std::size_t steps = 0;
  double slipping = 0, broken = 0, contacts = 0, formed = 0, builds = 0, broken_warm = 0;
  failure_timings acc;  // the timed steps' node times, summed over batches
  auto add = [](failure_timings& s, const failure_timings& a, const failure_timings& b_) {
    s.candidates += b_.candidates - a.candidates;
    s.pressure += b_.pressure - a.pressure;
    s.force += b_.force - a.force;
    s.contacts += b_.contacts - a.contacts;
    s.walls += b_.walls - a.walls;
    s.integrate += b_.integrate - a.integrate;
    s.counts += b_.counts - a.counts;
  };
  std::unique_ptr<model<double>> m;
  std::unique_ptr<failure_solver<double>> sol;
  for (auto _ : st) {
    st.PauseTiming();
    sol.reset();
    m = std::make_unique<model<double>>(saved);
    sol = std::make_unique<failure_solver<double>>(*m, block_dt(), block_limit(), exec(threads), fo);
    sol->step();  // untimed: the first candidate build and the first breaks
    const failure_stats s0 = sol->stats();
    const failure_timings t_a = sol->timings();
    broken_warm += double(s0.broken);
    st.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < failing_batch; ++k) {
      sol->step();
      // (reading the counts is part of the solver's step already)
      slipping += double(sol->stats().slipping);
      contacts += double(sol->stats().contacts);
    }
    benchmark::ClobberMemory();
    sec += seconds_since(t0);
    st.PauseTiming();
    const failure_stats& s1 = sol->stats();
    broken += double(s1.broken - s0.broken);
    formed += double(s1.contacts_formed - s0.contacts_formed);
    builds += double(s1.candidate_builds - s0.candidate_builds);
    add(acc, t_a, sol->timings());
    steps += failing_batch;
    st.ResumeTiming();
  }
  const double particles = double(saved.particles());
  const double bonds = double(saved.bond_count());
  const double ns = double(steps);
  rate_counters(st, particles, ns, sec);
  st.counters["bonds"] = bonds;
  st.counters["slipping_per_step"] = slipping / ns;
  st.counters["broken_per_step"] = broken / ns;
  st.counters["contacts_mean"] = contacts / ns;
  st.counters["contacts_formed_per_step"] = formed / ns;
  st.counters["slipping_fraction"] = slipping / ns / bonds;
  st.counters["broken_in_first_step_fraction"] = broken_warm / double(st.iterations()) / bonds;
  st.counters["contacts_per_particle"] = contacts / ns / particles;
  st.counters["candidate_builds_per_step"] = builds / ns;
  if (shares) share_counters(st, failure_timings{}, acc);
  st.SetLabel(std::string(isa_name(best_isa())) + ", " + std::to_string(failing_batch) +
              " timed steps per batch from a saved state, " + order_name(o) + " order" +
              (fused ? "" : ", pressure, force and contacts in separate passes"));
}

// --------------------------------------------------------- centrifuge scene

std::string centrifuge_path() {
  if (const char* e = std::getenv("MPSQUAKE_CENTRIFUGE_SCENE")) return e;
  return std::string(MPSQUAKE_SOURCE_DIR) + "/cases/centrifuge-collapse.toml";
}

// The centrifuge case's scene and particles (build_scene_body: the lattice
// sites and the rigid table, as `mpsquake run` makes them).
struct centrifuge_scene {
  scene sc;
  model<double> m;
  std::size_t table = 0;
  double xmin = 0, xmax = 0;
};

centrifuge_scene centrifuge_body() {
  // the case's particles exactly as `mpsquake run` builds them
  centrifuge_scene out{load_scene(centrifuge_path()), {}, 0, 0, 0};
  mpsquake::scene_body<double> b = build_scene_body<double>(out.sc);
  out.m = std::move(b.m);
  out.table = b.table_particles;
  out.xmin = b.xmin;
  out.xmax = b.xmax;
  return out;
}

const centrifuge_scene& centrifuge() {
  static const centrifuge_scene b = centrifuge_body();
  return b;
}
const dt_estimate& centrifuge_limit() {
  static const dt_estimate e = estimate_stable_dt(centrifuge().m, {}, &exec(2));
  return e;
}

void BM_CentrifugeElastic(benchmark::State& st, unsigned threads) {
  model<double> m = centrifuge().m;
  elastic_solver<double> sol(m, 0.5 * centrifuge_limit().dt_limit, centrifuge_limit(), exec(threads),
                             {best_isa(), grain});
  sol.step(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  rate_counters(st, double(m.particles()), double(st.iterations()), sec);
  st.counters["bonds"] = double(m.bond_count());
  st.SetLabel(std::string(isa_name(best_isa())) + (m.damped() ? ", damped" : ", undamped"));
}

void BM_CentrifugeFailure(benchmark::State& st, unsigned threads) {
  const centrifuge_scene& cb = centrifuge();
  model<double> m = cb.m;
  failure_solver_options fo;
  fo.grain = grain;
  fo.skin_over_D = cb.sc.failure.skin_over_D;
  failure_solver<double> sol(m, 0.5 * centrifuge_limit().dt_limit, centrifuge_limit(), exec(threads), fo);
  if (!cb.sc.failure.enabled) sol.disable_failure();
  double wall_phi = 0;
  for (const material& mt : cb.sc.lattice.materials) wall_phi = std::max(wall_phi, mt.friction_deg);
  if (cb.sc.container.enabled) {
    sol.add_wall(cb.xmin, 0, 1, 0, wall_phi);
    sol.add_wall(cb.xmax, 0, -1, 0, wall_phi);
    sol.set_frame_motion(cb.sc.container.table_x);
  }
  sol.set_gravity(0, -cb.sc.gravity.g);
  sol.step(2);
  const failure_timings t_start = sol.timings();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    sol.step();
    benchmark::ClobberMemory();
  }
  const double sec = seconds_since(t0);
  rate_counters(st, double(m.particles()), double(st.iterations()), sec);
  st.counters["bonds"] = double(m.bond_count());
  st.counters["slipping_last_step"] = double(sol.stats().slipping);
  st.counters["broken_total"] = double(sol.stats().broken);
  st.counters["contacts"] = double(sol.stats().contacts);
  st.counters["wall_contacts"] = double(sol.stats().wall_contacts);
  share_counters(st, t_start, sol.timings());
  st.SetLabel(std::string(isa_name(best_isa())) + ", gravity, walls, table motion from rest" +
              (m.damped() ? ", damped" : ""));
}

// ------------------------------------------------------------ registration

benchmark::internal::Benchmark* common(benchmark::internal::Benchmark* b) {
  return b->Unit(benchmark::kMillisecond)
      ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
      ->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

void register_all(bool centrifuge_scene) {
  for (const block_size& b : block_sizes)
    for (unsigned t : {1u, 2u}) {
      std::string tail = "/";  // (appended piecewise: "/" + std::string trips g++ 12's -Wrestrict)
      tail += std::to_string(b.n());
      tail += "/";
      tail += std::to_string(t);
      const auto rows = particle_order::rows, morton = particle_order::morton;
      common(benchmark::RegisterBenchmark(("BM_StepScaling/elastic" + tail).c_str(), BM_Elastic, b, false, t, rows));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/elastic_lattice" + tail).c_str(), BM_Elastic, b, true, t, rows));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/failure" + tail).c_str(), BM_FailureQuiet, b, false, t, rows));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/failing" + tail).c_str(), BM_Failing, b, false, t, rows, true));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/failing_twopass" + tail).c_str(), BM_Failing, b, false, t, rows, false));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/elastic_morton" + tail).c_str(), BM_Elastic, b, false, t, morton));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/elastic_lattice_morton" + tail).c_str(), BM_Elastic, b, true, t, morton));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/failure_morton" + tail).c_str(), BM_FailureQuiet, b, false, t, morton));
      common(benchmark::RegisterBenchmark(("BM_StepScaling/failing_morton" + tail).c_str(), BM_Failing, b, false, t, morton, true));
      common(benchmark::RegisterBenchmark(("BM_ContactShare/failure" + tail).c_str(), BM_FailureQuiet, b, true, t, rows));
      common(benchmark::RegisterBenchmark(("BM_ContactShare/failing" + tail).c_str(), BM_Failing, b, true, t, rows, true));
      common(benchmark::RegisterBenchmark(("BM_ContactShare/failing_twopass" + tail).c_str(), BM_Failing, b, true, t, rows, false));
    }
  if (!centrifuge_scene) return;
  for (unsigned t : {1u, 2u}) {
    common(benchmark::RegisterBenchmark(("BM_Centrifuge/elastic/" + std::to_string(t)).c_str(), BM_CentrifugeElastic, t));
    common(benchmark::RegisterBenchmark(("BM_Centrifuge/failure/" + std::to_string(t)).c_str(), BM_CentrifugeFailure, t));
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("block: D = 1 m, re = 2.1 D, soil 16 kN/m3, G = 60 MPa, nu = 0.30; dt = %.4e s (0.5 x limit)\n",
              block_dt());
  std::printf("failing body: u in +-%.0f %% of D, cohesion %.3g Pa, phi %.0f deg, %zu timed steps per batch\n",
              100 * failing_strain, failing_cohesion, friction_deg, failing_batch);
  benchmark::AddCustomContext("best_isa", std::string(isa_name(best_isa())));
  benchmark::AddCustomContext("block", "D = 1 m, re = 2.1 D, general layout (lattice_layout = false)");
  benchmark::AddCustomContext("failing_state", "u +-" + std::to_string(failing_strain) + " D, cohesion " +
                                                   std::to_string(failing_cohesion) + " Pa, phi 30 deg, " +
                                                   std::to_string(failing_batch) + " timed steps per batch");
  benchmark::AddCustomContext("centrifuge_scene", centrifuge_path());
  bool have_scene = true;
  try {
    const centrifuge_scene& cb = centrifuge();
    std::string mats;
    for (const material& mt : cb.sc.lattice.materials)
      mats += mt.name + ": cohesion " + std::to_string(mt.cohesion) + " Pa, phi " +
              std::to_string(mt.friction_deg) + " deg, h " + std::to_string(mt.damping) + "; ";
    std::printf("centrifuge scene %s: D = %g m, %zu particles (%zu table), %zu bonds; %s\n",
                centrifuge_path().c_str(), cb.m.D, cb.m.particles(), cb.table, cb.m.bond_count(),
                mats.c_str());
    benchmark::AddCustomContext("centrifuge_particles", std::to_string(cb.m.particles()));
    benchmark::AddCustomContext("centrifuge_materials", mats);
  } catch (const std::exception& e) {
    std::printf("centrifuge scene not read (%s): BM_Centrifuge not registered\n", e.what());
    have_scene = false;
  }
  std::fflush(stdout);
  register_all(have_scene);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
