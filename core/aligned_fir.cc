#include "core/aligned_fir.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>

#include "core/dot.h"
#include "core/simd_dispatch.h"
#include "core/simd_reduce.h"

// GCC 12's AVX-512 reduce/extract intrinsics start from _mm256_undefined_*(), which
// -Wmaybe-uninitialized reports wrongly once inlined.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace rcbench {

void AlignedDoubles::Free::operator()(double* p) const noexcept { std::free(p); }

AlignedDoubles::AlignedDoubles(std::size_t n) : n_(n) {
  const std::size_t bytes = ((std::max<std::size_t>(n, 1) * sizeof(double) + 63) / 64) * 64;
  p_.reset(static_cast<double*>(std::aligned_alloc(64, bytes)));
  if (!p_) throw std::bad_alloc();
  std::fill(p_.get(), p_.get() + bytes / sizeof(double), 0.0);
}

AlignedDoubles::AlignedDoubles(const AlignedDoubles& o) : AlignedDoubles(o.n_) {
  std::copy(o.data(), o.data() + o.n_, data());
}

AlignedDoubles& AlignedDoubles::operator=(const AlignedDoubles& o) {
  if (this != &o) *this = AlignedDoubles(o);
  return *this;
}

namespace {

constexpr std::size_t kLanes = 8;  // doubles per 64-byte block

std::size_t RoundUp8(std::size_t n) { return (n + kLanes - 1) / kLanes * kLanes; }

#define RCBENCH_AVX512 __attribute__((target("avx512f,avx512dq,avx2,fma")))

RCBENCH_AVX512 inline void PushBlocks(double* window, std::size_t pos, std::size_t capacity,
                                      double x) noexcept {
  const std::size_t blk = pos & ~(kLanes - 1);
  const __mmask8 lane = static_cast<__mmask8>(1u << (pos & (kLanes - 1)));
  const __m512d v = _mm512_set1_pd(x);
  double* a = window + blk;
  double* b = window + blk + capacity;  // capacity is a multiple of 8: same lane
  _mm512_store_pd(a, _mm512_mask_mov_pd(_mm512_load_pd(a), lane, v));
  _mm512_store_pd(b, _mm512_mask_mov_pd(_mm512_load_pd(b), lane, v));
}

// Block t of the window (lane j = the sample 8t + j - m places older than the newest
// sample in memory, at lane m of block 0) times the matching taps, from the oldest block
// down to block 0, whose lanes below m are masked, as are lanes past the oldest one used
// in the top block. TapBlock(t) returns the
// taps of block t; it is called with t descending, which the permuted layout relies on.
template <typename TapBlock>
RCBENCH_AVX512 inline double WindowSum(const double* base, std::size_t m, std::size_t taps,
                                       TapBlock& tap_block) noexcept {
  const std::size_t nb = (m + taps + kLanes - 1) / kLanes;     // blocks touched
  const std::size_t top_lanes = m + taps - kLanes * (nb - 1);  // 1..8
  const __mmask8 top_mask = static_cast<__mmask8>((1u << top_lanes) - 1);
  const __mmask8 low_mask = static_cast<__mmask8>(0xFFu << m);
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  if (nb == 1)
    return internal::ReduceAdd4(_mm512_maskz_mul_pd(static_cast<__mmask8>(top_mask & low_mask),
                                                    tap_block(0), _mm512_load_pd(base)),
                                s1, s2, s3);
  std::size_t t = nb - 1;
  s3 = _mm512_maskz_mul_pd(top_mask, tap_block(t), _mm512_load_pd(base + kLanes * t));
  while (t >= 5) {  // blocks t-1 .. t-4, all >= 1
    t -= 4;
    s0 = _mm512_fmadd_pd(tap_block(t + 3), _mm512_load_pd(base + kLanes * (t + 3)), s0);
    s1 = _mm512_fmadd_pd(tap_block(t + 2), _mm512_load_pd(base + kLanes * (t + 2)), s1);
    s2 = _mm512_fmadd_pd(tap_block(t + 1), _mm512_load_pd(base + kLanes * (t + 1)), s2);
    s3 = _mm512_fmadd_pd(tap_block(t), _mm512_load_pd(base + kLanes * t), s3);
  }
  while (t >= 2) {
    --t;
    s0 = _mm512_fmadd_pd(tap_block(t), _mm512_load_pd(base + kLanes * t), s0);
  }
  s1 = _mm512_mask3_fmadd_pd(tap_block(0), _mm512_load_pd(base), s1, low_mask);
  return internal::ReduceAdd4(s0, s1, s2, s3);
}

// Taps of window block t (lanes j = taps[8t + j - m]) from a tap copy (see SumWindow).
struct PhaseCopyTaps {
  const double* h;  // h[8t + j] = taps[8t + j - m]
  RCBENCH_AVX512 __m512d operator()(std::size_t t) const noexcept {
    return _mm512_load_pd(h + kLanes * t);
  }
};
// taps[8t + j - m] = padded[8t + 8 + j - r]: lanes j + 8 - r of the aligned pair (padded
// block t, padded block t + 1); called with t descending, the upper block is reused.
struct PermutedTaps {
  const double* padded;
  __m512i idx;
  __m512d upper;
  RCBENCH_AVX512 __m512d operator()(std::size_t t) noexcept {
    const __m512d lower = _mm512_load_pd(padded + kLanes * t);
    const __m512d v = _mm512_permutex2var_pd(lower, idx, upper);
    upper = lower;
    return v;
  }
};

// sum_{k < n} taps[k] window[pos + k], n >= 1. Phase m = pos mod 8 uses copy c = m / g
// (g = 8 / copies), which holds the taps at offset 8 + c g, so the window's block t needs
// lanes j - r of the copy's block t + 1, r = m mod g: an aligned load when r = 0, else
// one permute of the aligned pair (blocks t, t + 1).
template <std::size_t kGroup>
RCBENCH_AVX512 inline double SumWindow(const double* window, std::size_t pos, std::size_t n,
                                       const double* copies, std::size_t stride) noexcept {
  const std::size_t m = pos & (kLanes - 1);
  const std::size_t r = m % kGroup;
  const double* copy = copies + (m / kGroup) * stride;
  const double* base = window + pos - m;
  if (kGroup == 1 || r == 0) {
    PhaseCopyTaps tap_block{copy + kLanes};
    return WindowSum(base, m, n, tap_block);
  }
  const __m512i idx = _mm512_add_epi64(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7),
                                       _mm512_set1_epi64(static_cast<long long>(kLanes - r)));
  const std::size_t nb = (m + n + kLanes - 1) / kLanes;
  PermutedTaps tap_block{copy, idx, _mm512_load_pd(copy + kLanes * nb)};
  return WindowSum(base, m, n, tap_block);
}

}  // namespace

