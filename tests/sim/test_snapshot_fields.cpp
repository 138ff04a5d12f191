// tests/sim/test_snapshot_fields.cpp: the fields a snapshot writes are the
// physics of its state, also in a scene with failure. After the static
// stage of the centrifuge slope (at rest under gravity, no bond broken) the
// MPS pressure and the virial stress of the soil must look like a body
// standing under its own weight: compression everywhere, the vertical
// stress growing with depth to about rho g H. (Before issue 13 the snapshot
// computed them with the model's slot-major neighbour view over the failure
// solver's blocked bond state: |p| up to 3.6e8 Pa where rho g H is 5e5.)
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mpsquake/sim/run.hpp"
#include "mpsquake/sim/scene.hpp"

using namespace mpsquake;
namespace fs = std::filesystem;

namespace {

template <class T>
std::vector<T> read_all(hid_t f, const std::string& path, hid_t mem_type) {
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t s = H5Dget_space(d);
  hsize_t n = 0;
  REQUIRE(H5Sget_simple_extent_ndims(s) == 1);
  H5Sget_simple_extent_dims(s, &n, nullptr);
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0) REQUIRE(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Sclose(s);
  H5Dclose(d);
  return v;
}

}  // namespace

TEST_CASE("a failure scene's snapshot: pressure and stress of a body at rest under gravity",
          "[snapshot][failure]") {
  const fs::path out = fs::temp_directory_path() / "mpsquake_test_snapshot_fields";
  fs::remove_all(out);
  const scene sc = load_scene(fs::path(MPSQUAKE_SOURCE_DIR) / "cases" / "centrifuge-collapse.toml",
                              std::vector<std::string>{"lattice.D=2", "run.duration_s=0.05", "output.snapshot_dt_s=0.05"});
  REQUIRE(sc.gravity.g > 0);
  run_options o;
  o.threads = 2;
  o.out = out;
  const run_result r = run_scene(sc, o);
  REQUIRE(r.stats.completed);

  const hid_t f = H5Fopen((out / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const auto y0 = read_all<double>(f, "/particles/y0", H5T_NATIVE_DOUBLE);
  const auto mat = read_all<std::int32_t>(f, "/particles/material", H5T_NATIVE_INT32);
  const auto p = read_all<double>(f, "/snapshots/000000/p", H5T_NATIVE_DOUBLE);
  const auto syy = read_all<double>(f, "/snapshots/000000/syy", H5T_NATIVE_DOUBLE);
  const auto sxx = read_all<double>(f, "/snapshots/000000/sxx", H5T_NATIVE_DOUBLE);
  H5Fclose(f);
  REQUIRE(p.size() == y0.size());

  // the soil: material 0 of the case (the table and walls are the others)
  const material& soil = sc.lattice.materials.at(0);
  double ymin = 1e300, ymax = -1e300;
  for (std::size_t i = 0; i < y0.size(); ++i)
    if (mat[i] == 0) ymin = std::min(ymin, y0[i]), ymax = std::max(ymax, y0[i]);
  const double rgh = soil.rho * sc.gravity.g * (ymax - ymin + sc.lattice.D);
  INFO("rho g H = " << rgh << " Pa");
  double deep_syy = 0;
  int deep = 0;
  for (std::size_t i = 0; i < y0.size(); ++i) {
    if (mat[i] != 0) continue;
    INFO("particle " << i << " at y0 = " << y0[i] << ": p " << p[i] << ", sxx " << sxx[i] << ", syy "
                     << syy[i]);
    REQUIRE(std::isfinite(p[i]));
    CHECK(p[i] > -0.05 * rgh);  // no tension worth the name
    CHECK(p[i] < rgh);
    CHECK(syy[i] < 0.05 * rgh);  // tension positive: compression
    CHECK(syy[i] > -1.5 * rgh);
    CHECK(std::abs(sxx[i]) < 1.5 * rgh);
    if (y0[i] < ymin + 1.5 * sc.lattice.D) deep_syy += syy[i], ++deep;
  }
  REQUIRE(deep > 0);
  // the deepest soil carries most of the column above it
  CHECK(deep_syy / deep < -0.3 * rgh);
  fs::remove_all(out);
}
