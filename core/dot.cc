#include "core/dot.h"

#include <immintrin.h>

#include <cstdint>

#include "core/simd_reduce.h"

// GCC 12's AVX-512 extract intrinsics start from _mm256_undefined_*(), which
// -Wmaybe-uninitialized reports wrongly once inlined.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace rcbench {

double DotReference(const double* a, const double* b, std::size_t n) noexcept {
  double acc = 0.0;
  for (std::size_t i = 0; i < n; ++i) acc += a[i] * b[i];
  return acc;
}

double DotReference(const float* a, const float* b, std::size_t n) noexcept {
  double acc = 0.0;
  for (std::size_t i = 0; i < n; ++i) acc += double(a[i]) * double(b[i]);
  return acc;
}

namespace {

// Every kernel: the range [1, n) from the top down in blocks, the partial block next to
// index 1 with a masked load, then + a[0] * b[0] last (see dot.h for why).

template <typename T>
T DotScalar(const T* a, const T* b, std::size_t n) noexcept {
  if (n == 0) return T(0);
  // Four independent accumulators keep several multiply-adds in flight.
  T s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t i = n;  // [1, i) remains
  while (i >= 5) {
    i -= 4;
    s0 += a[i + 3] * b[i + 3];
    s1 += a[i + 2] * b[i + 2];
    s2 += a[i + 1] * b[i + 1];
    s3 += a[i] * b[i];
  }
  while (i >= 2) {
    --i;
    s0 += a[i] * b[i];
  }
  return ((s0 + s1) + (s2 + s3)) + a[0] * b[0];
}

double DotScalarD(const double* a, const double* b, std::size_t n) noexcept {
  return DotScalar(a, b, n);
}
float DotScalarF(const float* a, const float* b, std::size_t n) noexcept {
  return DotScalar(a, b, n);
}

#define RCBENCH_AVX512 __attribute__((target("avx512f,avx512dq,avx2,fma")))
#define RCBENCH_AVX2 __attribute__((target("avx2,fma")))

// Sliding windows are misaligned, so every 64-byte load of them splits across two cache
// lines. For n >= kRealignMin this kernel instead walks from the top down with `a`
// 64-byte aligned (a peeled masked block first) and builds each window vector from two
// aligned loads with valignq, reusing one of them for the next block: two aligned
// loads per FMA, as for the aligned dot. The aligned loads of `b` may touch up to 7
// elements outside [b, b + n) but never leave the 64-byte blocks that hold b[0] and
// b[n-1], so they cannot fault; AddressSanitizer is told to ignore them.
constexpr std::size_t kRealignMin = 48;

// Blocks of 32 and 8 from the top down while i >= lo + 8. Invariant: a + i is 64-byte
// aligned and b + i - shift is 64-byte aligned. shift == 0 is the aligned dot itself (no
// permutes); otherwise each window vector is vpermt2pd(lower block, idx, upper block)
// with idx[j] = j + shift, one loop for every shift (a switch over eight shift-templated
// loops mispredicts as a sliding window's alignment changes every sample).
RCBENCH_AVX512 __attribute__((no_sanitize_address)) void RealignedBlocks(
    const double* a, const double* b, std::size_t& i, std::size_t lo, std::size_t shift,
    __m512d& s0, __m512d& s1, __m512d& s2, __m512d& s3) noexcept {
  if (shift == 0) {
    while (i >= lo + 32) {
      i -= 32;
      s0 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 24), _mm512_load_pd(b + i + 24), s0);
      s1 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 16), _mm512_load_pd(b + i + 16), s1);
      s2 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 8), _mm512_load_pd(b + i + 8), s2);
      s3 = _mm512_fmadd_pd(_mm512_load_pd(a + i), _mm512_load_pd(b + i), s3);
    }
    while (i >= lo + 8) {
      i -= 8;
      s0 = _mm512_fmadd_pd(_mm512_load_pd(a + i), _mm512_load_pd(b + i), s0);
    }
    return;
  }
  const __m512i idx = _mm512_add_epi64(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7),
                                       _mm512_set1_epi64(static_cast<long long>(shift)));
  const double* bb = b - shift;
  __m512d hi = _mm512_load_pd(bb + i);
  while (i >= lo + 32) {
    i -= 32;
    const __m512d l3 = _mm512_load_pd(bb + i + 24), l2 = _mm512_load_pd(bb + i + 16);
    const __m512d l1 = _mm512_load_pd(bb + i + 8), l0 = _mm512_load_pd(bb + i);
    s0 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 24), _mm512_permutex2var_pd(l3, idx, hi), s0);
    s1 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 16), _mm512_permutex2var_pd(l2, idx, l3), s1);
    s2 = _mm512_fmadd_pd(_mm512_load_pd(a + i + 8), _mm512_permutex2var_pd(l1, idx, l2), s2);
    s3 = _mm512_fmadd_pd(_mm512_load_pd(a + i), _mm512_permutex2var_pd(l0, idx, l1), s3);
    hi = l0;
  }
  while (i >= lo + 8) {
    i -= 8;
    const __m512d l0 = _mm512_load_pd(bb + i);
    s0 = _mm512_fmadd_pd(_mm512_load_pd(a + i), _mm512_permutex2var_pd(l0, idx, hi), s0);
    hi = l0;
  }
}

