// Per-sample filters. Constructors allocate; Step() is noexcept, allocation-free and
// O(taps). Delay lines are double-length (mirrored) windows: each sample is written
// twice, so the last L inputs are always contiguous, newest first.
//   FirFilter f(taps);   double y = f.Step(x);
//   SosFilter q(SosFromTransferFunction(tf));
//   DelayLine d(500);    double old = d.Step(x);   // x[n-500]
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/aligned_fir.h"
#include "core/transfer_function.h"

namespace rcbench {

// Mirrored window over the last `length` inputs: Window()[k] = x[n-k].
class MirroredWindow {
 public:
  explicit MirroredWindow(std::size_t length);
  void Push(double x) noexcept {
    pos_ = (pos_ == 0 ? length_ : pos_) - 1;
    buf_[pos_] = x;
    buf_[pos_ + length_] = x;
  }
  const double* Window() const noexcept { return buf_.data() + pos_; }
  double At(std::size_t k) const noexcept { return buf_[pos_ + k]; }
  std::size_t length() const noexcept { return length_; }
  std::size_t state_bytes() const noexcept { return buf_.size() * sizeof(double); }
  void Reset() noexcept;

 private:
  std::size_t length_;
  std::size_t pos_ = 0;
  std::vector<double> buf_;
};

// y[n] = sum_k h[k] x[n-k], on the aligned-load layout of core/aligned_fir.h.
class FirFilter {
 public:
  explicit FirFilter(std::span<const double> taps);
  double Step(double x) noexcept { return fir_.Step(x); }
  // Output for the next input x without lag 0 (sum_{k>=1} h[k] x[n-k]), useful when
  // h[0] == 0 and the loop must be strictly causal.
  double PeekPast() const noexcept;
  void Reset() noexcept { fir_.Reset(); }
  std::span<const double> taps() const { return fir_.taps(); }
  std::size_t state_bytes() const noexcept { return fir_.state_bytes(); }

 private:
  AlignedFir fir_;
};

// One biquad: (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

// Cascade of biquads, transposed direct form II, with an overall gain.
struct SosDesign {
  std::vector<Biquad> sections;
  double gain = 1.0;
  int delay = 0;  // extra pure delay in samples (>= 0)
};

// The highest degree of num or den that SosFromTransferFunction factors. Its roots come
// from an eigenvalue solve of the companion matrix: O(n^3) time (a degree-740 numerator
// from the design-file fuzzer was still being factored when libFuzzer stopped it at 13 s,
// under ASan), and accuracy that falls with the
// degree. rcbench's own IIR blocks are of order 9 at most (zpetc-rc's H3 on paper 000's
// stage); 64 leaves room for a cascade of 32 notches.
inline constexpr std::size_t kMaxSosOrder = 64;

// Factors num and den by their roots and pairs each pole pair with its nearest zero pair,
// the pairs nearest the unit circle choosing first (factored form keeps lightly damped poles
// accurate); sections run in order of rising pole radius, zero-only sections first. Throws
// std::invalid_argument for a negative delay or a num or den of degree above kMaxSosOrder.
SosDesign SosFromTransferFunction(const TransferFunction& g);
TransferFunction ToTransferFunction(const SosDesign& sos, double sample_period_s);

class SosFilter {
 public:
  explicit SosFilter(SosDesign design);
  double Step(double x) noexcept;
  void Reset() noexcept;

 private:
  SosDesign design_;
  std::vector<std::array<double, 2>> state_;
  MirroredWindow delay_;
};

// y[n] = x[n - delay]; delay >= 0.
class DelayLine {
 public:
  explicit DelayLine(std::size_t delay);
  double Step(double x) noexcept {
    window_.Push(x);
    return window_.At(delay_);
  }
  // x[n-k] for the last pushed sample n, k <= delay.
  double Tap(std::size_t k) const noexcept { return window_.At(k); }
  void Reset() noexcept { window_.Reset(); }

 private:
  std::size_t delay_;
  MirroredWindow window_;
};

}  // namespace rcbench