struct AlignedFir::Kernels {
  static void PushPlain(AlignedFir& f, double x) noexcept {
    // The previous newest sample goes to memory; x waits in pending_ (see the header).
    f.pos_ = (f.pos_ == 0 ? f.capacity_ : f.pos_) - 1;
    f.window_.data()[f.pos_] = f.pending_;
    f.window_.data()[f.pos_ + f.capacity_] = f.pending_;
    f.pending_ = x;
  }
  static double OutputPlain(const AlignedFir& f) noexcept {
    const std::size_t n = f.taps_.size() - 1;
    const double past = n == 0 ? 0.0 : Dot(f.taps_.data() + 1, f.window_.data() + f.pos_, n);
    return past + f.taps_[0] * f.pending_;
  }
  static double StepPlain(AlignedFir& f, double x) noexcept {
    PushPlain(f, x);
    return OutputPlain(f);
  }

  RCBENCH_AVX512 static inline void PushVector(AlignedFir& f, double x) noexcept {
    f.pos_ = (f.pos_ == 0 ? f.capacity_ : f.pos_) - 1;
    PushBlocks(f.window_.data(), f.pos_, f.capacity_, f.pending_);
    f.pending_ = x;
  }
  template <std::size_t kGroup>
  RCBENCH_AVX512 static inline double Sum(const AlignedFir& f) noexcept {
    return SumWindow<kGroup>(f.window_.data(), f.pos_, f.taps_.size() - 1, f.phased_.data(),
                             f.stride_);
  }
  RCBENCH_AVX512 static void PushAvx512(AlignedFir& f, double x) noexcept { PushVector(f, x); }
  template <std::size_t kGroup>
  RCBENCH_AVX512 static double OutputAvx512(const AlignedFir& f) noexcept {
    return Sum<kGroup>(f) + f.taps_[0] * f.pending_;
  }
  template <std::size_t kGroup>
  RCBENCH_AVX512 static double StepAvx512(AlignedFir& f, double x) noexcept {
    PushVector(f, x);
    return Sum<kGroup>(f) + f.taps_[0] * x;
  }
  template <std::size_t kGroup>
  static void Select(AlignedFir& f) noexcept {
    f.output_ = &OutputAvx512<kGroup>;
    f.step_ = &StepAvx512<kGroup>;
  }
};

