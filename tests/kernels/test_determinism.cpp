// Determinism: the state hash (identity order) after 300 steps of the elastic
// solver on a ~5k-particle two-material body with a random initial state is
// the same for the serial executor, for oneTBB with 1, 2 and 4 threads, for
// different grain sizes, for an executor that runs the chunks in reverse
// order, for repeated runs, after model::reorder with a random permutation, and for every available
// instruction set (every SIMD kernel equals its scalar twin bit for bit).
// Float and double.
#include <catch2/catch.hpp>

#include <mutex>
#include <numeric>
#include <set>
#include <tbb/global_control.h>
#include <thread>

#include "kt_common.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

using namespace kt;

namespace {

constexpr std::size_t n_steps = 300;

/// Runs the chunks serially, last chunk first (a host with another schedule).
class reverse_executor final : public executor {
 public:
  unsigned concurrency() const noexcept override { return 1; }
  void parallel_for(std::size_t n, std::size_t grain, range_fn body) override {
    std::vector<std::pair<std::size_t, std::size_t>> c;
    for (std::size_t b = 0; b < n; b += grain) c.push_back({b, std::min(n, b + grain)});
    for (auto it = c.rbegin(); it != c.rend(); ++it) body(it->first, it->second);
  }
};

lattice_spec big_spec() {
  lattice_spec s;
  s.D = 1;
  s.re_over_D = 2.1;
  s.domain.vertices = {{0, 0}, {80, 0}, {80, 70}, {50, 70}, {40, 40}, {30, 70}, {0, 70}};
  s.materials = {soft(), stiff()};
  s.regions = {{polygon::rectangle(-1, -1, 81, 25), 1}};
  return s;
}

template <class Real>
std::uint64_t run(const model<Real>& base, const dt_estimate& est, double dt, executor& ex,
                  solver_options opt, const std::vector<std::int32_t>* perm = nullptr) {
  model<Real> m = base;
  if (perm) m.reorder(*perm);
  elastic_solver<Real> sol(m, dt, est, ex, opt);
  sol.step(n_steps);
  REQUIRE(sol.steps() == n_steps);
  return state_hash(m);
}

template <class Real>
std::uint64_t determinism(surface_correction sc = surface_correction::none) {
  lattice_spec spec = big_spec();
  spec.surface = sc;
  model<Real> base = build_lattice<Real>(spec);
  REQUIRE(base.bond_factor.empty() == (sc == surface_correction::none));
  REQUIRE(base.n > 4500);
  REQUIRE(base.n < 6000);
  std::mt19937_64 rng(424242);
  state_opts o;
  o.du = 1e-3;
  o.dth = 1e-3;
  o.v = 1e-2;
  o.om = 0.1;
  randomize(base, rng, o);
  const std::uint64_t h0 = state_hash(base);
  // one estimate for all runs: the step must be the same double everywhere
  const dt_estimate est = estimate_stable_dt(base);
  const double dt = 0.9 * est.dt_limit;

  serial_executor serial;
  solver_options opt;
  opt.kernels = best_isa();
  opt.grain = 1024;
  const std::uint64_t ref = run(base, est, dt, serial, opt);
  std::printf("%s, surface_correction %s: %zu particles, %zu steps, isa %s: reference hash %016llx\n",
              sizeof(Real) == 8 ? "double" : "float", to_string(sc), base.n, n_steps,
              std::string(isa_name(opt.kernels)).c_str(), (unsigned long long)ref);
  CHECK(ref != h0);  // the state has evolved

  // one step more changes the hash: it sees the state
  {
    model<Real> m = base;
    elastic_solver<Real> sol(m, dt, est, serial, opt);
    sol.step(n_steps + 1);
    CHECK(state_hash(m) != ref);
  }

  auto expect = [&](const char* what, std::uint64_t h) {
    INFO(what << ": " << std::hex << h << " vs reference " << ref);
    CHECK(h == ref);
  };
  expect("serial, repeated", run(base, est, dt, serial, opt));
  for (std::size_t g : {16u, 64u, 256u, 4096u, 1u << 20}) {
    solver_options og = opt;
    og.grain = g;
    expect(("serial, grain " + std::to_string(g)).c_str(), run(base, est, dt, serial, og));
  }
  {
    reverse_executor rev;
    solver_options og = opt;
    og.grain = 256;
    expect("chunks in reverse order", run(base, est, dt, rev, og));
  }
  for (unsigned t : {1u, 2u, 4u}) {
    tbb_executor tbb(t);
    for (std::size_t g : {64u, 1024u}) {
      solver_options og = opt;
      og.grain = g;
      const std::string w = "tbb " + std::to_string(t) + " threads, grain " + std::to_string(g);
      expect(w.c_str(), run(base, est, dt, tbb, og));
      expect((w + ", repeated").c_str(), run(base, est, dt, tbb, og));
    }
  }
  // a random permutation of the particles: the hash is in identity order
  for (int trial = 0; trial < 2; ++trial) {
    std::vector<std::int32_t> perm(base.n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    tbb_executor tbb(2);
    solver_options og = opt;
    og.grain = 256;
    expect("after a random reorder, tbb 2 threads", run(base, est, dt, tbb, og, &perm));
  }
  // every instruction set
  for (isa k : available_isas()) {
    solver_options og = opt;
    og.kernels = k;
    expect(("isa " + std::string(isa_name(k))).c_str(), run(base, est, dt, serial, og));
  }
  return ref;
}

}  // namespace

TEMPLATE_TEST_CASE("state hash independent of executor, threads, grain, order and isa",
                   "[determinism]", float, double) {
  // oneTBB caps workers at cores - 1 by default: allow 4 threads on a 2-core machine
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 4);
  {
    tbb_executor tbb(4);
    REQUIRE(tbb.concurrency() == 4);
    std::mutex mx;
    std::set<std::thread::id> ids;
    // up to 200 rounds (it stops once all 4 are seen): under ctest -j2 on 2
    // cores a worker can miss 20 rounds of 64 short chunks (seen once in CI)
    for (int rep = 0; rep < 200 && ids.size() < 4; ++rep)
      tbb.parallel_for(64 * 16, 16, [&](std::size_t, std::size_t) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        std::lock_guard<std::mutex> lk(mx);
        ids.insert(std::this_thread::get_id());
      });
    std::printf("tbb_executor(4): chunks ran on %zu distinct threads\n", ids.size());
    CHECK(ids.size() == 4);
  }
  determinism<TestType>();
}

// The same with the surface correction's factors (lattice.surface_correction
// = "moment"): they follow the random re-sorts, and the state differs from the
// uncorrected one (the factors are used).
TEMPLATE_TEST_CASE("state hash with surface factors independent of executor, threads, order and isa",
                   "[determinism][surface]", float, double) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 4);
  const std::uint64_t corrected = determinism<TestType>(surface_correction::moment);
  // the same initial state without the factors ends elsewhere
  CHECK(corrected != determinism<TestType>(surface_correction::none));
}
