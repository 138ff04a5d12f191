// sim/campaign/design.cpp: designs in the unit cube (mpsquake/sim/campaign.hpp):
// the Latin hypercube and the digitally shifted Sobol sequence.
//
// Both use only integer arithmetic on std::mt19937_64, whose output the C++
// standard fixes, and boost::random::sobol's integers: the same points on
// every platform and standard library (std::uniform_*_distribution and
// std::shuffle are not specified bit for bit, so they are not used).
#include <boost/random/sobol.hpp>

#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "mpsquake/sim/campaign.hpp"

namespace mpsquake {
namespace {

// a uniform integer in [0, n) without modulo bias (rejection)
std::uint64_t below(std::mt19937_64& g, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do x = g();
  while (x >= limit);
  return x % n;
}

double unit(std::uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }  // [0, 1)

}  // namespace

std::vector<double> latin_hypercube(std::size_t n, std::size_t dims, std::uint64_t seed) {
  std::vector<double> u(n * dims);
  std::mt19937_64 g(seed);
  std::vector<std::size_t> perm(n);
  for (std::size_t d = 0; d < dims; ++d) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[below(g, i)]);  // Fisher-Yates
    for (std::size_t i = 0; i < n; ++i) u[i * dims + d] = (double(perm[i]) + unit(g())) / double(n);
  }
  return u;
}

std::vector<double> sobol_points(std::size_t n, std::size_t dims, std::uint64_t seed) {
  if (dims == 0) return {};
  boost::random::sobol s(dims);  // 64-bit integers, Joe-Kuo direction numbers
  std::vector<std::uint64_t> shift(dims, 0);
  if (seed != 0) {
    std::mt19937_64 g(seed);
    for (auto& x : shift) x = g();
  }
  // boost's engine starts at the sequence's second point: the first is 0,
  // without which the first 2^m points are not a (0, m, s)-net
  std::vector<double> u(n * dims);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = 0; d < dims; ++d) u[i * dims + d] = unit((i == 0 ? 0 : std::uint64_t(s())) ^ shift[d]);
  return u;
}

}  // namespace mpsquake
