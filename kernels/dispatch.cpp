// kernels/dispatch.cpp: run-time choice of the kernel table.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "kernel_table.hpp"
#if MPSQUAKE_HAVE_X86_SIMD
#include <xsimd/config/xsimd_config.hpp>
#include <xsimd/xsimd.hpp>
#endif

namespace mpsquake {

std::string_view isa_name(isa i) {
  switch (i) {
    case isa::scalar: return "scalar";
    case isa::sse2: return "sse2";
    case isa::avx2: return "avx2";
    case isa::avx512: return "avx512";
  }
  return "?";
}

bool isa_available(isa i) noexcept {
#if MPSQUAKE_HAVE_X86_SIMD
  const auto a = xsimd::available_architectures();
  switch (i) {
    case isa::scalar: return true;
    case isa::sse2: return a.sse2;
    case isa::avx2: return a.avx2 && a.fma3_avx2;
    case isa::avx512: return a.avx512bw && a.avx512dq && a.avx512cd;
  }
  return false;
#else
  return i == isa::scalar;
#endif
}

std::span<const isa> available_isas() noexcept {
  static const auto list = [] {
    struct list_t {
      std::array<isa, 4> v{};
      std::size_t n = 0;
    } l;
    for (isa i : {isa::scalar, isa::sse2, isa::avx2, isa::avx512})
      if (isa_available(i)) l.v[l.n++] = i;
    return l;
  }();
  return {list.v.data(), list.n};
}

namespace {
constexpr isa all_isas[] = {isa::scalar, isa::sse2, isa::avx2, isa::avx512};

// The cap MPSQUAKE_ISA names, if it is set to the name of a set.
const isa* env_cap() noexcept {
  static const isa* cap = []() -> const isa* {
    const char* env = std::getenv("MPSQUAKE_ISA");
    if (env)
      for (const isa& i : all_isas)
        if (std::string_view(env) == isa_name(i)) return &i;
    return nullptr;
  }();
  return cap;
}
}  // namespace

// The widest set, capped by the environment variable MPSQUAKE_ISA (scalar,
// sse2, avx2, avx512) so that a whole program or test suite can be run on a
// narrower path without rebuilding.
isa best_isa() noexcept {
  static const isa best = [] {
    isa b = available_isas().back();
    if (const char* env = std::getenv("MPSQUAKE_ISA")) {
      if (const isa* c = env_cap(); c && isa_available(*c)) return *c;
      std::fprintf(stderr, "mpsquake: MPSQUAKE_ISA='%s' is not an available instruction set; using %s\n",
                   env, std::string(isa_name(b)).c_str());
    }
    return b;
  }();
  return best;
}

// A set asked for by name is refused above the cap MPSQUAKE_ISA sets (the
// variable is a cap for the whole program, not a default).
isa parse_isa(std::string_view s) {
  if (s == "best") return best_isa();
  for (isa i : all_isas) {
    if (s == isa_name(i)) {
      if (!isa_available(i))
        throw std::invalid_argument("instruction set '" + std::string(s) +
                                    "' is not available on this CPU or in this build");
      if (const isa* c = env_cap(); c && i > *c)
        throw std::invalid_argument("instruction set '" + std::string(s) +
                                    "' is above the cap MPSQUAKE_ISA=" + std::string(isa_name(*c)) +
                                    " (ask for " + std::string(isa_name(*c)) +
                                    " or narrower, or unset MPSQUAKE_ISA)");
      return i;
    }
  }
  throw std::invalid_argument("unknown instruction set '" + std::string(s) +
                              "' (expected scalar, sse2, avx2, avx512 or best)");
}

namespace detail {
template <class Real>
const kernel_table<Real>& table_for(isa i) {
  static const std::array<kernel_table<Real>, 4> tables = [] {
    std::array<kernel_table<Real>, 4> t{};
    t[0] = scalar_table<Real>();
#if MPSQUAKE_HAVE_X86_SIMD
    t[1] = sse2_table<Real>();
    t[2] = avx2_table<Real>();
    t[3] = avx512_table<Real>();
#endif
    return t;
  }();
  if (!isa_available(i))
    throw std::invalid_argument("kernels for '" + std::string(isa_name(i)) + "' are not available");
  return tables[static_cast<std::size_t>(i)];
}
}  // namespace detail

template <class Real>
void pressure_pass(isa i, const neighbour_view<Real>& nv, const material_view<Real>& mv,
                   const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                   std::size_t begin, std::size_t end) {
  detail::table_for<Real>(i).pressure(nv, mv, s, pc, p, begin, end);
}

template <class Real>
void force_pass(isa i, const neighbour_view<Real>& nv, const material_view<Real>& mv,
                const state_view<Real>& s, const pair_coeffs<Real>& pc, const Real* p,
                const force_view<Real>& out, std::size_t begin, std::size_t end) {
  detail::table_for<Real>(i).force(nv, mv, s, pc, p, out, begin, end);
}

template <class Real>
void integrate_pass(isa i, const material_view<Real>& mv, const state_view<Real>& s,
                    const force_view<Real>& f, const velocity_view<Real>& v,
                    const state_out<Real>& o, const step_params<Real>& sp, std::size_t begin,
                    std::size_t end) {
  detail::table_for<Real>(i).integrate(mv, s, f, v, o, sp, begin, end);
}

template <class Real>
void bond_pass(isa i, const neighbour_view<Real>& nv, const material_view<Real>& mv,
               const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
               const force_view<Real>& f, std::size_t begin, std::size_t end) {
  detail::table_for<Real>(i).bond(nv, mv, s, pc, p, f, begin, end);
}

template <class Real>
void pressure_force_integrate_pass(isa i, const neighbour_view<Real>& nv,
                                   const material_view<Real>& mv, const state_view<Real>& s,
                                   const pair_coeffs<Real>& pc, const Real* p,
                                   const force_view<Real>& f, const velocity_view<Real>& v,
                                   const state_out<Real>& o, const step_params<Real>& sp,
                                   const force_view<Real>& store, std::size_t begin,
                                   std::size_t end) {
  detail::table_for<Real>(i).pressure_integrate(nv, mv, s, pc, p, f, v, o, sp, store, begin, end);
}

template <class Real>
void pressure_force_integrate_damped_pass(isa i, const neighbour_view<Real>& nv,
                                          const material_view<Real>& mv, const state_view<Real>& s,
                                          const pair_coeffs<Real>& pc, const Real* p,
                                          const force_view<Real>& f, const damping_view<Real>& d,
                                          const velocity_view<Real>& v, const state_out<Real>& o,
                                          const step_params<Real>& sp, std::size_t begin,
                                          std::size_t end) {
  detail::table_for<Real>(i).pressure_integrate_damped(nv, mv, s, pc, p, f, d, v, o, sp, begin,
                                                       end);
}

template <class Real>
void bond_damped_pass(isa i, const neighbour_view<Real>& nv, const material_view<Real>& mv,
                      const state_view<Real>& s, const pair_coeffs<Real>& pc, Real* p,
                      const force_view<Real>& f, const damping_view<Real>& d, std::size_t begin,
                      std::size_t end) {
  detail::table_for<Real>(i).bond_damped(nv, mv, s, pc, p, f, d, begin, end);
}

template <class Real>
void pressure_force_integrate_bond_damped_pass(
    isa i, const neighbour_view<Real>& nv, const material_view<Real>& mv, const state_view<Real>& s,
    const pair_coeffs<Real>& pc, const Real* p, const force_view<Real>& f, const damping_view<Real>& d,
    const velocity_view<Real>& v, const state_out<Real>& o, const step_params<Real>& sp,
    std::size_t begin, std::size_t end) {
  detail::table_for<Real>(i).pressure_integrate_bond_damped(nv, mv, s, pc, p, f, d, v, o, sp,
                                                            begin, end);
}

template <class Real>
void boundary_save(const boundary_view<Real>& b, const velocity_view<Real>& v) {
  for (std::size_t k = 0; k < b.count; ++k) {
    const std::size_t i = std::size_t(b.index[k]);
    b.vx_old[k] = v.vx[i];
    b.vy_old[k] = v.vy[i];
  }
}

template <class Real>
void boundary_apply(const boundary_view<Real>& b, const material_view<Real>& mv, const Real* alpha,
                    const state_view<Real>& s, const velocity_view<Real>& v,
                    const state_out<Real>& o, const step_params<Real>& sp, Real input_x,
                    Real input_y) {
  const Real half = Real(0.5), one = Real(1), two = Real(2);
  // one direction: v (1 + ha + hc) = w (1 + ha) - v_old hc + dt (2 c e' + f_c / m)
  auto dashpot = [&](std::size_t k, std::size_t i, Real ha, Real rate, const Real* f, Real v_old,
                     Real input, Real* vel, const Real* u, Real* u_out) {
    const Real hc = half * (rate * sp.dt);
    const Real fc = f ? f[k] * mv.inv_m[i] : Real(0);
    const Real vn = ((one + ha) * vel[i] - hc * v_old + sp.dt * (two * rate * input + fc)) /
                    (one + ha + hc);
    vel[i] = vn;
    u_out[i] = u[i] + sp.dt * vn;
  };
  for (std::size_t k = 0; k < b.count; ++k) {
    const std::size_t i = std::size_t(b.index[k]);
    const Real ha = alpha ? half * (alpha[i] * sp.dt) : Real(0);
    dashpot(k, i, ha, b.rate_x[k], b.fx, b.vx_old[k], input_x, v.vx, s.ux, o.ux);
    dashpot(k, i, ha, b.rate_y[k], b.fy, b.vy_old[k], input_y, v.vy, s.uy, o.uy);
  }
}

#define MPSQUAKE_INSTANTIATE(R)                                                                  \
  template void pressure_pass<R>(isa, const neighbour_view<R>&, const material_view<R>&,        \
                                 const state_view<R>&, const pair_coeffs<R>&, R*, std::size_t,  \
                                 std::size_t);                                                  \
  template void force_pass<R>(isa, const neighbour_view<R>&, const material_view<R>&,           \
                              const state_view<R>&, const pair_coeffs<R>&, const R*,            \
                              const force_view<R>&, std::size_t, std::size_t);                  \
  template void integrate_pass<R>(isa, const material_view<R>&, const state_view<R>&,           \
                                  const force_view<R>&, const velocity_view<R>&,                \
                                  const state_out<R>&, const step_params<R>&, std::size_t,      \
                                  std::size_t);                                                 \
  template void bond_pass<R>(isa, const neighbour_view<R>&, const material_view<R>&,            \
                             const state_view<R>&, const pair_coeffs<R>&, R*,                   \
                             const force_view<R>&, std::size_t, std::size_t);                   \
  template void pressure_force_integrate_pass<R>(                                               \
      isa, const neighbour_view<R>&, const material_view<R>&, const state_view<R>&,             \
      const pair_coeffs<R>&, const R*, const force_view<R>&, const velocity_view<R>&,           \
      const state_out<R>&, const step_params<R>&, const force_view<R>&, std::size_t, std::size_t); \
  template void pressure_force_integrate_damped_pass<R>(                                        \
      isa, const neighbour_view<R>&, const material_view<R>&, const state_view<R>&,             \
      const pair_coeffs<R>&, const R*, const force_view<R>&, const damping_view<R>&,            \
      const velocity_view<R>&, const state_out<R>&, const step_params<R>&, std::size_t,         \
      std::size_t);                                                                             \
  template void bond_damped_pass<R>(isa, const neighbour_view<R>&, const material_view<R>&,     \
                                    const state_view<R>&, const pair_coeffs<R>&, R*,            \
                                    const force_view<R>&, const damping_view<R>&, std::size_t,  \
                                    std::size_t);                                               \
  template void pressure_force_integrate_bond_damped_pass<R>(                                   \
      isa, const neighbour_view<R>&, const material_view<R>&, const state_view<R>&,             \
      const pair_coeffs<R>&, const R*, const force_view<R>&, const damping_view<R>&,            \
      const velocity_view<R>&, const state_out<R>&, const step_params<R>&, std::size_t,         \
      std::size_t);                                                                             \
  template void boundary_save<R>(const boundary_view<R>&, const velocity_view<R>&);            \
  template void boundary_apply<R>(const boundary_view<R>&, const material_view<R>&, const R*,  \
                                  const state_view<R>&, const velocity_view<R>&,               \
                                  const state_out<R>&, const step_params<R>&, R, R);
MPSQUAKE_INSTANTIATE(float)
MPSQUAKE_INSTANTIATE(double)
#undef MPSQUAKE_INSTANTIATE

}  // namespace mpsquake
