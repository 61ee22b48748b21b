// std::vector storage that starts on a 64-byte cache line. glibc's malloc returns 16-byte
// aligned blocks (large ones at 16 past a page), so every 64-byte vector load or store of
// a std::vector<double> straddles two cache lines; kernels that stream whole vectors
// over their buffers (core/partitioned_fir.h) keep them in CacheAlignedVector instead.
//   CacheAlignedVector v(n, 0.0);   // v.data() % 64 == 0 for n > 0
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace rcbench {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    // std::aligned_alloc wants a size that is a multiple of the alignment.
    const std::size_t bytes =
        (n * sizeof(T) + kCacheLineBytes - 1) / kCacheLineBytes * kCacheLineBytes;
    void* p = std::aligned_alloc(kCacheLineBytes, bytes ? bytes : kCacheLineBytes);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const noexcept {
    return true;
  }
};

using CacheAlignedVector = std::vector<double, CacheAlignedAllocator<double>>;
using CacheAlignedFloats = std::vector<float, CacheAlignedAllocator<float>>;

}  // namespace rcbench
