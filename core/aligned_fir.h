// FIR over a sliding window laid out for the machine's aligned-load limit. A sliding
// window is misaligned by a different amount every sample; a plain kernel then splits
// every 64-byte load across two cache lines (about 1.55x the aligned dot here) and a
// realigning kernel pays one permute per multiply-add (about 1.4x). AlignedFir instead
//  - writes the window as whole aligned 64-byte blocks (read-modify-write of the block),
//    so the aligned loads of the next Output() are forwarded from those stores instead of
//    waiting for a partly overlapping scalar store to commit, and
//  - keeps copies of the taps pre-shifted by the window's phase (its misalignment, 0..7
//    doubles): with eight copies every sum reads both operands with aligned loads and no
//    permutes; with C < 8 copies (long filters, whose eight copies would not stay in L1)
//    phases that are a multiple of 8 / C do, and the others permute one tap block per
//    multiply-add (about 1.4x; C = 1 is a single permuted copy),
//  - keeps the newest sample in a register (pending_) and writes it to the window one
//    Push() later, so the vector part of a sum only reads samples whose values were
//    known a step earlier; h[0] times the newest sample is added last, from a scalar,
//    so in a feedback loop only that one multiply-add waits for the sample just
//    produced (the processor overlaps the rest with the previous step),
//  - keeps the mirrored copy of each written block above every block the next sum reads
//    (capacity >= taps + 6), so no load of a sum aliases a store still in flight
//    (measured: 65 taps 6.9 ns instead of 14.6 ns per Step, same run),
//  - folds exactly symmetric (linear-phase) taps: f (x[n-k] + x[n-L+1+k]), one tap block
//    per two window blocks, the partners gathered by one reversing permute per block,
//  - keeps filters of up to kShortTaps taps as a shift register of two vectors.
// Lanes outside the window are excluded by masked multiply-adds, never multiplied by a
// zero tap, so a stale non-finite sample cannot leak into the sum. Without AVX-512
// (core/simd_dispatch.h) the same window is summed by the dispatched Dot().
//   AlignedFir f(taps);   double y = f.Step(x);           // y = sum_k h[k] x[n-k]
//   double s = f.Output(); f.Push(e + s);                  // strictly causal memory loop
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "core/cache_aligned.h"

namespace rcbench {

// 64-byte aligned, zero-initialised array of doubles; copies are deep.
class AlignedDoubles {
 public:
  AlignedDoubles() = default;
  explicit AlignedDoubles(std::size_t n);
  AlignedDoubles(const AlignedDoubles& o);
  AlignedDoubles& operator=(const AlignedDoubles& o);
  AlignedDoubles(AlignedDoubles&&) noexcept = default;
  AlignedDoubles& operator=(AlignedDoubles&&) noexcept = default;
  double* data() noexcept { return p_.get(); }
  const double* data() const noexcept { return p_.get(); }
  std::size_t size() const noexcept { return n_; }

 private:
  struct Free {
    void operator()(double* p) const noexcept;
  };
  std::unique_ptr<double[], Free> p_;
  std::size_t n_ = 0;
};

class AlignedFir {
 public:
  // Automatic choice: the most copies (8, 4, 2, 1) whose bytes (padded copies,
  // CopyStride) stay within this budget, the L1D of Zen 5 (48 KiB): 8 copies up to 746
  // taps, 4 up to 1514. Measured there (Step() over the aligned dot of the same taps in
  // one run, copies 1 / 2 / 4 / 8): 493 taps 1.66 / 1.70 / 1.54 / 1.32; 999 taps 1.53 /
  // 1.46 / 1.39 / 1.37; 2000 taps 1.41 / 1.38 / 1.31 / 1.41. Copies beyond L1D cost little
  // in the mean (at 2000 taps the budget's 2 copies cost ~5 % against 4) but make the
  // step at which the window wraps about 2x the median, once per period, which is the
  // p99.9 of the filter (1M single steps, pinned core: 900 taps, 8 copies = 58 KiB,
  // p99.9/median 2.00 against 1.14 with 4 copies, mean +2.7 %; 1000 taps 1.86 against
  // 1.29, mean +4 %; 700 taps, 45.5 KiB, no wrap spike).
  static constexpr std::size_t kPhaseCopyBudgetBytes = 48 * 1024;
  // Up to this many taps (h[0] plus 16 past samples, two registers) the vector path keeps
  // the window as a shift register instead (no phases, no copies): a short FIR then costs
  // one lane shift, a multiply-add and a horizontal sum.
  static constexpr std::size_t kShortTaps = 17;
  // Linear-phase filters (h[k] == h[L-1-k] exactly, as DesignLowPassFir gives) of at
  // least this many taps are folded on the vector path: the sum pairs the two samples of
  // each tap, f (x[n-k] + x[n-L+1+k]), so it loads one tap block per two window blocks
  // (3 loads per 16 taps instead of 4): measured 0.91-1.03x the aligned dot of all the
  // taps from 493 to 2001 taps (docs/performance.md).
  static constexpr std::size_t kFoldMinTaps = 64;
  enum class Fold { kIfSymmetric, kNever };
  static bool IsExactlySymmetric(std::span<const double> taps) noexcept;

