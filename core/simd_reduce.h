// Horizontal sum of one, or of the four, AVX-512 accumulators of a dot-product kernel, shared by
// core/dot.cc and core/aligned_fir.cc (only for translation units that compile AVX-512
// code under __attribute__((target)); it is itself so attributed).
#pragma once

#include <immintrin.h>

namespace rcbench::internal {

#define RCBENCH_REDUCE_AVX512 __attribute__((target("avx512f,avx512dq,avx2,fma")))

RCBENCH_REDUCE_AVX512 inline double ReduceAdd(__m512d s) noexcept {
  const __m256d q =
      _mm256_add_pd(_mm512_castpd512_pd256(s),
                    _mm256_castsi256_pd(_mm512_extracti64x4_epi64(_mm512_castpd_si512(s), 1)));
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(q), _mm256_extractf128_pd(q, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
}

RCBENCH_REDUCE_AVX512 inline double ReduceAdd4(__m512d s0, __m512d s1, __m512d s2,
                                               __m512d s3) noexcept {
  return ReduceAdd(_mm512_add_pd(_mm512_add_pd(s0, s1), _mm512_add_pd(s2, s3)));
}

#undef RCBENCH_REDUCE_AVX512

}  // namespace rcbench::internal
