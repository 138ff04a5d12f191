// kernels/lane_pack.hpp: the scalar lane pack, over which every kernel body
// is written once (elastic_body.hpp, failure_body.hpp).
//
// A lane pack P is the handful of operations a kernel needs beyond + - * /
// and comparisons: P::B is a value of W lanes (here one Real; a batch of an
// instruction set in lane_pack_simd.hpp), loads and stores of the particle
// arrays, the neighbours' values (a contiguous run or a gather by index),
// selects by mask, the lattice layout's self test, and the rounding the
// lane-independent sin/cos needs. The same body over scalar_pack is the
// reference twin; over simd_pack<Real, Arch> the kernel of that instruction
// set. With fma contraction off they are bitwise equal (tests/kernels/
// test_simd_twins.cpp, tests/failure/test_failure_kernels.cpp).
#pragma once
#include <cmath>
#include <cstddef>

#include "mpsquake/views.hpp"

namespace mpsquake::detail {

template <class Real>
struct scalar_pack {
  using B = Real;
  using I = index_t<Real>;  // the lane's neighbour index
  using S = std::size_t;    // the lane's own index (lanes(), self())
  static constexpr std::size_t W = 1;
  static B set1(Real v) { return v; }
  static B load(const Real* a) { return *a; }
  static void store(Real* a, B v) { *a = v; }
  static B load_run(const Real* a) { return *a; }
  static I load_index(const I* a) { return *a; }
  static B gather(const Real* a, I j) { return a[j]; }
  static B sqrt(B v) { return std::sqrt(v); }
  static B max(B a, B b) { return a > b ? a : b; }
  static B neg(B a) { return -a; }
  static B nearby(B v) { return std::nearbyint(v); }
  static B select(bool m, B a, B b) { return m ? a : b; }
  static bool land(bool a, bool b) { return a && b; }
  static bool lor(bool a, bool b) { return a || b; }
  static bool lnot(bool a) { return !a; }
  static bool any(bool a) { return a; }
  static S lanes() { return 0; }
  static S self(std::size_t i, S) { return i; }
  /// w, or +0 where the lane's neighbour is the lane itself (j == i)
  static B zero_where_self(B w, I j, S self) { return std::size_t(j) == self ? Real(0) : w; }
};

}  // namespace mpsquake::detail
