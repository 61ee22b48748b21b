#include "testing/alloc_counter.h"

#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define RCBENCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RCBENCH_ASAN 1
#endif
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
}

namespace rcbench::testing {
std::size_t AllocationsSoFar() noexcept { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace rcbench::testing

#ifdef RCBENCH_ASAN
// Under AddressSanitizer, replacing operator new fights the sanitizer's own allocator
// (alloc-dealloc mismatches); its allocation hook counts every heap allocation instead
// (new and malloc alike), which is a stricter count.
// Declared here: GCC's sanitizer headers do not ship allocator_interface.h, but both
// runtimes (libasan of GCC and clang) export this function.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void CountAllocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void IgnoreFree(const volatile void*) {}
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace
#else
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif
