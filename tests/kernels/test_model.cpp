// Model generation and storage: lattice counts (rectangle, the wave-slope
// scene), slots and n0, the Morton order, bond mirroring, reorder (physics by
// identity unchanged, bitwise), and bad input (std::invalid_argument naming
// the field).
#include <catch2/catch.hpp>

#include <functional>
#include <numeric>
#include <stdexcept>

#include "kt_common.hpp"
#include "mpsquake/sim/scenes.hpp"

using namespace kt;

namespace {

// n0 and neighbour count of the perfect lattice written out by hand
// (distances 1, sqrt2, 2, sqrt5, sqrt8, 3 in units of D; counts 4, 4, 4, 8, 4, 4).
double n0_by_hand(double q) {
  const struct {
    double d;
    int count;
  } shells[] = {{1, 4}, {std::sqrt(2.0), 4}, {2, 4}, {std::sqrt(5.0), 8}, {std::sqrt(8.0), 4},
                {3, 4}, {std::sqrt(10.0), 8}};
  double s = 0;
  for (auto sh : shells)
    if (sh.d < q) s += sh.count * (q / sh.d - 1);
  return s;
}

void expect_invalid(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    FAIL("no exception; expected std::invalid_argument naming '" << field << "'");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    INFO("message: " << msg);
    CHECK(msg.find(field) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("lattice constants n0 and neighbour counts", "[model]") {
  CHECK(lattice_neighbours(2.1) == 12);
  CHECK(lattice_neighbours(3.1) == 28);
  CHECK(lattice_n0(2.1) == Approx(n0_by_hand(2.1)).epsilon(1e-14));
  CHECK(lattice_n0(3.1) == Approx(n0_by_hand(3.1)).epsilon(1e-14));
  // 4 (2.1 - 1) + 4 (2.1/sqrt2 - 1) + 4 (2.1/2 - 1) = 6.539696962...
  CHECK(lattice_n0(2.1) == Approx(4 * 1.1 + 4 * (2.1 / std::sqrt(2.0) - 1) + 4 * 0.05).epsilon(1e-14));
  CHECK(lattice_n0(2.1) == Approx(6.539696962).epsilon(1e-9));
  // 4 (2.1) + 4 (3.1/sqrt2 - 1) + 4 (0.55) + 8 (3.1/sqrt5 - 1) + 4 (3.1/sqrt8 - 1) + 4 (1/30)
  CHECK(lattice_n0(3.1) == Approx(4 * 2.1 + 4 * (3.1 / std::sqrt(2.0) - 1) + 4 * 0.55 +
                                  8 * (3.1 / std::sqrt(5.0) - 1) + 4 * (3.1 / std::sqrt(8.0) - 1) +
                                  4 * (3.1 / 3 - 1))
                                  .epsilon(1e-14));
  std::printf("  n0(2.1) = %.10f, n0(3.1) = %.10f\n", lattice_n0(2.1), lattice_n0(3.1));
}

TEMPLATE_TEST_CASE("lattice generation: counts, slots, materials, bonds", "[model]", float, double) {
  using Real = TestType;
  SECTION("rectangle") {
    for (double D : {1.0, 2.0, 0.25}) {
      // centres D/2 + i D inside [0, 10 D] x [0, 6 D]: 10 x 6
      model<Real> m = build_lattice<Real>(rectangle_spec(10, 6, 2.1, D));
      CHECK(m.n == 60);
      CHECK(m.stride == 64);
      CHECK(m.stride % max_lanes == 0);
      CHECK(m.D == D);
      CHECK(m.re == Approx(2.1 * D));
      CHECK(m.n0 == lattice_n0(2.1));
      CHECK(m.slots == 12);
      // bonds: horizontal/vertical (d = 1): 9*6 + 10*5, diagonals (sqrt2): 2*9*5,
      // d = 2: 8*6 + 10*4
      CHECK(m.bond_count() == std::size_t(9 * 6 + 10 * 5 + 2 * 9 * 5 + 8 * 6 + 10 * 4));
      // points on the edge count as inside: [0.5, 3.5] x [0.5, 2.5] D holds 4 x 3
      lattice_spec s = rectangle_spec(1, 1, 2.1, D);
      s.domain = polygon::rectangle(0.5 * D, 0.5 * D, 3.5 * D, 2.5 * D);
      CHECK(build_lattice<Real>(s).n == 12);
    }
    model<Real> m = build_lattice<Real>(rectangle_spec(12, 12, 3.1));
    CHECK(m.slots == 28);
    // interior particle: 28 bonds; corner: the quarter plane
    int full = 0;
    for (std::size_t i = 0; i < m.n; ++i) full += real_slots(m, i) == 28;
    CHECK(full == (12 - 6) * (12 - 6));
    for (std::size_t i = 0; i < m.n; ++i) CHECK(real_slots(m, i) == m.nbonds[i]);
  }
  SECTION("padding is inert") {
    model<Real> m = build_lattice<Real>(rectangle_spec(7, 5, 2.1));
    REQUIRE(m.n == 35);
    for (std::size_t i = m.n; i < m.stride; ++i) {
      CHECK(m.inv_m[i] == 0);
      CHECK(m.inv_i[i] == 0);
      for (int k = 0; k < m.slots; ++k) CHECK(std::size_t(m.nbr[m.slot(k, i)]) == i);
    }
  }
  SECTION("wave-slope scene at D = 2") {
    lattice_spec s = wave_slope_spec(2, 2.1);
    model<Real> m = build_lattice<Real>(s);
    std::printf("  wave-slope D = 2: %zu particles, %d slots (re 2.1), %zu bonds\n", m.n, m.slots,
                m.bond_count());
    CHECK(m.n == 67540);
    CHECK(m.slots == 12);
    CHECK(m.materials.size() == 3);
    // layers: rock y < 40, ground 40 <= y < 100, soft ground y >= 100
    std::size_t count[3] = {};
    for (std::size_t i = 0; i < m.n; ++i) {
      const int k = m.mat[i];
      REQUIRE(k >= 0);
      REQUIRE(k < 3);
      ++count[k];
      const double y = m.y0[i];
      const int expect = y < 40 ? 2 : y < 100 ? 1 : 0;
      if (k != expect) FAIL("particle at (" << m.x0[i] << ", " << y << ") has material " << k);
      CHECK(double(m.mu[i]) == Approx(m.materials[std::size_t(k)].mu).epsilon(1e-7));
    }
    // 800 columns x 20 rows of rock, 800 x 30 of ground
    CHECK(count[2] == 800u * 20u);
    CHECK(count[1] == 800u * 30u);
    CHECK(count[0] == m.n - count[1] - count[2]);
    if constexpr (sizeof(Real) == 4) {
      const model<Real> m3 = build_lattice<Real>(wave_slope_spec(2, 3.1));  // row order (default)
      CHECK(m3.order == particle_order::rows);
      CHECK(m3.particles() == 67540);
      CHECK(m3.slots == 28);
      CHECK(m3.n0 == lattice_n0(3.1));
    }
  }
}

TEMPLATE_TEST_CASE("Morton order: keys non-decreasing along the index", "[model][morton]", float,
                   double) {
  using Real = TestType;
  CHECK(morton_key(0, 0) == 0u);
  CHECK(morton_key(1, 0) == 1u);
  CHECK(morton_key(0, 1) == 2u);
  CHECK(morton_key(3, 3) == 15u);
  CHECK(morton_key(2, 5) == 0b100110u);  // x = 010, y = 101 -> y2 x2 y1 x1 y0 x0 = 1 0 0 1 1 0
  CHECK(morton_key(0xffffffffu, 0) == 0x5555555555555555ull);
  CHECK(morton_key(0, 0xffffffffu) == 0xaaaaaaaaaaaaaaaaull);
  for (double cell : {0.0, 4.0}) {
    lattice_spec s = irregular_spec(2.1);
    s.order = particle_order::morton;
    s.cell_over_D = cell;
    model<Real> m = build_lattice<Real>(s);
    CHECK(m.order == particle_order::morton);
    const double c = (cell > 0 ? cell : s.re_over_D) * s.D;
    double xmin = 1e300, ymin = 1e300;
    for (std::size_t i = 0; i < m.n; ++i) {
      xmin = std::min(xmin, m.x0[i]);
      ymin = std::min(ymin, m.y0[i]);
    }
    std::uint64_t prev = 0;
    for (std::size_t i = 0; i < m.n; ++i) {
      const auto key = morton_key(std::uint32_t(std::floor((m.x0[i] - xmin) / c)),
                                  std::uint32_t(std::floor((m.y0[i] - ymin) / c)));
      INFO("cell " << c << " particle " << i << " at (" << m.x0[i] << ", " << m.y0[i] << ")");
      REQUIRE(key >= prev);
      prev = key;
    }
  }
}

TEMPLATE_TEST_CASE("reorder keeps the physics (bitwise, by identity)", "[model][reorder]", float,
                   double) {
  using Real = TestType;
  model<Real> m = build_lattice<Real>(irregular_spec(3.1));
  std::mt19937_64 rng(123);
  state_opts o;
  o.large_fraction = 0.2;
  o.v = 1;
  o.om = 1;
  randomize(m, rng, o);
  const isa k = best_isa();
  forces_full(m, k);
  const std::uint64_t h = state_hash(m);
  const std::size_t bonds = m.bond_count();
  for (int trial = 0; trial < 3; ++trial) {
    model<Real> r = m;
    std::vector<std::int32_t> perm(m.n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    r.reorder(perm);
    CHECK(state_hash(r) == h);
    CHECK(r.bond_count() == bonds);
    for (std::size_t id = 0; id < m.n; ++id) {
      const std::size_t a = std::size_t(m.index_of_id[id]), b = std::size_t(r.index_of_id[id]);
      REQUIRE(std::size_t(r.id[b]) == id);
      REQUIRE(r.x0[b] == m.x0[a]);
      REQUIRE(r.y0[b] == m.y0[a]);
      REQUIRE(r.mat[b] == m.mat[a]);
    }
    forces_full(r, k);
    for (std::size_t id = 0; id < m.n; ++id) {
      const std::size_t a = std::size_t(m.index_of_id[id]), b = std::size_t(r.index_of_id[id]);
      INFO("id " << id);
      REQUIRE(same_bits(r.p[b], m.p[a]));
      REQUIRE(same_bits(r.fx[b], m.fx[a]));
      REQUIRE(same_bits(r.fy[b], m.fy[a]));
      REQUIRE(same_bits(r.tq[b], m.tq[a]));
      // the same neighbours by identity, in the same slots
      for (int q = 0; q < m.slots; ++q) {
        const std::size_t ja = std::size_t(m.nbr[m.slot(q, a)]);
        const std::size_t jb = std::size_t(r.nbr[r.slot(q, b)]);
        REQUIRE(m.id[ja] == r.id[jb]);
      }
    }
  }
  // a bad permutation is refused
  model<Real> r = m;
  std::vector<std::int32_t> bad(m.n, 0);
  expect_invalid([&] { r.reorder(bad); }, "reorder");
  std::vector<std::int32_t> shortp(m.n - 1);
  std::iota(shortp.begin(), shortp.end(), 0);
  expect_invalid([&] { r.reorder(shortp); }, "reorder");
}

TEST_CASE("bad input: std::invalid_argument naming the field", "[model][errors]") {
  using M = model<double>;
  auto build = [](lattice_spec s) { (void)build_lattice<double>(s); };
  SECTION("spacing") {
    for (double D : {-1.0, 0.0, std::numeric_limits<double>::quiet_NaN()}) {
      lattice_spec s = rectangle_spec(5, 5, 2.1);
      s.D = D;
      expect_invalid([&] { build(s); }, "lattice.D");
    }
  }
  SECTION("influence radius") {
    for (double q : {0.5, 1.0, 9.0}) {
      lattice_spec s = rectangle_spec(5, 5, q);
      expect_invalid([&] { build(s); }, "lattice.re");
    }
  }
  SECTION("empty domain") {
    lattice_spec s = rectangle_spec(5, 5, 2.1);
    s.domain.vertices = {{0.1, 0.1}, {0.2, 0.1}, {0.1, 0.2}};  // holds no lattice centre
    expect_invalid([&] { build(s); }, "domain");
    s.domain.vertices = {{0, 0}, {5, 5}};  // not a polygon
    expect_invalid([&] { build(s); }, "domain");
    s.domain.vertices.clear();
    expect_invalid([&] { build(s); }, "domain");
  }
  SECTION("material constants") {
    for (double nu : {0.5, 0.6, -1.0, std::numeric_limits<double>::quiet_NaN()})
      expect_invalid([&] { (void)material::from_engineering("clay", 20, 100, nu); }, "poisson");
    expect_invalid([&] { (void)material::from_engineering("clay", 20, 100, 0.5); }, "clay");
    expect_invalid([&] { (void)material::from_engineering("clay", 0, 100, 0.3); }, "unit_weight");
    expect_invalid([&] { (void)material::from_engineering("clay", 20, -5, 0.3); }, "shear_modulus");
    const material ok = material::from_engineering("clay", 19.62, 50, 0.25);
    CHECK(ok.rho == Approx(2000));
    CHECK(ok.mu == Approx(50e6));
    CHECK(ok.lambda == Approx(50e6));  // nu = 1/4: lambda = mu
    CHECK(ok.poisson() == Approx(0.25));
    CHECK(ok.vs() == Approx(std::sqrt(50e6 / 2000)));
    CHECK(ok.vp() == Approx(std::sqrt(150e6 / 2000)));
    lattice_spec s = rectangle_spec(5, 5, 2.1);
    s.materials[0].mu = 0;
    expect_invalid([&] { build(s); }, "materials[0]");
    expect_invalid([&] { (void)build_from_points<double>(std::vector<point2>{{0, 0}}, std::vector<int>{0}, {}, 1, 2.1); },
                   "materials");
  }
  SECTION("material index") {
    lattice_spec s = rectangle_spec(5, 5, 2.1);
    s.regions = {{polygon::rectangle(0, 0, 2, 2), 0}, {polygon::rectangle(0, 0, 1, 1), 5}};
    expect_invalid([&] { build(s); }, "regions[1].material");
    s.regions[1].material = -1;
    expect_invalid([&] { build(s); }, "regions[1].material");
    s.regions.clear();
    s.default_material = 1;
    expect_invalid([&] { build(s); }, "default_material");
    expect_invalid(
        [&] {
          (void)build_from_points<double>(std::vector<point2>{{0, 0}, {1, 0}}, std::vector<int>{0, 3},
                                          {soft()}, 1, 2.1);
        },
        "points[1]");
  }
  SECTION("period") {
    for (double px : {2.0, 6.0}) {  // shorter than 3 re = 6.3
      lattice_spec s = rectangle_spec(12, 12, 2.1);
      s.period_x = px;
      expect_invalid([&] { build(s); }, "period");
      s.period_x = 0;
      s.period_y = px;
      expect_invalid([&] { build(s); }, "period");
    }
    lattice_spec s = rectangle_spec(7, 7, 2.1);
    s.period_x = s.period_y = 7;  // >= 3 re: accepted, every particle has 12 bonds
    const M m = build_lattice<double>(s);
    for (std::size_t i = 0; i < m.n; ++i) CHECK(real_slots(m, i) == 12);
  }
}
