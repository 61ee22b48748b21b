// FIR filter on the float path: taps and delay line stored as float, float Dot kernel
// (twice the taps per load of the double path). Same Step() contract as FirFilter;
// its error against the double filter is measured in core/float_fir_test.cc and
// bench/kernel_bench.cc (docs/performance.md).
//   FloatFirFilter f(taps);   double y = f.Step(x);
#pragma once

#include <span>
#include <vector>

namespace rcbench {

// y[n] = sum_k h[k] x[n-k], h and x rounded to float, accumulated in float.
class FloatFirFilter {
 public:
  // Throws std::invalid_argument if taps is empty.
  explicit FloatFirFilter(std::span<const double> taps);
  // Appends x (rounded to float) as the newest sample x[n].
  void Push(double x) noexcept {
    pos_ = (pos_ == 0 ? taps_.size() : pos_) - 1;
    buf_[pos_] = buf_[pos_ + taps_.size()] = static_cast<float>(x);
  }
  // sum_k h[k] x[n-k] in float; the newest sample is consumed last.
  double Output() const noexcept;
  double Step(double x) noexcept {
    Push(x);
    return Output();
  }
  // x[n-k] (as stored, in float) for k < taps.
  double At(std::size_t k) const noexcept { return buf_[pos_ + k]; }
  void Reset() noexcept;
  std::size_t state_bytes() const noexcept { return buf_.size() * sizeof(float); }

 private:
  std::vector<float> taps_;
  std::vector<float> buf_;  // mirrored window, 2 L floats; newest at buf_[pos_]
  std::size_t pos_ = 0;
};

}  // namespace rcbench
