// Per-sample realisation of one LTI block, shared by every variant: a gain or pure
// delay (DelayLine), an FIR (core FirFilter, Dot()) or an IIR in factored form (core
// SosFilter, second-order sections paired by nearest roots). Plus the shared fault and
// actuator-limit helpers.
//   BlockFilter q(d.blocks.As<PlugInRcBlocks>("who").q);   double y = q.Step(x);
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/aligned_fir.h"
#include "core/filters.h"
#include "core/float_fir.h"
#include "core/partitioned_fir.h"
#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench {

class BlockFilter {
 public:
  enum class Kind { kGain, kDelay, kFir, kIir };
  // Throws std::invalid_argument for a lead (total delay < 0): a lead is realised by the
  // structure (reading a buffer at a shorter lag), never by a block on its own.
  explicit BlockFilter(const TransferFunction& g);
  double Step(double x) noexcept;
  void Reset() noexcept;
  Kind kind() const noexcept { return kind_; }
  std::size_t state_bytes() const noexcept { return state_bytes_; }

 private:
  Kind kind_;
  double gain_ = 1.0;
  std::optional<DelayLine> delay_;
  std::optional<FirFilter> fir_;
  std::optional<SosFilter> sos_;
  std::size_t state_bytes_ = 0;
};

// How a long FIR memory runs: the direct kernel (core AlignedFir or FloatFirFilter, O(taps)
// per sample) or core PartitionedFirFilter (O(B + taps / B + log B) per sample, its block
// work spread evenly over the block's samples). kAuto picks by MemoryCrossoverTaps.
enum class MemoryForm { kAuto, kDirect, kPartitioned };
const char* MemoryFormName(MemoryForm form) noexcept;  // "auto", "direct", "partitioned"

// The shortest memory (taps) that kAuto runs partitioned, for the kernels this CPU runs:
// the direct kernel's cost depends on the ISA (AVX-512 folds exactly symmetric taps,
// AlignedFir::kFoldMinTaps, and its float kernel sums 16 lanes per load), the partitioned
// filter's hardly (its spectra are double either way). Measured per CPU family by
// bench/long_memory_bench.cc (BM_MemoryCrossover; docs/performance.md, "Long memories").
std::size_t MemoryCrossoverTaps(FirPrecision precision, bool symmetric_taps) noexcept;
// The form kAuto resolves to for these taps (the override of ScopedMemoryForm first).
MemoryForm ResolveMemoryForm(std::span<const double> taps, FirPrecision precision,
                             MemoryForm form) noexcept;

// While one lives, every MemoryFir built with kAuto on this thread takes `form` instead:
// benchmarks and tests build the same controller (MakeController) direct and partitioned
// and compare them. Construction-time only; Step() never reads it.
class ScopedMemoryForm {
 public:
  explicit ScopedMemoryForm(MemoryForm form) noexcept;
  ~ScopedMemoryForm();
  ScopedMemoryForm(const ScopedMemoryForm&) = delete;
  ScopedMemoryForm& operator=(const ScopedMemoryForm&) = delete;

 private:
  MemoryForm previous_;
};

// A long FIR memory in the precision MakeController was asked for, direct or partitioned
// (MemoryForm). Direct: core AlignedFir (double) or FloatFirFilter (float). Partitioned:
// PartitionedFirFilter over the taps as given (double) or rounded to float, fed the
// samples rounded to float (float: the float path's values, summed in double). Its
// Push(x) computes the next Output() at once (PartitionedFirFilter::Step), so Output()
// reads it back. A well-predicted branch per call.
//   MemoryFir h(taps, FirPrecision::kDouble);   double s = h.FeedbackStep(e);
class MemoryFir {
 public:
  // phase_copies: as core AlignedFir (0 = automatic within its budget); direct double only.
  MemoryFir(std::span<const double> taps, FirPrecision precision, std::size_t phase_copies = 0,
            MemoryForm form = MemoryForm::kAuto);
  void Push(double x) noexcept {
    if (partitioned_)
      out_ = partitioned_->Step(Input(x));
    else
      single_ ? single_->Push(x) : double_->Push(x);
  }
  double Output() const noexcept {
    if (partitioned_) return out_;
    return single_ ? single_->Output() : double_->Output();
  }
  double Step(double x) noexcept {
    if (partitioned_) return out_ = partitioned_->Step(Input(x));
    return single_ ? single_->Step(x) : double_->Step(x);
  }
  // s = Output(); Push(e + s); returns s (a strictly causal memory loop, one call).
  double FeedbackStep(double e) noexcept {
    if (double_) return double_->FeedbackStep(e);
    const double s = Output();
    Push(e + s);
    return s;
  }
  // b.Step(offset + a.Step(x)); one kernel (AlignedFir::StepSeries) when FusesSeries(a, b).
  static bool FusesSeries(const MemoryFir& a, const MemoryFir& b) noexcept {
    return a.double_ && b.double_ && AlignedFir::FusesSeries(*a.double_, *b.double_);
  }
  static double StepSeries(MemoryFir& a, double x, MemoryFir& b, double offset) noexcept {
    if (a.double_ && b.double_) return AlignedFir::StepSeries(*a.double_, x, *b.double_, offset);
    return b.Step(offset + a.Step(x));
  }
  void Reset() noexcept;
  std::size_t state_bytes() const noexcept;
  MemoryForm form() const noexcept {
    return partitioned_ ? MemoryForm::kPartitioned : MemoryForm::kDirect;
  }

