// mpsquake/aligned_vector.hpp: std::vector with cache-line aligned storage.
#pragma once
#include <cstddef>
#include <new>
#include <vector>

#include "mpsquake/config.hpp"

namespace mpsquake {

template <class T, std::size_t Align = array_alignment>
struct aligned_allocator {
  using value_type = T;
  template <class U> struct rebind { using other = aligned_allocator<U, Align>; };
  aligned_allocator() noexcept = default;
  template <class U> aligned_allocator(const aligned_allocator<U, Align>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{Align}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t{Align}); }
  template <class U> bool operator==(const aligned_allocator<U, Align>&) const noexcept { return true; }
};

template <class T>
using avector = std::vector<T, aligned_allocator<T>>;

}  // namespace mpsquake
