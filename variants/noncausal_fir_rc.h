// noncausal-fir-rc (paper 002 Sec. III, IV-D): a symmetric zero-phase low-pass FIR merged
// with the N-sample delay into one causal filter H(z) = z^-N F(z) (eq. 7), gain K,
// feedback C(z) = Ki Ts z^-1/(1 - z^-1) (eq. 19 is Ki = 1/s at 10 kHz).
// Structure parallel-rc: C_total = C + K H/(1 - H) (why parallel: docs/variants.md).
// H has taps only at lags N-(L-1)/2 .. N+(L-1)/2 with L odd <= 2N-1: no lag-0 tap.
//   ControllerDesign d = DesignNoncausalFirRc({.period_samples = 500});
//   NoncausalFirRcController c(d);
#pragma once

#include <limits>

#include "core/aligned_fir.h"
#include "core/filters.h"
#include "core/transfer_function.h"
#include "variants/block_runtime.h"
#include "variants/controller.h"
#include "variants/fir_design.h"

namespace rcbench {

// The variant's registered name (variants/registry.h).
inline constexpr const char* kNoncausalFirRcName = "noncausal-fir-rc";

struct NoncausalFirRcSpec {
  int period_samples = 500;  // N, [2, kMaxPeriodSamples]
  int fir_taps = 0;          // L: 0 = 2N-1 (the paper's "2N" span, see docs); odd, [1, 2N-1]
  double cutoff_hz = 400.0;  // F's sinc edge, (0, 1/(2 Ts))
  Window window = Window::kHamming;  // F's window
  double kaiser_beta = 8.0;          // >= 0, kKaiser only
  double rc_gain = 0.3;              // K, (0, 2)
  double c_ki_per_s = 1.0;           // C(z) = Ki Ts/(z - 1), V/(um s), [0, 1e6]
  double sample_period_s = 1e-4;     // > 0
  double u_min_v = -std::numeric_limits<double>::infinity();
  double u_max_v = std::numeric_limits<double>::infinity();
  // The design's spec record (variants/design_spec.h), its fir_taps the L it designed (never
  // 0): design.json's spec object, with L and Ki among its gains.
  static constexpr const char* kKind = "noncausal-fir-rc spec";
  static const std::vector<SpecField<NoncausalFirRcSpec>>& SpecFields();
};

// ParallelRcBlocks: H (FIR with delay N-(L-1)/2, unit DC gain), C and K; gains "L", "Ki"
// (+ limits).
ControllerDesign DesignNoncausalFirRc(const NoncausalFirRcSpec& spec);

// Memory x = e + s, s = H x (lags >= 1 only), u = C e + K s. The sum consumes the newest
// memory sample x[n-1] last. Anti-windup: while the command is clipped and e pushes further
// into the limit, x = s (the memory repeats itself) and C gets 0. On a fault the memory
// runs on x = s (period phase kept) and the command is held.
class NoncausalFirRcController final : public Controller {
 public:
  explicit NoncausalFirRcController(ControllerDesign d,
                                    FirPrecision precision = FirPrecision::kDouble);
  void Reset() noexcept override;
  double Step(double reference, double measurement) noexcept override;
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override;
  long fault_count() const noexcept override { return guard_.faults(); }

 private:
  ControllerDesign design_;
  double k_;
  BlockFilter c_;
  // s = sum_k h_k x[n-k] over H's lags lo .. lo + L - 1. The L taps alone run on
  // x delayed by lo - 1 samples (xdelay_; none at the default L = 2N - 1, lo = 1), so a
  // short FIR costs O(L) and keeps its symmetric fold, not O(lo + L) over leading zeros.
  double MemoryStep(double in) noexcept {
    if (delay_samples_ == 0) return xfir_.FeedbackStep(in);
    const double s = xfir_.Output();
    const double delayed = xdelay_.At(delay_samples_ - 1);
    xdelay_.Push(in + s);
    xfir_.Push(delayed);
    return s;
  }
  std::size_t delay_samples_;  // lo - 1
  MirroredWindow xdelay_;      // At(k) = x[n-1-k], k < lo - 1
  MemoryFir xfir_;             // H's L taps, lag j + 1 of the delayed x
  StepGuard guard_;
};

}  // namespace rcbench