 private:
  double Input(double x) const noexcept {
    return round_input_ ? static_cast<double>(static_cast<float>(x)) : x;
  }
  std::optional<AlignedFir> double_;
  std::optional<FloatFirFilter> single_;
  // On the heap: the direct forms' members stay as compact as they were (the filters of a
  // fig2-rc controller share cache lines), a partitioned filter is kilobytes of members.
  std::unique_ptr<PartitionedFirFilter> partitioned_;
  double out_ = 0.0;          // partitioned: the Output() after the last Push()
  bool round_input_ = false;  // float precision, partitioned
};

// Throws std::invalid_argument naming `what` if a tap is not finite (taps scaled by
// 1 / den[0] can overflow although every coefficient of the design is finite).
void CheckFiniteTaps(const std::vector<double>& taps, const std::string& what);

// Validates a spec's limits (ActuatorLimits::Checked) and stores them in d.limits.
void SetActuatorLimits(ControllerDesign& d, double u_min_v, double u_max_v);

// Shared per-sample bookkeeping: fault counting, command hold, clipping, and the
// conditional-integration flag. Usage in Step():
//   if (!guard.Accept(r, y)) return guard.held();      // fault: hold, count
//   const bool freeze = guard.Freeze(e);                // e would drive deeper into a limit
//   ... compute u_raw ...
//   return guard.Emit(u_raw);                           // clip, remember
// A reading or reference beyond kSignalLimitUm (1e6 m: no sensor reads it) is a sensor
// fault like a NaN: finite extremes such as r = 1e308, y = -1e308 would make e = r - y
// infinite, and inf x 0 taps a NaN in a memory for good. Within the limit, |e| <= 2e12
// and a stable design's memories stay decades below overflow, in float (3.4e38) too. It
// is set this high so that no test input (ControllerLaw's growing exponential probe
// reaches 7e10) and no choice of units is cut.
inline constexpr double kSignalLimitUm = 1e12;

class StepGuard {
 public:
  explicit StepGuard(ActuatorLimits limits) : limits_(limits) {}
  // False (and a fault counted) for a NaN, an infinity or |r| or |y| > kSignalLimitUm.
  bool Accept(double r, double y) noexcept {
    if (std::abs(r) <= kSignalLimitUm && std::abs(y) <= kSignalLimitUm) return true;
    ++faults_;
    return false;
  }
  double held() const noexcept { return last_u_; }
  // True while the last command was clipped and an error of this sign would push it
  // further into the same limit (all controllers here have positive low-frequency gain).
  bool Freeze(double e) const noexcept {
    return (saturated_ > 0 && e > 0.0) || (saturated_ < 0 && e < 0.0);
  }
  double Emit(double u) noexcept {
    saturated_ = 0;
    if (u > limits_.u_max_v) u = limits_.u_max_v, saturated_ = 1;
    if (u < limits_.u_min_v) u = limits_.u_min_v, saturated_ = -1;
    if (!std::isfinite(u)) u = last_u_, ++faults_;  // never emit a non-finite command
    last_u_ = u;
    return u;
  }
  void Reset() noexcept { last_u_ = 0.0, saturated_ = 0, faults_ = 0; }
  long faults() const noexcept { return faults_; }
  int saturated() const noexcept { return saturated_; }

 private:
  ActuatorLimits limits_;
  double last_u_ = 0.0;
  int saturated_ = 0;
  long faults_ = 0;
};

}  // namespace rcbench
