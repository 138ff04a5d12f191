// kernels/kernel_table.hpp: one table of kernel entry points per instruction
// set and real type; dispatch.cpp picks a table at run time.
#pragma once
#include <cstddef>

#include "mpsquake/kernels.hpp"

namespace mpsquake::detail {

template <class Real>
struct kernel_table {
  void (*pressure)(const neighbour_view<Real>&, const material_view<Real>&, const state_view<Real>&,
                   const pair_coeffs<Real>&, Real*, std::size_t, std::size_t) = nullptr;
  void (*force)(const neighbour_view<Real>&, const material_view<Real>&, const state_view<Real>&,
                const pair_coeffs<Real>&, const Real*, const force_view<Real>&, std::size_t,
                std::size_t) = nullptr;
  void (*integrate)(const material_view<Real>&, const state_view<Real>&, const force_view<Real>&,
                    const velocity_view<Real>&, const state_out<Real>&, const step_params<Real>&,
                    std::size_t, std::size_t) = nullptr;
  void (*bond)(const neighbour_view<Real>&, const material_view<Real>&, const state_view<Real>&,
               const pair_coeffs<Real>&, Real*, const force_view<Real>&, std::size_t,
               std::size_t) = nullptr;
  void (*pressure_integrate)(const neighbour_view<Real>&, const material_view<Real>&,
                             const state_view<Real>&, const pair_coeffs<Real>&, const Real*,
                             const force_view<Real>&, const velocity_view<Real>&,
                             const state_out<Real>&, const step_params<Real>&,
                             const force_view<Real>&, std::size_t, std::size_t) = nullptr;
  void (*pressure_integrate_damped)(const neighbour_view<Real>&, const material_view<Real>&,
                                    const state_view<Real>&, const pair_coeffs<Real>&, const Real*,
                                    const force_view<Real>&, const damping_view<Real>&,
                                    const velocity_view<Real>&, const state_out<Real>&,
                                    const step_params<Real>&, std::size_t, std::size_t) = nullptr;
  void (*bond_damped)(const neighbour_view<Real>&, const material_view<Real>&,
                      const state_view<Real>&, const pair_coeffs<Real>&, Real*,
                      const force_view<Real>&, const damping_view<Real>&, std::size_t,
                      std::size_t) = nullptr;
  void (*pressure_integrate_bond_damped)(const neighbour_view<Real>&, const material_view<Real>&,
                                         const state_view<Real>&, const pair_coeffs<Real>&,
                                         const Real*, const force_view<Real>&,
                                         const damping_view<Real>&, const velocity_view<Real>&,
                                         const state_out<Real>&, const step_params<Real>&,
                                         std::size_t, std::size_t) = nullptr;
};

// Defined in elastic_scalar.cpp and in elastic_<isa>.cpp (one TU each).
template <class Real> kernel_table<Real> scalar_table();
template <class Real> kernel_table<Real> sse2_table();
template <class Real> kernel_table<Real> avx2_table();
template <class Real> kernel_table<Real> avx512_table();

}  // namespace mpsquake::detail
