// pid-notch (paper 002 Sec. IV-B): u = PID(z) N(z) e, structure feedback.
// PID from physical gains, forward-Euler integrator (the form of the paper's (13), (19));
// inverse notch N(s) = (s^2 + 2 zeta wz s + wz^2)/(s + wz)^2 of eq. (11), discretised by
// matched pole-zero so its zeros sit exactly on the ZOH plant's poles e^{s Ts}.
//   ControllerDesign d = DesignPidNotch({.ki_per_s = 500.0});
//   PidNotchController c(d);
#pragma once

#include <limits>

#include "core/transfer_function.h"
#include "variants/block_runtime.h"
#include "variants/controller.h"

namespace rcbench {

// The variant's registered name (variants/registry.h).
inline constexpr const char* kPidNotchName = "pid-notch";

// The largest integral gain DesignPid takes, V/(um s): 2000x the paper's 500.
inline constexpr double kMaxIntegralGainPerS = 1e6;

// PID(z) = Kp + Ki Ts z^-1/(1 - z^-1) + Kd (1 - z^-1)/Ts: forward-Euler integral,
// backward-difference derivative. Gains: Kp in V/um, Ki in V/(um s), Kd in V s/um; all
// finite, Ki in [0, kMaxIntegralGainPerS] (the others any sign). Ts > 0.
TransferFunction DesignPid(double kp, double ki_per_s, double kd_s, double sample_period_s);

// Matched pole-zero discretisation of eq. (11) with unit DC gain: zeros at
// e^{(-zeta wz +- j wz sqrt(1-zeta^2)) Ts}, a double pole at e^{-wz Ts}; one biquad.
// freq_hz in (0, 1/(2 Ts)), zeta in [0, 1).
TransferFunction DesignInverseNotch(double freq_hz, double zeta, double sample_period_s);

// The spec rows of a spec struct S with members notch, notch_freq_hz and notch_zeta
// (pid-notch's and standard-rc's N); `by` is S's design function.
template <class S>
std::vector<SpecField<S>> NotchSpecFields(const char* by) {
  return {SpecValue<S>(&S::notch, Unranged("notch", by)),
          SpecValue<S>(&S::notch_freq_hz, {"notch_freq_hz", 0, 0, true, true, true, false, " Hz",
                                           "DesignInverseNotch"}),
          SpecValue<S>(&S::notch_zeta,
                       {"notch_zeta", 0, 1, false, true, false, false, "", "DesignInverseNotch"})};
}

// The paper's printed (13) and (14), as printed (comparison data only; see docs/variants.md).
TransferFunction PrintedPid13(double sample_period_s);
TransferFunction PrintedNotch14(double sample_period_s);

struct PidNotchSpec {
  double kp = 0.0;                                            // V/um, finite
  double ki_per_s = 500.0;                                    // V/(um s), [0, kMaxIntegralGainPerS]
  double kd_s = 0.0;                                          // V s/um, kp + 2 kd_s/Ts finite
  bool notch = true;                                          // include N(z)
  double notch_freq_hz = 509.0;                               // (0, 1/(2 Ts))
  double notch_zeta = 0.0045;                                 // [0, 1)
  double sample_period_s = 1e-4;                              // > 0
  double u_min_v = -std::numeric_limits<double>::infinity();  // < u_max_v
  double u_max_v = std::numeric_limits<double>::infinity();
  // The design's spec record (variants/design_spec.h): design.json's spec object, with Kp,
  // Ki and Kd among its gains.
  static constexpr const char* kKind = "pid-notch spec";
  static const std::vector<SpecField<PidNotchSpec>>& SpecFields();
};

// Blocks "PID", "N"; gains "Kp", "Ki", "Kd" (+ limits). Throws std::invalid_argument.
ControllerDesign DesignPidNotch(const PidNotchSpec& spec);

// The three terms of a PID block of DesignPid's form, u = kp v + kd_over_ts (v[n] - v[n-1])
// + i[n], i[n] = i[n-1] + ki_ts v[n-1]: den (1 - z^-1) with at most 3 numerator
// coefficients, or den 1 with at most 2, delay 0 (read from the coefficients, exact up to
// rounding). Throws std::invalid_argument for any other block.
struct PidTerms {
  double kp = 0.0, ki_ts = 0.0, kd_over_ts = 0.0;
};
PidTerms PidTermsOf(const TransferFunction& pid);

// Runs N first, then the PID in its parallel form. Anti-windup: conditional integration,
// the integral alone stops while the command is clipped and e pushes further into the
// limit (P and D act throughout; freezing the whole PID input made the command chatter
// between the limit and the integral alone when Kp or Kd is not 0).
class PidNotchController final : public Controller {
 public:
  explicit PidNotchController(ControllerDesign d);  // throws if blocks/variant do not fit
  void Reset() noexcept override;
  double Step(double reference, double measurement) noexcept override;
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override;
  long fault_count() const noexcept override { return guard_.faults(); }

 private:
  ControllerDesign design_;
  BlockFilter notch_;
  PidTerms pid_;
  double integral_ = 0.0, v_prev_ = 0.0;
  StepGuard guard_;
};

}  // namespace rcbench
