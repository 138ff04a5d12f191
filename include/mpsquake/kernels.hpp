// mpsquake/kernels.hpp: the elastic kernel entry points.
//
// One step of the elastic MPS solid is two passes over the particles, each a
// loop over particle batches (lanes = consecutive particles in the model's
// order) and, inside, over the neighbour slots:
//
//   pressure_pass:          p_i = -lambda_i (d/n0) sum_j w_ij c_ij / |r0_ij|       (Eq. 13)
//   force_pass:             f_i = sum_j K_ij u_ij - (V d/n0) sum_j (p_i+p_j) w_ij r_ij/|r_ij|^2
//                           t_i = sum_j 1/2 K_ij r_ij x u_ij                          (Eqs. 8, 9, 12, 14-16)
//   integrate_pass:         leapfrog v += dt (f/m + g), u += dt v                   (Eqs. 17-20)
//
// (the solver runs the faster two-sweep split below, bond_pass and
// pressure_force_integrate_pass).
//
// with u_ij = r_ij - R(theta_ij) r0_ij, c_ij = u_ij . r_ij / |r_ij| (Eqs. 2-4).
// Normal plus shear force K (u^n + u^s) is K u_ij, and r_ij x u^s = r_ij x u_ij,
// so the elastic kernels need no normal/shear split; the failure kernels will.
//
// Every kernel reads the state at step n and writes only the entries of the
// particles in its range: ranges can run concurrently on any partition and
// the result is bitwise the same (each particle sums its slots in slot order).
// `begin` and `end` must be multiples of max_lanes (end <= stride).
//
// Each kernel exists as a scalar reference twin (isa::scalar) and as xsimd
// versions compiled for SSE2 (the portable fallback of x86-64), AVX2+FMA and
// AVX-512; `best_isa()` picks the widest the CPU has at run time.
#pragma once
#include <cstddef>
#include <span>
#include <string_view>

#include "mpsquake/views.hpp"

