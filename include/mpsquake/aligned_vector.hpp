// mpsquake/aligned_vector.hpp: std::vector with cache-line aligned storage.
#pragma once
#include <cstddef>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "mpsquake/config.hpp"

namespace mpsquake {

template <class T, std::size_t Align = array_alignment>
struct aligned_allocator {
  using value_type = T;
  template <class U> struct rebind { using other = aligned_allocator<U, Align>; };
  aligned_allocator() noexcept = default;
  template <class U> aligned_allocator(const aligned_allocator<U, Align>&) noexcept {}
  // Arrays of 4 MiB and more are aligned to 2 MiB and offered to the kernel
  // as transparent huge pages (Linux, THP in "madvise" mode): the kernels
  // stream tens of per-particle and per-slot arrays at once, which with 4 KiB pages costs
  // a TLB miss per page and stream on large bodies.
  static constexpr std::size_t huge = std::size_t(4) << 20;
  static constexpr std::size_t huge_align = std::size_t(2) << 20;
  static constexpr std::size_t align_for(std::size_t bytes) noexcept {
    return bytes >= huge && huge_align > Align ? huge_align : Align;
  }
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = ::operator new(bytes, std::align_val_t{align_for(bytes)});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= huge) ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    ::operator delete(p, std::align_val_t{align_for(n * sizeof(T))});
  }
  template <class U> bool operator==(const aligned_allocator<U, Align>&) const noexcept { return true; }
};

template <class T>
using avector = std::vector<T, aligned_allocator<T>>;

}  // namespace mpsquake
