#include "core/cache_aligned.h"

#include <catch2/catch.hpp>
#include <cstdint>

namespace rcbench {
namespace {

bool OnCacheLine(const double* p) { return std::uintptr_t(p) % kCacheLineBytes == 0; }

TEST_CASE("CacheAlignedVector starts on a cache line at every size, after growth too") {
  // Sizes around glibc's mmap threshold (128 KiB) and below one line.
  for (std::size_t n : {1u, 3u, 7u, 8u, 9u, 257u, 4097u, 16385u, 65537u}) {
    CAPTURE(n);
    CacheAlignedVector v(n, 1.0);
    CHECK(OnCacheLine(v.data()));
    v.resize(3 * n + 5, 2.0);
    CHECK(OnCacheLine(v.data()));
    CHECK(v[n - 1] == 1.0);
    CHECK(v.back() == 2.0);
    CacheAlignedVector copy = v;
    CHECK(OnCacheLine(copy.data()));
    CHECK(copy == v);
  }
}

}  // namespace
}  // namespace rcbench
