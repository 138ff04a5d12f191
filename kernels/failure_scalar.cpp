// kernels/failure_scalar.cpp: the scalar reference twin of the failure
// kernels (failure_body.hpp with one lane) and their run-time dispatch.
#include <cmath>
#include <stdexcept>

#include "failure_body.hpp"
#include "lane_pack.hpp"

namespace mpsquake::detail {

template <class Real>
failure_table<Real> failure_scalar_table() {
  return make_failure_table<Real, scalar_pack<Real>>();
}
template failure_table<float> failure_scalar_table<float>();
template failure_table<double> failure_scalar_table<double>();

#if !MPSQUAKE_HAVE_X86_SIMD
template <class Real> failure_table<Real> failure_sse2_table() { return {}; }
template <class Real> failure_table<Real> failure_avx2_table() { return {}; }
template <class Real> failure_table<Real> failure_avx512_table() { return {}; }
#endif

namespace {
template <class Real>
const failure_table<Real>& table_for(isa k) {
  static const failure_table<Real> t[4] = {failure_scalar_table<Real>(), failure_sse2_table<Real>(),
                                           failure_avx2_table<Real>(), failure_avx512_table<Real>()};
  if (!isa_available(k)) throw std::invalid_argument("failure kernels: instruction set not available");
  return t[int(k)];
}
}  // namespace
}  // namespace mpsquake::detail

namespace mpsquake {

template <class Real>
void failure_pressure_pass(isa k, const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                           const material_view<Real>& mv, const state_view<Real>& s,
                           const pair_coeffs<Real>& pc, Real* p, std::size_t begin,
                           std::size_t end) {
  detail::table_for<Real>(k).pressure(nv, bs, mv, s, pc, p, begin, end);
}

template <class Real>
void failure_force_pass(isa k, const neighbour_view<Real>& nv, const bond_state_view<Real>& bs,
                        const strength_view<Real>& st, const material_view<Real>& mv,
                        const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                        const body_force_view<Real>& body, const failure_counts<Real>& counts,
                        const force_view<Real>& jump, const force_view<Real>& out,
                        std::size_t begin, std::size_t end) {
  detail::table_for<Real>(k).force(nv, bs, st, mv, s, pc, p, body, counts, jump, out, begin, end);
}

#define MPSQUAKE_FAILURE_INST(R)                                                                  \
  template void failure_pressure_pass<R>(isa, const neighbour_view<R>&, const bond_state_view<R>&, \
                                         const material_view<R>&, const state_view<R>&,           \
                                         const pair_coeffs<R>&, R*, std::size_t, std::size_t);    \
  template void failure_force_pass<R>(isa, const neighbour_view<R>&, const bond_state_view<R>&,    \
                                      const strength_view<R>&, const material_view<R>&,            \
                                      const state_view<R>&, const pair_coeffs<R>&, const R*,       \
                                      const body_force_view<R>&, const failure_counts<R>&,         \
                                      const force_view<R>&, const force_view<R>&, std::size_t,     \
                                      std::size_t);
MPSQUAKE_FAILURE_INST(float)
MPSQUAKE_FAILURE_INST(double)
#undef MPSQUAKE_FAILURE_INST

}  // namespace mpsquake
