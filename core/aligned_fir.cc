#include "core/aligned_fir.h"

#include <immintrin.h>
#include <unistd.h>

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
// The plain path's tap copies (AVX2: one per 32-byte alignment of the window), from
// this many past taps (below it the copy's varying peel costs more than the split
// loads: Zen 3, 64 / 128 taps 11.6 / 17.3 ns with copies against 10.2 / 16.1 without;
// 250 taps 27.7 against 29.6, 500 taps 47.2 against 55.2).
constexpr std::size_t kPlainPhases = 4, kPlainPhasedMinTaps = 192;

// This processor's L1D (glibc's cpuid reading); 32 KiB, the smallest of the x86-64
// processors this targets, when it is not known.
std::size_t L1DataCacheBytes() noexcept {
  static const std::size_t bytes = [] {
    const long b = sysconf(_SC_LEVEL1_DCACHE_SIZE);
    return b > 0 ? static_cast<std::size_t>(b) : std::size_t{32 * 1024};
  }();
  return bytes;
}

std::size_t RoundUp8(std::size_t n) { return (n + kLanes - 1) / kLanes * kLanes; }

#define RCBENCH_AVX512 __attribute__((target("avx512f,avx512dq,avx2,fma")))

// Writes x at pos and pos + capacity; returns the new block holding pos, so that the sum
// can take it from the register instead of reloading what was just stored.
RCBENCH_AVX512 inline __m512d PushBlocks(double* window, std::size_t pos, std::size_t capacity,
                                         double x) noexcept {
  const std::size_t blk = pos & ~(kLanes - 1);
  const __mmask8 lane = static_cast<__mmask8>(1u << (pos & (kLanes - 1)));
  const __m512d v = _mm512_set1_pd(x);
  double* a = window + blk;
  double* b = window + blk + capacity;  // capacity is a multiple of 8: same lane
  const __m512d first = _mm512_mask_mov_pd(_mm512_load_pd(a), lane, v);
  _mm512_store_pd(a, first);
  _mm512_store_pd(b, _mm512_mask_mov_pd(_mm512_load_pd(b), lane, v));
  return first;
}

// Block t of the window (lane j = the sample 8t + j - m places older than the newest
// sample in memory, at lane m of block 0) times the matching taps, from the oldest block
// down to block 0, whose lanes below m are masked, as are lanes past the oldest one used
// in the top block. TapBlock(t) returns the
// taps of block t; it is called with t descending, which the permuted layout relies on.
template <typename TapBlock>
RCBENCH_AVX512 inline double WindowSum(const double* base, __m512d first, std::size_t m,
                                       std::size_t taps, TapBlock& tap_block) noexcept {
  const std::size_t nb = (m + taps + kLanes - 1) / kLanes;     // blocks touched
  const std::size_t top_lanes = m + taps - kLanes * (nb - 1);  // 1..8
  const __mmask8 top_mask = static_cast<__mmask8>((1u << top_lanes) - 1);
  const __mmask8 low_mask = static_cast<__mmask8>(0xFFu << m);
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  if (nb == 1)
    return internal::ReduceAdd4(
        _mm512_maskz_mul_pd(static_cast<__mmask8>(top_mask & low_mask), tap_block(0), first), s1,
        s2, s3);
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
  s1 = _mm512_mask3_fmadd_pd(tap_block(0), first, s1, low_mask);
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
// one permute of the aligned pair (blocks t, t + 1). kGroup = 0: g = 1 << group_log2, known
// only at run time.
template <std::size_t kGroup>
RCBENCH_AVX512 inline double SumWindow(const double* window, __m512d first, std::size_t pos,
                                       std::size_t n, const double* copies, std::size_t stride,
                                       unsigned group_log2 = 0) noexcept {
  const std::size_t m = pos & (kLanes - 1);
  const std::size_t r = kGroup ? m % kGroup : m & ((std::size_t{1} << group_log2) - 1);
  const double* copy = copies + (kGroup ? m / kGroup : m >> group_log2) * stride;
  const double* base = window + pos - m;
  if (kGroup == 1 || r == 0) {
    PhaseCopyTaps tap_block{copy + kLanes};
    return WindowSum(base, first, m, n, tap_block);
  }
  const __m512i idx = _mm512_add_epi64(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7),
                                       _mm512_set1_epi64(static_cast<long long>(kLanes - r)));
  const std::size_t nb = (m + n + kLanes - 1) / kLanes;
  PermutedTaps tap_block{copy, idx, _mm512_load_pd(copy + kLanes * nb)};
  return WindowSum(base, first, m, n, tap_block);
}

