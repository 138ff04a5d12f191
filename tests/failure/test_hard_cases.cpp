// tests/failure/test_hard_cases.cpp: hard cases stay stable and bounded
// (issue 4), each at a reduced size: Poisson 0.49; a stiffness contrast of
// 100 between layers; a collapse with thousands of new contacts; particles
// flying free of the body (energy bounded by the energy put in); and a run
// that does go unstable stops with a clear error naming the step and the
// particles, and leaves its output readable.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>

#include "mpsquake/diagnostics.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/failure_solver.hpp"
#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"
#include "mpsquake/timestep.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

namespace {

fs::path case_file(const char* name) { return fs::path(MPSQUAKE_SOURCE_DIR) / "cases" / name; }

// bounded: finite, speeds and displacements within physical bounds
void check_bounded(const run_result& r, double max_disp, double max_speed) {
  REQUIRE(r.unstable.empty());
  CHECK(r.stats.completed);
  double d = 0, v = 0;
  for (double x : r.receivers.disp) {
    REQUIRE(std::isfinite(x));
    d = std::max(d, std::abs(x));
  }
  for (double x : r.receivers.vel) {
    REQUIRE(std::isfinite(x));
    v = std::max(v, std::abs(x));
  }
  std::printf("  max receiver |u| %.3g m (bound %.3g), |v| %.3g m/s (bound %.3g); %lld broken, "
              "%lld contacts formed\n",
              d, max_disp, v, max_speed, (long long)r.broken, (long long)r.contacts_formed);
  CHECK(d < max_disp);
  CHECK(v < max_speed);
}

run_result run_case(std::vector<std::string> sets, run_options o = {}) {
  const scene sc = load_scene(case_file("centrifuge-collapse.toml"), sets);
  o.threads = 2;
  return run_scene(sc, o);
}

// a square-lattice block of soil (D = 0.5 m, re = 2.1 D, the general layout
// of the failure solver) with the given micro strength
lattice_spec soil_block(double w, double h, double cohesion, double phi_deg) {
  material mt = material::from_engineering("soil", 16, 60, 0.30);
  mt.cohesion = cohesion;
  mt.friction_deg = phi_deg;
  lattice_spec s;
  s.D = 0.5;
  s.re_over_D = 2.1;
  s.domain = polygon::rectangle(0, 0, w, h);
  s.materials = {mt};
  s.lattice_layout = false;
  return s;
}

// an outward velocity field of `speed` at the block's edge about (cx, cy),
// plus a jitter of amplitude `jitter` that depends on the particle identity
void explode(model<double>& m, double cx, double cy, double r, double speed, double jitter) {
  for (std::size_t i = 0; i < m.n; ++i) {
    m.vx[i] = speed * (m.x0[i] - cx) / r + jitter * std::sin(double(m.id[i]));
    m.vy[i] = speed * (m.y0[i] - cy) / r + jitter * std::cos(double(m.id[i]));
  }
}

}  // namespace

TEST_CASE("hard case: Poisson 0.49, collapsing", "[hard]") {
  std::printf("Poisson 0.49, D = 2 m, 3 stages, c = 50 kPa:\n");
  const run_result r = run_case({"lattice.D=2", "materials.soil.poisson=0.49",
                                 "materials.soil.cohesion_kPa=50", "run.duration_s=21",
                                 "output.snapshot_dt_s=0"});
  check_bounded(r, 80, 50);
  CHECK(r.broken > 0);
}

TEST_CASE("hard case: a stiffness contrast of 100 between layers", "[hard]") {
  // the foundation layer (y < 5 m) 100 times stiffer than the slope body
  scene sc = load_scene(case_file("centrifuge-collapse.toml"),
                        std::vector<std::string>{"lattice.D=2", "run.duration_s=7",
                                                 "output.snapshot_dt_s=0",
                                                 "materials.soil.cohesion_kPa=100"});
  material stiff = sc.lattice.materials[0];
  stiff.name = "stiff";
  stiff.mu *= 100;
  stiff.lambda *= 100;
  stiff.cohesion *= 100;
  sc.lattice.materials.push_back(stiff);
  sc.lattice.regions.push_back({polygon::rectangle(-10, -10, 90, 5), 1});
  run_options o;
  o.threads = 2;
  std::printf("stiffness contrast 100 (foundation 6000 MPa under 60 MPa), D = 2 m, 1 stage:\n");
  const run_result r = run_scene(sc, o);
  std::printf("  dt %.3g s (limit %.3g s)\n", r.dt, r.limit.dt_limit);
  check_bounded(r, 80, 50);
}