RCBENCH_AVX512 double DotAvx512Realigned(const double* a, const double* b, std::size_t n) noexcept {
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  // Top partial block [top, n) so that a + top is 64-byte aligned.
  const std::size_t amis = (reinterpret_cast<std::uintptr_t>(a) / sizeof(double)) % 8;
  std::size_t i = n - (amis + n) % 8;
  if (i < n) {
    const __mmask8 m = static_cast<__mmask8>((1u << (n - i)) - 1);
    s1 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(m, a + i), _mm512_maskz_loadu_pd(m, b + i), s1);
  }
  const std::size_t bmis = (reinterpret_cast<std::uintptr_t>(b + i) / sizeof(double)) % 8;
  RealignedBlocks(a, b, i, 1, bmis, s0, s1, s2, s3);
  if (i >= 2) {  // [1, i), fewer than 8
    const __mmask8 m = static_cast<__mmask8>((1u << (i - 1)) - 1);
    s3 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(m, a + 1), _mm512_maskz_loadu_pd(m, b + 1), s3);
  }
  return internal::ReduceAdd4(s0, s1, s2, s3) + a[0] * b[0];
}

RCBENCH_AVX512 double DotAvx512D(const double* a, const double* b, std::size_t n) noexcept {
  if (n == 0) return 0.0;
  if (n >= kRealignMin && (reinterpret_cast<std::uintptr_t>(a) % sizeof(double)) == 0 &&
      (reinterpret_cast<std::uintptr_t>(b) % sizeof(double)) == 0)
    return DotAvx512Realigned(a, b, n);
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = n;
  while (i >= 33) {
    i -= 32;
    s0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 24), _mm512_loadu_pd(b + i + 24), s0);
    s1 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 16), _mm512_loadu_pd(b + i + 16), s1);
    s2 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 8), _mm512_loadu_pd(b + i + 8), s2);
    s3 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s3);
  }
  if (i >= 9) {
    i -= 8;
    s0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s0);
  }
  if (i >= 9) {
    i -= 8;
    s1 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s1);
  }
  if (i >= 9) {
    i -= 8;
    s2 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s2);
  }
  if (i >= 2) {
    const __mmask8 m = static_cast<__mmask8>((1u << (i - 1)) - 1);
    s3 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(m, a + 1), _mm512_maskz_loadu_pd(m, b + 1), s3);
  }
  return internal::ReduceAdd4(s0, s1, s2, s3) + a[0] * b[0];
}

RCBENCH_AVX512 float DotAvx512F(const float* a, const float* b, std::size_t n) noexcept {
  if (n == 0) return 0.0f;
  __m512 s0 = _mm512_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = n;
  while (i >= 65) {
    i -= 64;
    s0 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i + 48), _mm512_loadu_ps(b + i + 48), s0);
    s1 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i + 32), _mm512_loadu_ps(b + i + 32), s1);
    s2 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i + 16), _mm512_loadu_ps(b + i + 16), s2);
    s3 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i), s3);
  }
  if (i >= 17) {
    i -= 16;
    s0 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i), s0);
  }
  if (i >= 17) {
    i -= 16;
    s1 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i), s1);
  }
  if (i >= 17) {
    i -= 16;
    s2 = _mm512_fmadd_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i), s2);
  }
  if (i >= 2) {
    const __mmask16 m = static_cast<__mmask16>((1u << (i - 1)) - 1);
    s3 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(m, a + 1), _mm512_maskz_loadu_ps(m, b + 1), s3);
  }
  const __m512 s = _mm512_add_ps(_mm512_add_ps(s0, s1), _mm512_add_ps(s2, s3));
  const __m256 q =
      _mm256_add_ps(_mm512_castps512_ps256(s),
                    _mm256_castsi256_ps(_mm512_extracti64x4_epi64(_mm512_castps_si512(s), 1)));
  __m128 h = _mm_add_ps(_mm256_castps256_ps128(q), _mm256_extractf128_ps(q, 1));
  h = _mm_add_ps(h, _mm_movehl_ps(h, h));
  h = _mm_add_ss(h, _mm_movehdup_ps(h));
  return _mm_cvtss_f32(h) + a[0] * b[0];
}

// Lane masks for AVX2 masked loads: kMask + 8 - r has its first r lanes set.
alignas(32) constexpr int kMask32[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};

// From this length the AVX2 kernels peel a masked top block so that the blocks below
// it start 32-byte aligned in `a` (and in `b` when it shares a's alignment, as the
// aligned dot does). Anchored at n instead, a length that is not a multiple of the
// vector split loads across cache lines: on Zen 3 a 1002-tap dot of two 64-byte-aligned
// buffers ran 150 ns against 80 ns at 1000 or 1004 taps, and 80 ns with the peel. The
// summation order then depends on a's address mod 32 bytes (as the AVX-512 kernel's
// depends on it mod 64): callers that need the same result from two buffers keep `a` at
// the same alignment (AlignedFir and FloatFirFilter store their taps on cache lines).
constexpr std::size_t kAvx2PeelMin = 32;

