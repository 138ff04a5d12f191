// mpsquake/permutation.hpp: one permutation of the particles, applied to
// every kind of array the kernels keep (method spec "Neighbourhood": the
// storage order is free; the physics must not notice).
//
// A re-sort (model::reorder, failure_solver's re-sort by the current
// positions) moves particle perm[k] to index k. Everything stored per
// particle moves with it, and every stored particle index is renamed:
//   rows(a)               a per-particle array (entries 0 .. n-1; the padding
//                         after n stays where it is);
//   blocked(a, slots)     a per-slot table in the blocked layout of the bond
//                         tables (slot_index, views.hpp): the neighbour table,
//                         a failure scene's bond state;
//   slot_major(a, slots)  a per-slot table stored slot-major, slot q of
//                         particle i at q * stride + i (contacts);
//   index(j)              a stored particle index (padding and negative
//                         "none" values keep their value).
// Moves only: no arithmetic, so a permuted state gives the same bits.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "mpsquake/views.hpp"

namespace mpsquake {

class particle_permutation {
 public:
  /// `perm` (n entries, new index k holds old particle perm[k]) for arrays
  /// of `stride` >= n entries. Throws std::invalid_argument if perm is not
  /// a permutation of 0 .. n-1 or stride < n.
  particle_permutation(std::span<const std::int32_t> perm, std::size_t stride)
      : perm_(perm.begin(), perm.end()), inv_(stride), stride_(stride) {
    const std::size_t n = perm_.size();
    if (stride < n) throw std::invalid_argument("particle_permutation: stride smaller than the permutation");
    for (std::size_t i = 0; i < stride; ++i) inv_[i] = i < n ? -1 : std::int32_t(i);
    for (std::size_t k = 0; k < n; ++k) {
      const auto o = std::size_t(perm_[k]);
      if (perm_[k] < 0 || o >= n || inv_[o] != -1)
        throw std::invalid_argument("particle_permutation: not a permutation of 0 .. n-1");
      inv_[o] = std::int32_t(k);
    }
  }

  std::size_t size() const noexcept { return perm_.size(); }
  /// Old index of the particle now at k.
  std::int32_t source(std::size_t k) const noexcept { return perm_[k]; }

  /// The new name of stored index j (j < 0: "none", kept).
  template <class J>
  J index(J j) const noexcept {
    return j < J(0) ? j : J(inv_[std::size_t(j)]);
  }

  template <class V>
  void rows(V& a) const {
    V b = a;
    for (std::size_t k = 0; k < perm_.size(); ++k) b[k] = a[std::size_t(perm_[k])];
    a.swap(b);
  }

  template <class V>
  void blocked(V& a, int slots) const {
    move_blocked(a, slots, [](auto v) { return v; });
  }
  template <class V>
  void slot_major(V& a, int slots) const {
    move_slot_major(a, slots, [](auto v) { return v; });
  }
  /// blocked(a, slots) for a table of particle indices, renamed as they move.
  template <class V>
  void blocked_indices(V& a, int slots) const {
    move_blocked(a, slots, [this](auto j) { return index(j); });
  }
  /// slot_major(a, slots) for a table of particle indices, renamed as they move.
  template <class V>
  void slot_major_indices(V& a, int slots) const {
    move_slot_major(a, slots, [this](auto j) { return index(j); });
  }

 private:
  // entry (k, perm[i]) moves to (k, i) through `f`; the padding stays
  template <class V, class F>
  void move_blocked(V& a, int slots, F f) const {
    V b = a;
    for (int k = 0; k < slots; ++k)
      for (std::size_t i = 0; i < perm_.size(); ++i)
        b[slot_index(slots, k, i)] = f(a[slot_index(slots, k, std::size_t(perm_[i]))]);
    a.swap(b);
  }
  template <class V, class F>
  void move_slot_major(V& a, int slots, F f) const {
    V b = a;
    for (std::size_t q = 0; q < std::size_t(slots); ++q)
      for (std::size_t i = 0; i < perm_.size(); ++i)
        b[q * stride_ + i] = f(a[q * stride_ + std::size_t(perm_[i])]);
    a.swap(b);
  }

  std::vector<std::int32_t> perm_;
  std::vector<std::int32_t> inv_;
  std::size_t stride_;
};

}  // namespace mpsquake