namespace mpsquake {

enum class isa { scalar, sse2, avx2, avx512 };

std::string_view isa_name(isa);
/// Whether this build has kernels for `i` and this CPU can run them.
bool isa_available(isa i) noexcept;
/// The widest available instruction set (scalar when built without SIMD).
isa best_isa() noexcept;
/// All available instruction sets, scalar first.
std::span<const isa> available_isas() noexcept;
/// Parse "scalar", "sse2", "avx2", "avx512" or "best"; throws on anything else.
isa parse_isa(std::string_view);

template <class Real>
void pressure_pass(isa, const neighbour_view<Real>&, const material_view<Real>&,
                   const state_view<Real>&, const pair_coeffs<Real>&, Real* p,
                   std::size_t begin, std::size_t end);

template <class Real>
void force_pass(isa, const neighbour_view<Real>&, const material_view<Real>&,
                const state_view<Real>&, const pair_coeffs<Real>&, const Real* p,
                const force_view<Real>& out, std::size_t begin, std::size_t end);

template <class Real>
void integrate_pass(isa, const material_view<Real>&, const state_view<Real>&,
                    const force_view<Real>& f, const velocity_view<Real>&,
                    const state_out<Real>&, const step_params<Real>&,
                    std::size_t begin, std::size_t end);

/// The solver's fast split of the step (two sweeps instead of three
/// evaluations of the bond kinematics):
///   bond_pass:  p_i (Eq. 13) and the elastic part of the pair force and the
///               torque, f_i = sum K u_ij, t_i (into `f`), from one
///               evaluation of each bond's kinematics;
///   pressure_force_integrate_pass: adds the pressure force
///               -(V d/n0) sum (p_i + p_j) w r_ij/|r_ij|^2 (needs only r_ij)
///               to `f` and integrates; if `store` has non-null pointers the
///               complete restoring force and torque are also written there
///               (the solver passes `f` itself: f^n ends in m.fx, fy, tq).
/// The sum order differs from force_pass (elastic terms first), so results
/// agree with force_pass + integrate_pass to round-off, not bitwise.
template <class Real>
void bond_pass(isa, const neighbour_view<Real>&, const material_view<Real>&,
               const state_view<Real>&, const pair_coeffs<Real>&, Real* p,
               const force_view<Real>& f, std::size_t begin, std::size_t end);

template <class Real>
void pressure_force_integrate_pass(isa, const neighbour_view<Real>&, const material_view<Real>&,
                                   const state_view<Real>&, const pair_coeffs<Real>&,
                                   const Real* p, const force_view<Real>& f,
                                   const velocity_view<Real>&, const state_out<Real>&,
                                   const step_params<Real>&, const force_view<Real>& store,
                                   std::size_t begin, std::size_t end);

/// pressure_force_integrate_pass with particle-wise Rayleigh damping
/// (Eqs. 25-30). With F^n the restoring force of this step and G = F^{n-1}
/// the one of the previous step (from d.prev, replaced by F^n):
///   F_d = F^n + (beta / dt) (F^n - F^{n-1})            (stiffness part, Eq. 30)
///   v^{n+1/2} (1 + alpha dt/2) = v^{n-1/2} (1 - alpha dt/2) + dt F_d / m
/// i.e. the mass-proportional term uses the centred velocity
/// (v^{n-1/2} + v^{n+1/2}) / 2, solved in closed form (it is diagonal), and
/// the stiffness-proportional term the previous step's velocity implied by
/// the force difference. The same for the rotation (inv_i, torque).
template <class Real>
void pressure_force_integrate_damped_pass(isa, const neighbour_view<Real>&,
                                          const material_view<Real>&, const state_view<Real>&,
                                          const pair_coeffs<Real>&, const Real* p,
                                          const force_view<Real>& f, const damping_view<Real>& d,
                                          const velocity_view<Real>&, const state_out<Real>&,
                                          const step_params<Real>&, std::size_t begin,
                                          std::size_t end);

/// The bond form of the damping (model::damping_form == rayleigh_form::bond,
/// damping_view with its bond-form pointers set): bond_damped_pass is
/// bond_pass (the same p and f, bitwise) that also writes p_beta into d.p
/// and the elastic pair part of g_beta into d.g (g_beta: the restoring force
/// of the damping model, moduli d.mu = beta_i mu_i, d.lam = beta_i lam_i);
/// pressure_force_integrate_bond_damped_pass completes both and integrates
/// with
///   F_d = F^n + (g_beta^n - g_beta^{n-1}) / dt       (g_beta^{n-1} from d.prev, replaced)
/// and the mass part as pressure_force_integrate_damped_pass. g_beta is
/// bitwise the force_pass of the damping model (damping_material()).
/// By tiles of max_lanes particles (d.full, views.hpp damping_view): the
/// above in the full tiles; in the fast ones (every neighbour of the same
/// beta, where g_beta = beta g in exact arithmetic) no g_beta, only p_beta
/// into d.p (read by full neighbours), and the step of
/// pressure_force_integrate_damped_pass with d.prev holding F^{n-1}: the
/// particle form's cost and bits there.
template <class Real>
void bond_damped_pass(isa, const neighbour_view<Real>&, const material_view<Real>&,
                      const state_view<Real>&, const pair_coeffs<Real>&, Real* p,
                      const force_view<Real>& f, const damping_view<Real>& d, std::size_t begin,
                      std::size_t end);

template <class Real>
void pressure_force_integrate_bond_damped_pass(
    isa, const neighbour_view<Real>&, const material_view<Real>&, const state_view<Real>&,
    const pair_coeffs<Real>&, const Real* p, const force_view<Real>& f, const damping_view<Real>& d,
    const velocity_view<Real>&, const state_out<Real>&, const step_params<Real>&,
    std::size_t begin, std::size_t end);

/// Boundary dashpots (scalar; cost proportional to the boundary particles).
/// boundary_save copies v^{n-1/2} of the boundary particles before the step;
/// after the integrate pass has written v^{n+1/2} without the dashpot,
/// boundary_apply re-solves the boundary particles' velocity with the
/// dashpot on the centred velocity, the 2E input 2 e'(t_n) (`input_x`,
/// `input_y` are e'(t_n)) and the constant force, and redoes u^{n+1}:
///   v (1 + (alpha + c) dt/2) = w (1 + alpha dt/2) - v_old c dt/2 + dt (2 c e' + f_c / m)
/// with w the undashpotted velocity and alpha the particle's mass-damping
/// rate (0 without damping): the same centred treatment as the damping.
template <class Real>
void boundary_save(const boundary_view<Real>&, const velocity_view<Real>&);
template <class Real>
void boundary_apply(const boundary_view<Real>&, const material_view<Real>&, const Real* alpha,
                    const state_view<Real>& s, const velocity_view<Real>&, const state_out<Real>&,
                    const step_params<Real>&, Real input_x, Real input_y);

}  // namespace mpsquake
