#include "verify/claims.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "plant/presets.h"
#include "variants/presets.h"
#include "verify/floor.h"
#include "verify/loop.h"
#include "verify/reference.h"

namespace rcbench {
namespace {

const ClaimCheck& Get(const std::vector<ClaimCheck>& cs, const std::string& id) {
  for (const ClaimCheck& c : cs)
    if (c.id == id) return c;
  FAIL("no claim " << id);
  throw std::logic_error("unreachable");
}

TEST_CASE("the papers' claims on the ideal stage (values in docs/verification.md)") {
  ClaimOptions o;
  o.periods = 40;
  const std::vector<ClaimCheck> cs = CheckPaperClaims(o);
  for (const ClaimCheck& c : cs)
    std::printf("claim %-58s %12.6g in [%g, %g] %s\n", c.id.c_str(), c.value, c.lo, c.hi,
                c.pass ? "holds" : "DOES NOT HOLD");
  // Paper 000 Table I: e_rms of both inverses within 25 % of the paper, and within 10 % of each
  // other.
  CHECK(Get(cs, "paper000/table1/ideal/fir-inverse-rc/e_rms_pct").pass);
  CHECK(Get(cs, "paper000/table1/ideal/zpetc-rc/e_rms_pct").pass);
  CHECK(Get(cs, "paper000/table1/ideal/e_rms_difference_rel").pass);
  // e_max: the noise-free simulation is better than the experiment (reported, not claimed).
  CHECK(Get(cs, "paper000/table1/ideal/fir-inverse-rc/e_max_pct").value < 0.8571);
  // Fig. 8.
  CHECK(Get(cs, "paper000/fig8/rectangular/cond4").pass);
  CHECK(Get(cs, "paper000/fig8/hann/cond4").pass);
  CHECK(Get(cs, "paper000/fig8/rectangular/unstable_poles").pass);
  CHECK(Get(cs, "paper000/fig8/hann/cond2_full_band").pass);
  // Paper 002: ordering and Fig. 14.
  for (const char* k : {"sine", "triangle"}) {
    CAPTURE(k);
    CHECK(Get(cs, std::string("paper002/order/ideal/") + k + "/noncausal_over_standard").pass);
    CHECK(Get(cs, std::string("paper002/order/ideal/") + k + "/standard_over_pid").pass);
  }
  CHECK(Get(cs, "paper002/fig14/noncausal-fir-rc/pole_shift_hz").pass);
  CHECK(Get(cs, "paper002/fig14/standard-rc/pole_shift_hz").pass);
  CHECK(Get(cs, "paper000/printed-model/spectral_radius").pass);
}

TEST_CASE("every variant's simulated steady state is its linear law's prediction") {
  // Noise-free, each variant on its own stage with each of its paper's references: the
  // e_rms of the last 5 of 60 simulated periods against PredictTracking's periodic steady
  // state of the same loop (in um; the % figures divide by different ranges). A wiring
  // error in the run-time, BuildLoop or the law shows up here as a mismatch.
  constexpr int kPeriods = 60;
  // The residual transient after 55 periods of the slowest loop, fir-inverse-rc's (its
  // slowest closed-loop mode 0.999227 per sample, 0.824 per period: 0.824^55 = 2.4e-5),
  // bounds the difference; measured, every pair agrees to 10 digits.
  constexpr double kSteadyStateRel = 1e-4;
  for (const std::string& v : VariantNames()) {
    const std::string preset = OwnPreset(v);
    const ControllerDesign d = DesignFromPreset(v, preset);
    const LoopModel loop = BuildLoop(d, PlantModelFromSpec(GetPlantPreset(preset).spec));
    for (const std::string& text : PaperReferences(preset)) {
      const ReferenceSpec ref = ParseReference(text);
      const SimulationResult s = RunTracking(d, preset, ref, IdealConditions(), kPeriods, 1);
      const std::vector<double> r1 = ReferenceSamples(
          ref, d.sample_period_s, std::lround(ReferencePeriodSamples(ref, d.sample_period_s)));
      const PredictedTracking p = PredictTracking(loop, r1, {});
      CAPTURE(v, text, s.metrics.e_rms_um, p.e_rms_um);
      REQUIRE(s.metrics.finite);
      CHECK(s.metrics.e_rms_um == Approx(p.e_rms_um).epsilon(kSteadyStateRel));
    }
  }
}

TEST_CASE("RcPoleShiftHz finds the exact pole shift of a pure-delay memory with a gain") {
  // W = q z^-N: roots of 1 - q z^-N are z = q^(1/N) e^{j 2 pi k/N}: no angular shift.
  ControllerDesign d = DesignFromPreset("standard-rc", "paper-noncausal-fir");
  for (NamedBlock& b : d.blocks) {
    if (b.name == "Q") b.tf = TransferFunction::Gain(0.9, d.sample_period_s);
    if (b.name == "P1") b.tf = TransferFunction::Gain(1.0, d.sample_period_s);
  }
  constexpr double kNewtonHz = 1e-6;  // Newton's accuracy on a 500-degree polynomial
  CHECK(RcPoleShiftHz(d, 200.0) < kNewtonHz);
  // A lead of 4 samples: 1 - 0.9 z^-(N-4): poles at k/(N-4) harmonics, shift k (1/(N-4) - 1/N) fs.
  for (NamedBlock& b : d.blocks)
    if (b.name == "P1") b.tf = TransferFunction::Delay(-4, d.sample_period_s);
  const double n = d.period_samples, fs = 1.0 / d.sample_period_s;
  const int kmax = static_cast<int>(200.0 * n / fs);
  CHECK(RcPoleShiftHz(d, 200.0) ==
        Approx(kmax * fs * (1.0 / (n - 4) - 1.0 / n)).epsilon(0).margin(kNewtonHz));
}

}  // namespace
}  // namespace rcbench