RCBENCH_AVX2 double DotAvx2D(const double* a, const double* b, std::size_t n) noexcept {
  if (n == 0) return 0.0;
  __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = n;
  if (n >= kAvx2PeelMin) {
    const std::size_t r = ((reinterpret_cast<std::uintptr_t>(a) / sizeof(double)) + n) % 4;
    if (r != 0) {
      i = n - r;
      const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMask32 + 8 - 2 * r));
      s1 = _mm256_fmadd_pd(_mm256_maskload_pd(a + i, m), _mm256_maskload_pd(b + i, m), s1);
    }
  }
  while (i >= 17) {
    i -= 16;
    s0 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i + 12), _mm256_loadu_pd(b + i + 12), s0);
    s1 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i + 8), _mm256_loadu_pd(b + i + 8), s1);
    s2 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i + 4), _mm256_loadu_pd(b + i + 4), s2);
    s3 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i), s3);
  }
  if (i >= 5) {
    i -= 4;
    s0 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i), s0);
  }
  if (i >= 5) {
    i -= 4;
    s1 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i), s1);
  }
  if (i >= 5) {
    i -= 4;
    s2 = _mm256_fmadd_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i), s2);
  }
  if (i >= 2) {
    // 64-bit lanes: two 32-bit mask words per lane.
    const __m256i m =
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMask32 + 8 - 2 * (i - 1)));
    s3 = _mm256_fmadd_pd(_mm256_maskload_pd(a + 1, m), _mm256_maskload_pd(b + 1, m), s3);
  }
  const __m256d s = _mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3));
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1));
  const double v = _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
  return v + a[0] * b[0];
}

RCBENCH_AVX2 float DotAvx2F(const float* a, const float* b, std::size_t n) noexcept {
  if (n == 0) return 0.0f;
  __m256 s0 = _mm256_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = n;
  if (n >= 2 * kAvx2PeelMin) {
    const std::size_t r = ((reinterpret_cast<std::uintptr_t>(a) / sizeof(float)) + n) % 8;
    if (r != 0) {
      i = n - r;
      const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMask32 + 8 - r));
      s1 = _mm256_fmadd_ps(_mm256_maskload_ps(a + i, m), _mm256_maskload_ps(b + i, m), s1);
    }
  }
  while (i >= 33) {
    i -= 32;
    s0 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i + 24), _mm256_loadu_ps(b + i + 24), s0);
    s1 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i + 16), _mm256_loadu_ps(b + i + 16), s1);
    s2 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i + 8), _mm256_loadu_ps(b + i + 8), s2);
    s3 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i), s3);
  }
  if (i >= 9) {
    i -= 8;
    s0 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i), s0);
  }
  if (i >= 9) {
    i -= 8;
    s1 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i), s1);
  }
  if (i >= 9) {
    i -= 8;
    s2 = _mm256_fmadd_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i), s2);
  }
  if (i >= 2) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMask32 + 8 - (i - 1)));
    s3 = _mm256_fmadd_ps(_mm256_maskload_ps(a + 1, m), _mm256_maskload_ps(b + 1, m), s3);
  }
  const __m256 s = _mm256_add_ps(_mm256_add_ps(s0, s1), _mm256_add_ps(s2, s3));
  __m128 h = _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps(s, 1));
  h = _mm_add_ps(h, _mm_movehl_ps(h, h));
  h = _mm_add_ss(h, _mm_movehdup_ps(h));
  return _mm_cvtss_f32(h) + a[0] * b[0];
}

#undef RCBENCH_AVX512
#undef RCBENCH_AVX2

double DotResolveD(const double* a, const double* b, std::size_t n) noexcept {
  const DotFn f = DotKernel(ActiveIsa());
  internal::g_dot.store(f, std::memory_order_relaxed);
  return f(a, b, n);
}

float DotResolveF(const float* a, const float* b, std::size_t n) noexcept {
  const DotFnF f = DotKernelF(ActiveIsa());
  internal::g_dot_f.store(f, std::memory_order_relaxed);
  return f(a, b, n);
}

}  // namespace

namespace internal {
constinit std::atomic<DotFn> g_dot{&DotResolveD};
constinit std::atomic<DotFnF> g_dot_f{&DotResolveF};
}  // namespace internal

DotFn DotKernel(Isa isa) noexcept {
  if (!IsaSupported(isa)) return &DotScalarD;
  switch (isa) {
    case Isa::kAvx512:
      return &DotAvx512D;
    case Isa::kAvx2:
      return &DotAvx2D;
    case Isa::kScalar:
      break;
  }
  return &DotScalarD;
}

DotFnF DotKernelF(Isa isa) noexcept {
  if (!IsaSupported(isa)) return &DotScalarF;
  switch (isa) {
    case Isa::kAvx512:
      return &DotAvx512F;
    case Isa::kAvx2:
      return &DotAvx2F;
    case Isa::kScalar:
      break;
  }
  return &DotScalarF;
}

}  // namespace rcbench