  // The automatic copy count for `taps` taps within `budget_bytes` (8, 4, 2 or 1). Several
  // filters that run every sample should share one budget (e.g. in proportion to taps).
  static std::size_t AutoPhaseCopies(std::size_t taps,
                                     std::size_t budget_bytes = kPhaseCopyBudgetBytes) noexcept;

  // phase_copies: 0 (automatic), 1, 2, 4 or 8. Throws std::invalid_argument if taps is
  // empty or phase_copies is another value. Without AVX-512 (the plain path through
  // Dot()) there are 4 copies or none: 4 when asked for 4 or 8, or automatically when the
  // copies and the window fit twice the L1D, from 192 past taps (aligned_fir.cc).
  explicit AlignedFir(std::span<const double> taps, std::size_t phase_copies = 0,
                      Fold fold = Fold::kIfSymmetric);

  // Appends x as the newest sample x[n].
  void Push(double x) noexcept { push_(*this, x); }
  // sum_k h[k] x[n-k] over the pushed samples (zeros before the first push).
  double Output() const noexcept { return output_(*this); }
  // Push(x), then Output(), in one call.
  double Step(double x) noexcept { return step_(*this, x); }
  // A strictly causal memory loop in one call: s = Output(); Push(e + s); returns s.
  double FeedbackStep(double e) noexcept { return feedback_(*this, e); }
  // Two filters in series, a then b, one sample: b.Step(offset + a.Step(x)) bit for bit,
  // in one call (a and b distinct). On the vector path's long layouts both windows take
  // their pending samples first and the two sums follow; measured on fir-inverse-rc's
  // 250 + 251 taps 1.14-1.22x the 501-tap aligned dot against 1.32-1.37x for the two
  // calls (docs/performance.md). Other layouts make the two calls.
  static double StepSeries(AlignedFir& a, double x, AlignedFir& b, double offset) noexcept;
  // True when StepSeries(a, ., b, .) runs as one kernel rather than the two calls.
  static bool FusesSeries(const AlignedFir& a, const AlignedFir& b) noexcept {
    return a.series_layout_ != 0 && b.series_layout_ != 0;
  }
  // x[n-k] for k < taps().size().
  double At(std::size_t k) const noexcept {
    return k == 0 ? pending_ : window_.data()[pos_ + k - 1];
  }
  void Reset() noexcept;

  std::span<const double> taps() const noexcept { return taps_; }
  std::size_t phase_copies() const noexcept { return copies_; }  // 1, 2, 4 or 8 (short: 1)
  bool vector_path() const noexcept { return vector_path_; }     // AVX-512 kernels in use
  bool short_layout() const noexcept { return short_layout_; }   // shift register (kShortTaps)
  bool folded() const noexcept { return half_ > 0; }             // symmetric taps folded
  // Bytes of run-time state (the window; the tap copies are constant).
  std::size_t state_bytes() const noexcept { return window_.size() * sizeof(double); }
  std::size_t tap_bytes() const noexcept {
    return (taps_.size() + phased_.size()) * sizeof(double);
  }

 private:
  struct Kernels;  // per-ISA, per-layout Push/Output/Step, chosen at construction
  friend struct Kernels;
  void (*push_)(AlignedFir&, double) noexcept;
  double (*output_)(const AlignedFir&) noexcept;
  double (*step_)(AlignedFir&, double) noexcept;
  double (*feedback_)(AlignedFir&, double) noexcept;
  CacheAlignedVector taps_;  // on a cache line: Dot()'s order depends on its alignment
  std::size_t capacity_;     // window capacity M, a multiple of 8 >= taps - 1 (see the .cc)
  std::size_t pos_ = 0;      // x[n-1] at window_[pos_] and window_[pos_ + M]
  double pending_ = 0.0;     // x[n], the newest sample
  std::size_t stride_ = 0;   // doubles per phase copy
  std::size_t copies_ = 1;
  std::size_t half_ = 0;  // folded: taps per copy (0 = not folded)
  // StepSeries: 0 = two calls, 1 = long direct, 2 = long folded; log2(8 / copies_).
  unsigned series_layout_ = 0, group_log2_ = 0;
  bool vector_path_;
  bool short_layout_ = false;
  AlignedDoubles window_;  // 2 M + 24
  AlignedDoubles phased_;  // copies_ copies of h[1..] (folded: f[0..half_)), stride_ apart
};

}  // namespace rcbench