TEST_CASE("hard case: a collapse with thousands of new contacts", "[hard]") {
  std::printf("weak slope (c = 20 kPa), D = 1 m, 2 stages:\n");
  const run_result r = run_case({"lattice.D=1", "materials.soil.cohesion_kPa=20",
                                 "run.duration_s=14", "output.snapshot_dt_s=0"});
  check_bounded(r, 80, 50);
  CHECK(r.collapse.collapse_stage > 0);
  CHECK(r.contacts_formed > 5000);
  CHECK(r.contacts > 500);
}

TEST_CASE("hard case: particles flying free keep their energy bounded", "[hard]") {
  // a block torn apart by an outward velocity field (no cohesion): its pieces
  // fly far apart; the cell grid follows them (no domain box)
  model<double> m = build_lattice<double>(soil_block(10, 10, 0, 30));
  explode(m, 5, 5, 5, 20, 1);
  tbb_executor ex(2);
  const dt_estimate lim = estimate_stable_dt(m);
  failure_solver<double> sol(m, 0.5 * lim.dt_limit, lim, ex);
  const double e0 = sol.kinetic_energy();
  double emax = e0, spread = 0;
  const std::size_t steps = std::size_t(2.0 / sol.dt());
  for (std::size_t k = 0; k < steps; k += 500) {
    sol.step(500);
    emax = std::max(emax, sol.kinetic_energy());
  }
  const auto st = m.state();
  for (std::size_t i = 0; i < m.n; ++i)
    spread = std::max(spread, std::hypot(m.x0[i] + st.ux[i] - 5, m.y0[i] + st.uy[i] - 5));
  std::printf("flying free: %zu particles, %lld bonds broken, %lld contacts formed, %lld Verlet "
              "builds; farthest particle %.1f m from the start; kinetic energy max %.6f of the "
              "initial\n",
              m.n, (long long)sol.stats().broken, (long long)sol.stats().contacts_formed,
              (long long)sol.stats().candidate_builds, spread, emax / e0);
  CHECK(spread > 30);                    // they flew far
  CHECK(sol.stats().broken > 1000);      // the block came apart
  CHECK(emax <= e0 * (1 + 1e-3));        // no energy out of nothing
  CHECK(sol.kinetic_energy() > 0.1 * e0);
}

TEST_CASE("hard case: pieces thrown into a box of walls collide and keep their energy bounded",
          "[hard]") {
  // the same explosion inside four frictional walls 6 m from the block: the
  // pieces hit the walls and each other (contacts form, slide and drop)
  model<double> m = build_lattice<double>(soil_block(10, 10, 0, 30));
  explode(m, 5, 5, 5, 20, 3);
  tbb_executor ex(2);
  const dt_estimate lim = estimate_stable_dt(m);
  failure_solver<double> sol(m, 0.5 * lim.dt_limit, lim, ex);
  sol.add_wall(-6, 0, 1, 0, 30);
  sol.add_wall(16, 0, -1, 0, 30);
  sol.add_wall(0, -6, 0, 1, 30);
  sol.add_wall(0, 16, 0, -1, 30);
  const double e0 = sol.kinetic_energy();
  double emax = e0;
  std::int64_t wall_max = 0, contacts_max = 0;
  const std::size_t steps = std::size_t(3.0 / sol.dt());
  for (std::size_t k = 0; k < steps; k += 20) {
    sol.step(20);
    emax = std::max(emax, sol.kinetic_energy());
    wall_max = std::max(wall_max, sol.stats().wall_contacts);
    contacts_max = std::max(contacts_max, sol.stats().contacts);
  }
  const double e1 = sol.kinetic_energy();
  std::printf("box of walls: %lld contacts formed (at most %lld at once), at most %lld particles on "
              "the walls; kinetic energy max %.6f, end %.4f of the initial\n",
              (long long)sol.stats().contacts_formed, (long long)contacts_max, (long long)wall_max,
              emax / e0, e1 / e0);
  CHECK(wall_max >= 10);  // sampled every 20 steps: the walls were hit
  CHECK(sol.stats().contacts_formed > 100);
  CHECK(emax <= e0 * (1 + 1e-3));
  CHECK(e1 < e0);  // friction and breakage take energy out
}

