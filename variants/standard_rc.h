// standard-rc (paper 002 Sec. II, IV-C): plug-in RC with W = Q z^{-N+m1}, leads
// P1 = z^{m1}, P2 = z^{m2}, Q a first-order Butterworth low-pass, I = D N;
// structure plug-in-rc: C = I (1 - W + P2 W)/(1 - W). Realised causally: a buffer of
// q = Q (e + m) read at lag N-m1 (the memory m) and at lag N-m1-m2 (the P2 lead).
//   ControllerDesign d = DesignStandardRc({.period_samples = 500});
//   StandardRcController c(d);
#pragma once

#include <limits>

#include "core/transfer_function.h"
#include "variants/block_runtime.h"
#include "variants/controller.h"

namespace rcbench {

// The variant's registered name (variants/registry.h).
inline constexpr const char* kStandardRcName = "standard-rc";

// First-order Butterworth low-pass by the bilinear transform prewarped at the cut-off
// (Matlab butter(1, 2 fc Ts)): exactly -3 dB at cutoff_hz, unit DC gain, zero at z = -1.
// cutoff_hz in (0, 1/(2 Ts)).
TransferFunction DesignButterworth1(double cutoff_hz, double sample_period_s);

// The paper's printed (16) and (17) (comparison data only).
TransferFunction PrintedD16(double sample_period_s);
TransferFunction PrintedQ17(double sample_period_s);

// The upper end of D's integral gain (V/(um s)).
inline constexpr double kMaxDKiPerS = 1e6;

struct StandardRcSpec {
  int period_samples = 500;       // N, [2, kMaxPeriodSamples]
  double q_cutoff_hz = 200.0;     // Q's -3 dB point, (0, 1/(2 Ts))
  int m1_samples = 4;             // P1 = z^{m1}, >= 0
  int m2_samples = 4;             // P2 = z^{m2}, >= 0; m1 + m2 <= N - 1
  double d_ki_per_s = 200.0;      // D(z) = Ki Ts z^-1/(1 - z^-1), V/(um s), (0, 1e6]
  bool notch = true;              // include N(z)
  double notch_freq_hz = 509.0;   // (0, 1/(2 Ts))
  double notch_zeta = 0.0045;     // [0, 1)
  double sample_period_s = 1e-4;  // > 0
  double u_min_v = -std::numeric_limits<double>::infinity();
  double u_max_v = std::numeric_limits<double>::infinity();
  // The design's spec record (variants/design_spec.h): design.json's spec object, with m1,
  // m2 and Ki among its gains.
  static constexpr const char* kKind = "standard-rc spec";
  static const std::vector<SpecField<StandardRcSpec>>& SpecFields();
};

// Blocks "Q", "P1", "P2", "D", "N"; gains "m1", "m2", "Ki" (+ limits).
ControllerDesign DesignStandardRc(const StandardRcSpec& spec);

// Anti-windup: while the command is clipped and e pushes further into the limit, e is not
// added to the memory input (q = Q m) and D gets 0 (conditional integration, both
// integrators: D and the period-to-period memory). On a fault the memory keeps running
// on q = Q m so that its phase stays aligned with the period.
class StandardRcController final : public Controller {
 public:
  explicit StandardRcController(ControllerDesign d);
  void Reset() noexcept override;
  double Step(double reference, double measurement) noexcept override;
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override;
  long fault_count() const noexcept override { return guard_.faults(); }

 private:
  ControllerDesign design_;
  std::size_t memory_lag_, lead_lag_;  // N - m1 >= 1, N - m1 - m2 >= 1 (checked)
  BlockFilter q_, notch_, d_;
  MirroredWindow qbuf_;  // At(k) = q[n-1-k], k < N - m1
  StepGuard guard_;
};

}  // namespace rcbench