#undef RCBENCH_AVX512

namespace {
// Doubles per tap copy for n = taps - 1: 8 leading zeros, h[1..] shifted by up to 7, and
// zeros up to one block past the last block a sum reads (block (n + 14) / 8 + 1).
std::size_t CopyStride(std::size_t n) { return kLanes * ((n + 2 * kLanes - 2) / kLanes + 2); }
}  // namespace

std::size_t AlignedFir::AutoPhaseCopies(std::size_t taps, std::size_t budget_bytes) noexcept {
  const std::size_t bytes = CopyStride(taps > 0 ? taps - 1 : 0) * sizeof(double);
  std::size_t copies = kLanes;
  while (copies > 1 && copies * bytes > budget_bytes) copies /= 2;
  return copies;
}

AlignedFir::AlignedFir(std::span<const double> taps, std::size_t phase_copies)
    : push_(&Kernels::PushPlain),
      output_(&Kernels::OutputPlain),
      step_(&Kernels::StepPlain),
      taps_(taps.begin(), taps.end()),
      capacity_(RoundUp8(std::max<std::size_t>(taps.size(), 2) - 1)),
      vector_path_(ActiveIsa() == Isa::kAvx512 && taps.size() >= 2) {
  if (taps_.empty()) throw std::invalid_argument("AlignedFir: taps is empty (need >= 1)");
  if (phase_copies != 0 && phase_copies != 1 && phase_copies != 2 && phase_copies != 4 &&
      phase_copies != 8)
    throw std::invalid_argument("AlignedFir: phase_copies = " + std::to_string(phase_copies) +
                                ", allowed 0 (auto), 1, 2, 4, 8");
  const std::size_t n = taps_.size() - 1;  // taps h[1..] over the samples in memory
  window_ = AlignedDoubles(2 * capacity_ + kLanes);
  stride_ = CopyStride(n);
  copies_ = phase_copies == 0 ? AutoPhaseCopies(taps_.size()) : phase_copies;
  if (!vector_path_) return;
  const std::size_t group = kLanes / copies_;
  phased_ = AlignedDoubles(copies_ * stride_);
  for (std::size_t c = 0; c < copies_; ++c)
    std::copy(taps_.begin() + 1, taps_.end(), phased_.data() + c * stride_ + kLanes + c * group);
  push_ = &Kernels::PushAvx512;
  switch (group) {
    case 1:
      Kernels::Select<1>(*this);
      break;
    case 2:
      Kernels::Select<2>(*this);
      break;
    case 4:
      Kernels::Select<4>(*this);
      break;
    default:
      Kernels::Select<8>(*this);
      break;
  }
}

void AlignedFir::Reset() noexcept {
  std::fill(window_.data(), window_.data() + window_.size(), 0.0);
  pos_ = 0;
  pending_ = 0.0;
}

}  // namespace rcbench
