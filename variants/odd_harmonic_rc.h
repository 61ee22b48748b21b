// odd-harmonic-rc: the odd-harmonic internal model 1/(1 + Q z^{-N/2}) (Grino and
// Costa-Castello, Automatica 41(1), 2005) in paper 002's plug-in form, for half-wave
// symmetric references (r(t + T/2) = -r(t): the papers' sine and triangle). Structure
// "odd-harmonic-plug-in-rc": W = -Q P1 z^{-N/2}, C = I (1 - W + P2 W)/(1 - W), I = D N,
// whose memory poles (Q = 1) z^{N/2} = -1 are the odd harmonics (2k + 1)/(N Ts) only. It is
// standard-rc's plug-in realisation on the memory -Q P1 z^{-N/2}: half the memory (N/2
// samples), and an error is corrected half a period later instead of a whole one.
//   ControllerDesign d = DesignOddHarmonicRc(OddHarmonicRcPresetSpec(kPaperNoncausalFirStage));
//   OddHarmonicRcController c(d);
#pragma once

#include <string>

#include "variants/controller.h"
#include "variants/standard_rc.h"
#include "variants/structure.h"

namespace rcbench {

// The variant's name (its registry entry, variants/registry.cc).
inline constexpr const char* kOddHarmonicRcName = "odd-harmonic-rc";

// standard-rc's fields (variants/standard_rc.h) with two rules of the half-period memory:
// period_samples N, the reference period, is even and in [4, 1e6]; m1 + m2 <= N/2 - 1.
struct OddHarmonicRcSpec : StandardRcSpec {};

// standard-rc's specification on a stage (StandardRcPresetSpec: the same Q, leads, D and
// notch; N the stage's period).
OddHarmonicRcSpec OddHarmonicRcPresetSpec(const std::string& stage);

// Blocks "Q", "P1", "P2", "D", "N" as standard-rc's (Q positive: the structure holds the
// sign of W); period_samples = N. Throws std::invalid_argument naming the field and rule.
ControllerDesign DesignOddHarmonicRc(const OddHarmonicRcSpec& spec);

// The same design as the plug-in-rc one that runs it: structure plug-in-rc, Q -> -Q,
// period_samples N -> N/2 (so W = -Q P1 z^{-N/2}). The law, the checks' loop, the C99 step
// and the run time all go through it. Throws std::invalid_argument for an odd or too short
// N, a missing Q, or leads beyond the half-period memory.
ControllerDesign OddHarmonicAsPlugIn(const ControllerDesign& d);

// standard-rc's run time on OddHarmonicAsPlugIn(d): the same anti-windup (conditional
// integration of D and the memory), fault handling and state; its memory is N/2 - m1
// samples. Runs in double for either FirPrecision (no FIR memory).
class OddHarmonicRcController final : public Controller {
 public:
  explicit OddHarmonicRcController(ControllerDesign d);
  void Reset() noexcept override { rc_.Reset(); }
  double Step(double reference, double measurement) noexcept override {
    return rc_.Step(reference, measurement);
  }
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override { return rc_.state_bytes(); }
  long fault_count() const noexcept override { return rc_.fault_count(); }

 private:
  ControllerDesign design_;
  StandardRcController rc_;
};

// The structure "odd-harmonic-plug-in-rc" (registered in variants/structure.cc).
StructureDescriptor OddHarmonicPlugInRc();

}  // namespace rcbench