TEST_CASE("hard case: a run that goes unstable stops with a clear error and readable output",
          "[hard][unstable]") {
  const fs::path dir = fs::temp_directory_path() / "mpsquake_unstable_test";
  fs::remove_all(dir);
  run_options o;
  o.out = dir;
  o.unchecked_dt_scale = 10;  // 5 x the estimated stable step (dt_factor 0.5), past the check
  std::string msg;
  try {
    const run_result r = run_case({"lattice.D=2", "run.duration_s=7", "output.snapshot_dt_s=0.5"}, o);
    std::printf("no instability: %zu steps, dt %.3g s (limit %.3g s), completed %d\n", r.stats.steps,
                r.dt, r.limit.dt_limit, int(r.stats.completed));
  } catch (const instability_error& e) {
    msg = e.what();
  }
  std::printf("unstable run: %s\n", msg.c_str());
  REQUIRE(!msg.empty());
  CHECK(msg.find("unstable at step") != std::string::npos);
  CHECK(msg.find("particles") != std::string::npos);
  CHECK(msg.find(" at (") != std::string::npos);  // named with their positions
  // the output is there and readable, under the .part names of a run that
  // did not finish: h5py reads it (completed = 0)
  CHECK(!fs::exists(dir / "result.h5"));
  REQUIRE(fs::exists(dir / "result.h5.part"));
  REQUIRE(fs::exists(dir / "receivers.csv.part"));
  if (fs::exists("/usr/bin/python3")) {
    const std::string cmd =
        "/usr/bin/python3 -c \"import h5py,sys; f = h5py.File(sys.argv[1], 'r'); "
        "assert int(f.attrs['completed']) == 0, 'completed'; "

        "assert int(f['snapshots'].attrs['count']) >= 1, 'snapshots'\" '" +
        (dir / "result.h5.part").string() + "'";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("re-sorting the particles (row or Morton order) changes no bit of the result", "[resort]") {
  // the torn-apart block of the test above, 0.5 s: once never re-sorted,
  // once re-sorted every 200 steps; the states compared particle by particle
  for (particle_order order : {particle_order::rows, particle_order::morton}) {
    INFO((order == particle_order::rows ? "row order" : "Morton order"));
    lattice_spec s = soil_block(8, 8, 0, 30);
    s.order = order;
    auto make = [&] {
      model<double> m = build_lattice<double>(s);
      explode(m, 4, 4, 4, 20, 1);
      return m;
    };
    model<double> a = make(), b = make();
    tbb_executor ex(2);
    const dt_estimate lim = estimate_stable_dt(a);
    failure_solver_options never;
    never.resort_over_D = 0;
    failure_solver<double> sa(a, 0.5 * lim.dt_limit, lim, ex, never);
    failure_solver<double> sb(b, 0.5 * lim.dt_limit, lim, ex);
    sa.set_gravity(0, -9.81);
    sb.set_gravity(0, -9.81);
    sa.add_wall(0, -2, 0, 1, 30);
    sb.add_wall(0, -2, 0, 1, 30);
    const std::size_t steps = std::size_t(0.5 / sa.dt());
    for (std::size_t k = 0; k < steps; k += 200) {
      sa.step(200);
      sb.step(200);
      sb.resort_now();
    }
    CHECK(sb.stats().resorts >= std::int64_t(steps / 200));
    CHECK(sa.stats().broken == sb.stats().broken);
    CHECK(sa.stats().contacts == sb.stats().contacts);
    CHECK(sa.stats().broken > 100);
    const auto ta = a.state(), tb = b.state();
    std::size_t differ = 0;
    for (std::size_t q = 0; q < a.n; ++q) {
      const std::size_t i = std::size_t(a.index_of_id[std::size_t(a.id[q])]);
      const std::size_t j = std::size_t(b.index_of_id[std::size_t(a.id[q])]);
      if (ta.ux[i] != tb.ux[j] || ta.uy[i] != tb.uy[j] || ta.th[i] != tb.th[j] || a.vx[i] != b.vx[j])
        ++differ;
    }
    std::printf("re-sort (%s): %lld re-sorts, %lld bonds broken, %lld contacts; %zu of %zu particles differ\n",
                order == particle_order::rows ? "rows" : "Morton", (long long)sb.stats().resorts,
                (long long)sb.stats().broken, (long long)sb.stats().contacts, differ, a.n);
    CHECK(differ == 0);
    CHECK(b.order == order);
  }
}

TEST_CASE("the failure step is bitwise the same for 1, 2 and 4 threads and the serial executor, "
          "and for the fused and separate pressure and force passes",
          "[determinism]") {
  // a weak block falling onto a frictional plane and breaking: bonds break
  // and slip, contacts form, the plane wall acts, the particles are re-sorted
  const lattice_spec s = soil_block(12, 6, 2e3, 25);
  struct variant {
    std::size_t grain = 64;  // grain 64: several blocks per thread
    bool fused = true;
    std::size_t fused_block = 256;
  };
  auto run = [&](executor& ex, std::vector<double>& out, variant va = {}) {
    model<double> m = build_lattice<double>(s);
    for (std::size_t i = 0; i < m.n; ++i) m.vy[i] = -8 + 0.5 * std::sin(double(i));
    const dt_estimate lim = estimate_stable_dt(m);
    failure_solver_options o;
    o.grain = va.grain;
    o.resort_over_D = 1.0;
    o.fused = va.fused;
    o.fused_block = va.fused_block;
    failure_solver<double> sol(m, 0.5 * lim.dt_limit, lim, ex, o);
    sol.set_gravity(0, -9.81);
    sol.add_wall(0, -1, 0, 1, 25);
    std::int64_t on_wall = 0;
    for (std::size_t k = 0, n = std::size_t(0.6 / sol.dt()); k < n; k += 100) {
      sol.step(100);
      on_wall = std::max(on_wall, sol.stats().wall_contacts);
    }
    const auto st = m.state();
    out.clear();
    for (std::size_t pid = 0; pid < m.index_of_id.size(); ++pid) {
      const std::size_t i = std::size_t(m.index_of_id[pid]);
      out.insert(out.end(), {st.ux[i], st.uy[i], st.th[i], m.vx[i], m.vy[i], m.om[i]});
    }
    failure_stats fs = sol.stats();
    fs.wall_contacts = on_wall;  // the most at once
    return fs;
  };
  serial_executor se;
  std::vector<double> ref;
  const failure_stats fs = run(se, ref);
  std::printf("determinism: %lld broken, %lld contacts formed, %lld resorts, at most %lld on the wall\n",
              (long long)fs.broken, (long long)fs.contacts_formed, (long long)fs.resorts,
              (long long)fs.wall_contacts);
  CHECK(fs.broken > 100);
  CHECK(fs.contacts_formed > 10);
  CHECK(fs.wall_contacts > 5);
  for (unsigned t : {1u, 2u, 4u}) {
    tbb_executor ex(t);
    std::vector<double> got;
    run(ex, got);
    INFO(t << " threads");
    REQUIRE(got.size() == ref.size());
    CHECK(std::memcmp(got.data(), ref.data(), got.size() * sizeof(double)) == 0);
  }
  // the pressure and force passes separate; fused in one range (all forces
  // lagging the pressures by the reach, in blocks of 16 or 256) and in
  // ranges of 128 (the ends' strips after the pressures); on 2 threads
  for (auto [fused, grain, fblock] : {std::tuple{false, 64, 256}, {true, 1 << 20, 16},
                                      {true, 1 << 20, 256}, {true, 128, 32}}) {
    variant va;
    va.fused = fused;
    va.grain = std::size_t(grain);
    va.fused_block = std::size_t(fblock);
    INFO("fused " << fused << ", grain " << grain << ", fused_block " << fblock);
    for (int ex_kind = 0; ex_kind < 2; ++ex_kind) {
      serial_executor se1;
      tbb_executor t2(2);
      executor& ex = ex_kind ? static_cast<executor&>(t2) : static_cast<executor&>(se1);
      std::vector<double> got;
      run(ex, got, va);
      INFO((ex_kind ? "2 threads" : "serial"));
      REQUIRE(got.size() == ref.size());
      CHECK(std::memcmp(got.data(), ref.data(), got.size() * sizeof(double)) == 0);
    }
  }
}

TEST_CASE("the virial stress of a failure body: the elastic one while intact; finite and from "
          "contacts only once the bonds are broken", "[stress]") {
  tbb_executor ex(2);
  std::vector<double> a, b, c, ea, eb, ec;
  auto stress = [&](failure_solver<double>& sol, model<double>& m) {
    failure_pressure_pass<double>(best_isa(), m.neighbours(), sol.bonds(), m.material_data(),
                                  m.state(), m.coeffs(), m.p.data(), 0, m.stride);
    a.assign(m.n, 0);
    b.assign(m.n, 0);
    c.assign(m.n, 0);
    sol.virial_stress(a.data(), b.data(), c.data());
  };
  {  // intact (unbreakable) and deformed: the same as the elastic virial stress
    model<double> m = build_lattice<double>(soil_block(10, 10, 1e12, 30));
    explode(m, 5, 5, 5, 0.05, 0.02);
    const dt_estimate lim = estimate_stable_dt(m);
    failure_solver<double> sol(m, 0.5 * lim.dt_limit, lim, ex);
    sol.step(200);
    stress(sol, m);
    ea.assign(m.n, 0);
    eb.assign(m.n, 0);
    ec.assign(m.n, 0);
    virial_stress(m, ea.data(), eb.data(), ec.data());
    double smax = 0, dmax = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      smax = std::max({smax, std::abs(ea[i]), std::abs(eb[i]), std::abs(ec[i])});
      dmax = std::max({dmax, std::abs(a[i] - ea[i]), std::abs(b[i] - eb[i]), std::abs(c[i] - ec[i])});
    }
    std::printf("virial stress, intact failure body vs elastic: max |s| %.4g Pa, max difference %.3g Pa\n",
                smax, dmax);
    CHECK(smax > 1e3);
    CHECK(dmax <= 1e-9 * smax);
  }
  {  // no cohesion, thrown into walls: bonds break, contacts form
    model<double> m = build_lattice<double>(soil_block(10, 10, 0, 30));
    explode(m, 5, 5, 5, 20, 3);
    const dt_estimate lim = estimate_stable_dt(m);
    failure_solver<double> sol(m, 0.5 * lim.dt_limit, lim, ex);
    sol.add_wall(-1, 0, 1, 0, 30);
    sol.add_wall(11, 0, -1, 0, 30);
    sol.add_wall(0, -1, 0, 1, 30);
    sol.add_wall(0, 11, 0, -1, 30);
    std::int64_t contacts = 0;
    for (int k = 0; k < 40 && contacts < 50; ++k) {
      sol.step(20);
      contacts = sol.stats().contacts;
    }
    REQUIRE(contacts >= 50);
    stress(sol, m);
    const auto cv = sol.contacts();
    const auto bs = sol.bonds();
    std::size_t loaded = 0, alone = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      REQUIRE(std::isfinite(a[i]));
      REQUIRE(std::isfinite(b[i]));
      REQUIRE(std::isfinite(c[i]));
      bool bonded = false;
      for (int k = 0; k < m.slots; ++k) bonded = bonded || bs.w[sol.bond_neighbours().at(k, i)] > 0;
      if (!bonded && cv.count[i] == 0) {  // neither bonds nor contacts: no stress
        ++alone;
        CHECK(a[i] == 0);
        CHECK(b[i] == 0);
        CHECK(c[i] == 0);
      }
      if (!bonded && cv.count[i] > 0 && (a[i] != 0 || b[i] != 0)) ++loaded;
    }
    std::printf("  broken body: %lld contacts; %zu particles stressed by contacts only, %zu free\n",
                (long long)contacts, loaded, alone);
    CHECK(loaded > 0);
  }
}
