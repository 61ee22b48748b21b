// FIR filter on the float path: taps and delay line stored as float, float Dot kernel
// (twice the taps per load of the double path). Same Step() contract as FirFilter;
// its error against the double filter is measured in core/float_fir_test.cc and
// bench/kernel_bench.cc (docs/performance.md).
//   FloatFirFilter f(taps);   double y = f.Step(x);
#pragma once

#include <span>
#include <vector>

#include "core/cache_aligned.h"

namespace rcbench {

// y[n] = sum_k h[k] x[n-k], h and x rounded to float, accumulated in float.
class FloatFirFilter {
 public:
  // Throws std::invalid_argument if taps is empty or a tap is NaN or beyond FLT_MAX.
  explicit FloatFirFilter(std::span<const double> taps);
  // Appends x (rounded to float) as the newest sample x[n]. It waits in pending_ and
  // reaches the window one Push() later (as in core AlignedFir): the window's scalar
  // stores are then a step old when the next sum's vector loads read them, instead of
  // in flight (a store that a wider load only partly covers cannot be forwarded).
  void Push(double x) noexcept {
    pos_ = (pos_ == 0 ? capacity_ : pos_) - 1;
    buf_[pos_] = buf_[pos_ + capacity_] = pending_;
    pending_ = static_cast<float>(x);
  }
  // sum_k h[k] x[n-k] in float; the newest sample is consumed last.
  double Output() const noexcept;
  double Step(double x) noexcept {
    Push(x);
    return Output();
  }
  // x[n-k] (as stored, in float) for k < taps.
  double At(std::size_t k) const noexcept { return k == 0 ? pending_ : buf_[pos_ + k - 1]; }
  void Reset() noexcept;
  std::size_t state_bytes() const noexcept { return buf_.size() * sizeof(float); }

 private:
  CacheAlignedFloats taps_;  // on a cache line: Dot()'s order depends on its alignment
  // Mirrored window of x[n-1] .. : buf_[pos_] = buf_[pos_ + capacity_] = x[n-1]. The
  // capacity is taps - 1 plus one vector, so the mirror store of a Push() never shares a
  // vector load with the sum's read range.
  std::size_t capacity_;
  std::vector<float> buf_;
  std::size_t pos_ = 0;
  float pending_ = 0.0f;  // x[n]
};

}  // namespace rcbench
