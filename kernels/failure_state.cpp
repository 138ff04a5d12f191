// kernels/failure_state.cpp: the bond state and strength arrays of a scene
// with failure, made from a model (see mpsquake/failure.hpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "mpsquake/failure.hpp"

namespace mpsquake {

template <class Real>
bond_state<Real> bond_state<Real>::from_model(const model<Real>& m) {
  const std::size_t S = m.stride, K = std::size_t(m.slots);
  const neighbour_view<Real> nv = m.neighbours();
  bond_state b;
  b.slots = m.slots;
  b.j.assign(K * S, index_t<Real>(0));
  for (avector<Real>* a : {&b.r0x, &b.r0y, &b.sepx, &b.sepy, &b.w, &b.inv_r0})
    a->assign(K * S, Real(0));
  const bool lat = nv.lattice_r0x != nullptr;
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t i = 0; i < S; ++i) {
      const std::size_t off = nv.at(int(k), i);
      const Real rx = lat ? nv.lattice_r0x[k] : nv.r0x[off];
      const Real ry = lat ? nv.lattice_r0y[k] : nv.r0y[off];
      const Real inv = lat ? nv.lattice_inv_r0[k] : nv.inv_r0[off];
      const std::size_t j = std::size_t(nv.j[off]);
      b.j[off] = nv.j[off];
      // the weight exactly as the elastic kernels compute it (elastic_body.hpp, weight)
      const Real w0 = Real(m.re) * inv - Real(1);
      Real w = w0 > Real(0) ? w0 : Real(0);
      if (lat && j == i) w = Real(0);
      b.r0x[off] = b.sepx[off] = rx;
      b.r0y[off] = b.sepy[off] = ry;
      b.inv_r0[off] = inv;
      b.w[off] = w;
    }
  b.w_initial = b.w;
  if (lat) {
    b.lat_sepx.assign(nv.lattice_r0x, nv.lattice_r0x + K);
    b.lat_sepy.assign(nv.lattice_r0y, nv.lattice_r0y + K);
    b.lat_inv_r0.assign(nv.lattice_inv_r0, nv.lattice_inv_r0 + K);
  }
  b.compute_runs();
  b.compute_changed(m);
  return b;
}

template <class Real>
void bond_state<Real>::compute_runs() {
  runs.clear();
  if (slots == 0) return;  // no bonds at all
  neighbour_view<Real> nv;
  nv.stride = j.size() / std::size_t(slots);
  nv.slots = slots;
  nv.j = j.data();
  runs = run_table(nv);
  reach = 0;
  for (int k = 0; k < slots; ++k)
    for (std::size_t i = 0; i < nv.stride; ++i) {
      const std::size_t jj = std::size_t(j[nv.at(k, i)]);
      reach = std::max(reach, jj > i ? jj - i : i - jj);
    }
}

template <class Real>
void bond_state<Real>::compute_changed(const model<Real>& m) {
  changed.clear();
  if (slots == 0) return;
  const std::size_t S = j.size() / std::size_t(slots), K = std::size_t(slots), G = S / max_lanes;
  changed.assign(G * K, 1);
  const Real re = Real(m.re);
  auto eq = [](Real a, Real b) { return std::memcmp(&a, &b, sizeof(Real)) == 0; };  // bitwise
  for (std::size_t g = 0; g < G; ++g)
    for (std::size_t k = 0; k < K; ++k) {
      if (runs[g * K + k] < 0) continue;
      bool same = true;
      for (std::size_t l = 0; l < max_lanes && same; ++l) {
        const std::size_t off = slot_index(slots, int(k), g * max_lanes + l);
        // what the kernels compute for a clean entry (failure_body.hpp)
        const Real inv = lat_inv_r0.empty() ? inv_r0[off] : lat_inv_r0[k];
        const Real sx = lat_sepx.empty() ? sepx[off] : lat_sepx[k];
        const Real sy = lat_sepy.empty() ? sepy[off] : lat_sepy[k];
        const Real w0 = re * inv - Real(1);
        const Real wg = w0 > Real(0) ? w0 : Real(0);
        same = eq(r0x[off], sx) && eq(r0y[off], sy) && eq(w[off], wg);
      }
      changed[g * K + k] = same ? 0 : 1;
    }
}

template <class Real>
neighbour_view<Real> bond_state<Real>::neighbours(const model<Real>& m) const {
  neighbour_view<Real> nv = m.neighbours_general();
  nv.j = j.data();
  nv.r0x = nv.r0y = nv.inv_r0 = nullptr;  // the failure kernels read the bond state's
  nv.runs = runs.empty() ? nullptr : runs.data();  // of j (the same as the model's)
  return nv;
}

template <class Real>
strength_arrays<Real> strength_arrays<Real>::from_model(const model<Real>& m) {
  strength_arrays s;
  s.coh.assign(m.stride, Real(0));
  s.tanphi.assign(m.stride, Real(0));
  for (std::size_t i = 0; i < m.n; ++i) {
    const material& mt = m.materials[std::size_t(m.mat[i])];
    s.coh[i] = Real(mt.cohesion);
    s.tanphi[i] = Real(std::tan(mt.friction_deg * std::numbers::pi / 180.0));
  }
  return s;
}

template struct bond_state<float>;
template struct bond_state<double>;
template struct strength_arrays<float>;
template struct strength_arrays<double>;

}  // namespace mpsquake