// Folded sum over exactly symmetric taps (see the header): sum_{j < half} f[j] (w[pos + j]
// + w[pos + m - 1 - j]) with f from a tap copy (TapBlock, t descending as above). The
// forward lanes are block t of the aligned window as in WindowSum; their partners run
// backwards from q = pos + ph + m - 1 and are gathered from the aligned pair (lower,
// upper) around q - 8t by one permute that reverses and shifts: lane i takes element
// 8 + r - i of (lower, upper), r = q mod 8. Each block loads one new aligned window block
// going up; the lower block is the previous upper one. Masked lanes as in WindowSum.
template <typename TapBlock>
RCBENCH_AVX512 inline double FoldedSum(const double* window, __m512d first, std::size_t pos,
                                       std::size_t m, std::size_t half,
                                       TapBlock& tap_block) noexcept {
  const std::size_t ph = pos & (kLanes - 1);
  const double* base = window + pos - ph;
  const std::size_t q = pos + ph + m - 1;
  const std::size_t r = q & (kLanes - 1);
  const double* back = window + (q - r);  // upper block of t = 0; block t's is back - 8t
  const __m512i idx = _mm512_sub_epi64(_mm512_set1_epi64(static_cast<long long>(kLanes + r)),
                                       _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7));
  const std::size_t nb = (ph + half + kLanes - 1) / kLanes;
  const std::size_t top_lanes = ph + half - kLanes * (nb - 1);  // 1..8
  const __mmask8 top_mask = static_cast<__mmask8>((1u << top_lanes) - 1);
  const __mmask8 low_mask = static_cast<__mmask8>(0xFFu << ph);
  std::size_t t = nb - 1;
  __m512d lower = _mm512_load_pd(back - kLanes * t - kLanes);
  __m512d upper = _mm512_load_pd(back - kLanes * t);
  // Forward block blk plus its reversed partners; step_down: (lower, upper) of block blk
  // from block blk + 1's.
  auto pair = [&](std::size_t blk) RCBENCH_AVX512 {
    return _mm512_add_pd(blk == 0 ? first : _mm512_load_pd(base + kLanes * blk),
                         _mm512_permutex2var_pd(lower, idx, upper));
  };
  auto step_down = [&](std::size_t blk) RCBENCH_AVX512 {
    lower = upper;
    upper = _mm512_load_pd(back - kLanes * blk);
    // Keep it in a register: vpermt2pd overwrites a source, and GCC 12 would otherwise
    // load every partner block twice (once per pair), which costs the fold its gain.
    __asm__("" : "+v"(upper));
  };
  if (nb == 1)
    return internal::ReduceAdd(
        _mm512_maskz_mul_pd(static_cast<__mmask8>(top_mask & low_mask), tap_block(0), pair(0)));
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0;
  __m512d s3 = _mm512_maskz_mul_pd(top_mask, tap_block(t), pair(t));
  while (t >= 5) {  // blocks t-1 .. t-4, all >= 1
    step_down(t - 1);
    s0 = _mm512_fmadd_pd(tap_block(t - 1), pair(t - 1), s0);
    step_down(t - 2);
    s1 = _mm512_fmadd_pd(tap_block(t - 2), pair(t - 2), s1);
    step_down(t - 3);
    s2 = _mm512_fmadd_pd(tap_block(t - 3), pair(t - 3), s2);
    step_down(t - 4);
    s3 = _mm512_fmadd_pd(tap_block(t - 4), pair(t - 4), s3);
    t -= 4;
  }
  while (t >= 2) {
    --t;
    step_down(t);
    s0 = _mm512_fmadd_pd(tap_block(t), pair(t), s0);
  }
  step_down(0);
  s3 = _mm512_mask3_fmadd_pd(tap_block(0), pair(0), s3, low_mask);
  return internal::ReduceAdd4(s0, s1, s2, s3);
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
  // Plain path with kPlainPhases copies of h[1..], copy c starting c doubles past a
  // 64-byte boundary: the copy for pos_ mod 4 shares the window's 32-byte alignment, so
  // none of the dispatched Dot()'s loads split a cache line (AVX2: 4 lanes).
  static double OutputPlainPhased(const AlignedFir& f) noexcept {
    const std::size_t n = f.taps_.size() - 1;
    const double* h = f.phased_.data() + (f.pos_ % kPlainPhases) * (f.stride_ + 1);
    return Dot(h, f.window_.data() + f.pos_, n) + f.taps_[0] * f.pending_;
  }
  static double StepPlainPhased(AlignedFir& f, double x) noexcept {
    PushPlain(f, x);
    return OutputPlainPhased(f);
  }
  // FeedbackStep through the selected output_ and push_ (plain, short and folded).
  static double FeedbackIndirect(AlignedFir& f, double e) noexcept {
    const double s = f.output_(f);
    f.push_(f, e + s);
    return s;
  }

  // The fields a step reads, loaded once before its stores: the intrinsics' vector stores
  // may alias anything, so a field read after them would be reloaded, and a reload of
  // pos_ (just stored) waits for store forwarding on the path to every load of the sum.
  struct View {
    double* window;
    const double* copies;
    std::size_t pos, n, capacity, stride, half;
    double h0, pending;
  };
  static inline View Load(const AlignedFir& f) noexcept {
    return {const_cast<double*>(f.window_.data()),
            f.phased_.data(),
            f.pos_,
            f.taps_.size() - 1,
            f.capacity_,
            f.stride_,
            f.half_,
            f.taps_[0],
            f.pending_};
  }
  // Moves the view to the next position and writes the pending sample there; returns
  // the window block holding it (see PushBlocks). x becomes the pending sample.
  RCBENCH_AVX512 static inline __m512d PushVector(AlignedFir& f, View& v, double x) noexcept {
    v.pos = (v.pos == 0 ? v.capacity : v.pos) - 1;
    f.pos_ = v.pos;
    const __m512d first = PushBlocks(v.window, v.pos, v.capacity, v.pending);
    f.pending_ = x;
    return first;
  }
  RCBENCH_AVX512 static inline __m512d FirstBlock(const View& v) noexcept {
    return _mm512_load_pd(v.window + (v.pos & ~(kLanes - 1)));
  }
  template <std::size_t kGroup>
  RCBENCH_AVX512 static inline double Sum(const View& v, __m512d first,
                                          unsigned group_log2 = 0) noexcept {
    return SumWindow<kGroup>(v.window, first, v.pos, v.n, v.copies, v.stride, group_log2);
  }
  RCBENCH_AVX512 static void PushAvx512(AlignedFir& f, double x) noexcept {
    View v = Load(f);
    static_cast<void>(PushVector(f, v, x));
  }
  // Short layout (taps <= kShortTaps): the window is kVectors registers' worth at
  // window_[0..8 kVectors), lane j = x[n-1-j] (pos_ stays 0), shifted one lane per Push()
  // by valignq and stored back whole, so the next load is forwarded from that store. The
  // top vector's lanes past the taps are masked (they hold older samples).
  template <std::size_t kVectors>
  RCBENCH_AVX512 static void PushShort(AlignedFir& f, double x) noexcept {
    double* w = f.window_.data();
    const __m512i lo = _mm512_load_si512(w);
    if constexpr (kVectors == 2)
      _mm512_store_si512(w + kLanes, _mm512_alignr_epi64(_mm512_load_si512(w + kLanes), lo, 7));
    _mm512_store_si512(w,
                       _mm512_alignr_epi64(lo, _mm512_castpd_si512(_mm512_set1_pd(f.pending_)), 7));
    f.pending_ = x;
  }
  template <std::size_t kVectors>
  RCBENCH_AVX512 static inline double SumShort(const AlignedFir& f) noexcept {
    const double* w = f.window_.data();
    const double* h = f.phased_.data();
    const std::size_t top_lanes = f.taps_.size() - 1 - kLanes * (kVectors - 1);  // 1..8
    const __mmask8 top = static_cast<__mmask8>((1u << top_lanes) - 1);
    if constexpr (kVectors == 1)
      return internal::ReduceAdd(_mm512_maskz_mul_pd(top, _mm512_load_pd(h), _mm512_load_pd(w)));
    const __m512d s =
        _mm512_maskz_mul_pd(top, _mm512_load_pd(h + kLanes), _mm512_load_pd(w + kLanes));
    return internal::ReduceAdd(_mm512_fmadd_pd(_mm512_load_pd(h), _mm512_load_pd(w), s));
  }
  template <std::size_t kVectors>
  RCBENCH_AVX512 static double OutputShort(const AlignedFir& f) noexcept {
    return SumShort<kVectors>(f) + f.taps_[0] * f.pending_;
  }
  template <std::size_t kVectors>
  RCBENCH_AVX512 static double StepShort(AlignedFir& f, double x) noexcept {
    PushShort<kVectors>(f, x);
    return SumShort<kVectors>(f) + f.taps_[0] * x;
  }
  template <std::size_t kVectors>
  static void SelectShort(AlignedFir& f) noexcept {
    f.push_ = &PushShort<kVectors>;
    f.output_ = &OutputShort<kVectors>;
    f.step_ = &StepShort<kVectors>;
  }

  // Folded layout: the copies hold f[0..half) (see FoldedSum); the lone oldest term
  // h[n] x[n-n] = h[0] x[n-n] is added after the vector part.
  // kGroup = 0: as SumWindow.
  template <std::size_t kGroup>
  RCBENCH_AVX512 static inline double FoldedPast(const View& v, __m512d first,
                                                 unsigned group_log2 = 0) noexcept {
    const std::size_t pos = v.pos, m = v.n - 1, ph = pos & (kLanes - 1);
    const double* copy = v.copies + (kGroup ? ph / kGroup : ph >> group_log2) * v.stride;
    const std::size_t r = kGroup ? ph % kGroup : ph & ((std::size_t{1} << group_log2) - 1);
    double sum;
    if (kGroup == 1 || r == 0) {
      PhaseCopyTaps tap_block{copy + kLanes};
      sum = FoldedSum(v.window, first, pos, m, v.half, tap_block);
    } else {
      const __m512i idx = _mm512_add_epi64(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7),
                                           _mm512_set1_epi64(static_cast<long long>(kLanes - r)));
      const std::size_t nb = ((pos & (kLanes - 1)) + v.half + kLanes - 1) / kLanes;
      PermutedTaps tap_block{copy, idx, _mm512_load_pd(copy + kLanes * nb)};
      sum = FoldedSum(v.window, first, pos, m, v.half, tap_block);
    }
    return sum + v.h0 * v.window[pos + m];
  }
  // The vector kernels of both long layouts: the past sum is the direct or the folded one.
  template <std::size_t kGroup, bool kFolded>
  RCBENCH_AVX512 static inline double Past(const View& v, __m512d first,
                                           unsigned group_log2 = 0) noexcept {
    if constexpr (kFolded)
      return FoldedPast<kGroup>(v, first, group_log2);
    else
      return Sum<kGroup>(v, first, group_log2);
  }
  template <std::size_t kGroup, bool kFolded>
  RCBENCH_AVX512 static double OutputVector(const AlignedFir& f) noexcept {
    const View v = Load(f);
    return Past<kGroup, kFolded>(v, FirstBlock(v)) + v.h0 * v.pending;
  }
  template <std::size_t kGroup, bool kFolded>
  RCBENCH_AVX512 static double StepVector(AlignedFir& f, double x) noexcept {
    View v = Load(f);
    const __m512d first = PushVector(f, v, x);
    return Past<kGroup, kFolded>(v, first) + v.h0 * x;
  }
  template <std::size_t kGroup, bool kFolded>
  RCBENCH_AVX512 static double FeedbackVector(AlignedFir& f, double e) noexcept {
    View v = Load(f);
    const double s = Past<kGroup, kFolded>(v, FirstBlock(v)) + v.h0 * v.pending;
    static_cast<void>(PushVector(f, v, e + s));
    return s;
  }
  // StepSeries on two long layouts: both pushes, then a's sum, then b's (a kernel per
  // pair of layouts; the copy groups are known at run time). b's pending sample is set
  // once offset + a's output is known.
  template <bool kFoldA, bool kFoldB>
  RCBENCH_AVX512 static double SeriesVector(AlignedFir& a, double x, AlignedFir& b,
                                            double offset) noexcept {
    View va = Load(a), vb = Load(b);
    const __m512d first_a = PushVector(a, va, x);
    const __m512d first_b = PushVector(b, vb, 0.0);
    const double v = offset + (Past<0, kFoldA>(va, first_a, a.group_log2_) + va.h0 * x);
    b.pending_ = v;
    return Past<0, kFoldB>(vb, first_b, b.group_log2_) + vb.h0 * v;
  }
  static double SeriesTwoCalls(AlignedFir& a, double x, AlignedFir& b, double offset) noexcept {
    return b.step_(b, offset + a.step_(a, x));
  }
  using SeriesKernel = double (*)(AlignedFir&, double, AlignedFir&, double) noexcept;
  static constexpr SeriesKernel kSeries[3][3] = {
      {&SeriesTwoCalls, &SeriesTwoCalls, &SeriesTwoCalls},
      {&SeriesTwoCalls, &SeriesVector<false, false>, &SeriesVector<false, true>},
      {&SeriesTwoCalls, &SeriesVector<true, false>, &SeriesVector<true, true>}};

  template <std::size_t kGroup>
  static void Select(AlignedFir& f) noexcept {
    const bool folded = f.half_ > 0;
    f.series_layout_ = folded ? 2 : 1;
    f.group_log2_ = kGroup == 8 ? 3 : kGroup == 4 ? 2 : kGroup == 2 ? 1 : 0;
    f.output_ = folded ? &OutputVector<kGroup, true> : &OutputVector<kGroup, false>;
    f.step_ = folded ? &StepVector<kGroup, true> : &StepVector<kGroup, false>;
    f.feedback_ = folded ? &FeedbackVector<kGroup, true> : &FeedbackVector<kGroup, false>;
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

bool AlignedFir::IsExactlySymmetric(std::span<const double> taps) noexcept {
  for (std::size_t k = 0; k < taps.size() / 2; ++k)
    if (!(taps[k] == taps[taps.size() - 1 - k])) return false;  // NaN is not symmetric
  return true;
}

AlignedFir::AlignedFir(std::span<const double> taps, std::size_t phase_copies, Fold fold)
    : push_(&Kernels::PushPlain),
      output_(&Kernels::OutputPlain),
      step_(&Kernels::StepPlain),
      feedback_(&Kernels::FeedbackIndirect),
      taps_(taps.begin(), taps.end()),
      capacity_(RoundUp8(std::max<std::size_t>(taps.size(), 2) - 1)),  // plain and short
      vector_path_(ActiveIsa() == Isa::kAvx512 && taps.size() >= 2) {
  if (taps_.empty()) throw std::invalid_argument("AlignedFir: taps is empty (need >= 1)");
  if (phase_copies != 0 && phase_copies != 1 && phase_copies != 2 && phase_copies != 4 &&
      phase_copies != 8)
    throw std::invalid_argument("AlignedFir: phase_copies = " + std::to_string(phase_copies) +
                                ", allowed 0 (auto), 1, 2, 4, 8");
  const std::size_t n = taps_.size() - 1;  // taps h[1..] over the samples in memory
  const bool folded = vector_path_ && fold == Fold::kIfSymmetric && taps_.size() >= kFoldMinTaps &&
                      IsExactlySymmetric(taps_);
  // Vector path: the mirrored copy of the block just written (at pos + M) must lie above
  // every block this step's sum reads, or the sum's loads alias a store in flight (the
  // processor then replays them: measured 20 ns instead of 6.6 ns for 64 taps). The sum
  // reads below pos + n + 7 (folded: its partner blocks below pos + n + 13).
  // The plain path likewise: Dot()'s masked blocks span up to 3 doubles past the window
  // (on Zen 3 a masked load over the mirrored sample just stored cost ~13 ns a step).
  if (taps_.size() > kShortTaps) capacity_ = RoundUp8(n + (folded ? 13 : 7));
  // The folded sum's partner blocks reach up to 15 doubles past the mirrored window.
  window_ = AlignedDoubles(2 * capacity_ + 3 * kLanes);
  // Folded: the m = taps - 2 terms h[1..taps-2] pair up (h[1 + j] = h[m - j]); the copies
  // hold f[j] = h[1 + j] for j < m / 2, and half the middle tap when m is odd.
  half_ = folded ? n / 2 : 0;  // ceil(m / 2), m = n - 1
  const std::size_t copy_taps = folded ? half_ : n;
  stride_ = CopyStride(copy_taps);
  copies_ = phase_copies == 0 ? AutoPhaseCopies(copy_taps + 1) : phase_copies;
  if (!vector_path_) {
    // AVX2 (or scalar) through Dot(): a sliding window is misaligned against the taps 3
    // samples in 4, and then half of the 32-byte loads split a cache line (Zen 3, 1001
    // taps: 114-124 ns against 81-88 ns co-aligned). Four tap copies fix that where they
    // and the window fit twice the L1D: the copies are read-only and stream from L2
    // well (Zen 3, noncausal-fir-rc on paper 002's stage, 1001 taps and 48 KiB: 106-108
    // ns per step against 132 ns with one copy, p99.9/median 1.61-1.62, floor 1.60-1.72).
    copies_ = 1;
    const std::size_t plain_stride = RoundUp8(n) + kLanes;
    const std::size_t bytes = (window_.size() + kPlainPhases * plain_stride) * sizeof(double);
    const bool phased = ActiveIsa() == Isa::kAvx2 && n >= kPlainPhasedMinTaps &&
                        (phase_copies == 0 ? bytes <= 2 * L1DataCacheBytes() : phase_copies >= 4);
    if (!phased) return;
    copies_ = kPlainPhases;
    stride_ = plain_stride;
    phased_ = AlignedDoubles(kPlainPhases * (stride_ + 1));
    for (std::size_t c = 0; c < kPlainPhases; ++c)
      std::copy(taps_.begin() + 1, taps_.end(), phased_.data() + c * (stride_ + 1));
    output_ = &Kernels::OutputPlainPhased;
    step_ = &Kernels::StepPlainPhased;
    return;
  }
  if (taps_.size() <= kShortTaps) {
    copies_ = 1;
    phased_ = AlignedDoubles(2 * kLanes);
    std::copy(taps_.begin() + 1, taps_.end(), phased_.data());
    short_layout_ = true;
    if (n <= kLanes)
      Kernels::SelectShort<1>(*this);
    else
      Kernels::SelectShort<2>(*this);
    return;
  }
  const std::size_t group = kLanes / copies_;
  phased_ = AlignedDoubles(copies_ * stride_);
  std::vector<double> copy_taps_v(taps_.begin() + 1, taps_.begin() + 1 + copy_taps);
  if (folded && (n - 1) % 2 == 1) copy_taps_v.back() *= 0.5;  // exact: the middle pairs with itself
  for (std::size_t c = 0; c < copies_; ++c)
    std::copy(copy_taps_v.begin(), copy_taps_v.end(),
              phased_.data() + c * stride_ + kLanes + c * group);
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

double AlignedFir::StepSeries(AlignedFir& a, double x, AlignedFir& b, double offset) noexcept {
  return Kernels::kSeries[a.series_layout_][b.series_layout_](a, x, b, offset);
}

void AlignedFir::Reset() noexcept {
  std::fill(window_.data(), window_.data() + window_.size(), 0.0);
  pos_ = 0;
  pending_ = 0.0;
}

}  // namespace rcbench
