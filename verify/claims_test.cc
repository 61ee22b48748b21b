#include "verify/claims.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "plant/presets.h"
#include "variants/presets.h"
#include "verify/floor.h"
#include "verify/loop.h"
#include "verify/papers.h"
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

TEST_CASE("every claim's verdict, under both conditions, is the one docs/verification.md states") {
  // The complete table: a new claim, or a verdict that flips, fails here until the docs and
  // this table say so. Under "sensor" each claim is the mean over 16 noise seeds, held only
  // if its 2-standard-error interval lies inside the bounds.
  const std::map<std::string, bool> expected = {
      {"paper000/table1/ideal/fir-inverse-rc/e_max_pct", false},  // 0.597 vs 0.857 +-25 %
      {"paper000/table1/ideal/fir-inverse-rc/e_rms_pct", true},
      {"paper000/table1/ideal/zpetc-rc/e_max_pct", false},  // 0.568 vs 0.834 +-25 %
      {"paper000/table1/ideal/zpetc-rc/e_rms_pct", true},
      {"paper000/table1/ideal/e_max_difference_rel", true},  // 5.0 % vs < 10 %
      {"paper000/table1/ideal/e_rms_difference_rel", true},
      // The physical sensor chain (0.25 nm plus the 0.76 nm ADC step) leaves the linear
      // loop's error: e_rms as noise-free, e_max the H1-filtered triangle corner.
      {"paper000/table1/sensor/fir-inverse-rc/e_max_pct", false},  // 0.602 vs 0.857 +-25 %
      {"paper000/table1/sensor/fir-inverse-rc/e_rms_pct", true},   // 0.114 vs 0.103 +-25 %
      {"paper000/table1/sensor/zpetc-rc/e_max_pct", false},        // 0.574 vs 0.834 +-25 %
      {"paper000/table1/sensor/zpetc-rc/e_rms_pct", true},         // 0.103 vs 0.103 +-25 %
      {"paper000/table1/sensor/e_max_difference_rel", true},
      {"paper000/table1/sensor/e_rms_difference_rel", true},
      {"paper000/fig8/rectangular/cond4", true},
      {"paper000/fig8/hann/cond4", true},
      {"paper000/fig8/hann/cond2_full_band", true},
      {"paper000/fig8/hann/cond4_full_band", false},  // 1.075 at 3.5 kHz: a reading, not a claim
      {"paper000/fig8/rectangular/unstable_poles", true},
      {"paper002/order/ideal/sine/noncausal_over_standard", true},
      {"paper002/order/ideal/sine/standard_over_pid", true},
      {"paper002/order/ideal/triangle/noncausal_over_standard", true},
      {"paper002/order/ideal/triangle/standard_over_pid", true},
      // 0.28: the sensor chain's noise is far below both controllers' errors.
      {"paper002/order/sensor/sine/noncausal_over_standard", true},
      {"paper002/order/sensor/sine/standard_over_pid", true},
      {"paper002/order/sensor/triangle/noncausal_over_standard", true},
      {"paper002/order/sensor/triangle/standard_over_pid", true},
      {"paper002/fig14/noncausal-fir-rc/pole_shift_hz", true},
      {"paper002/fig14/standard-rc/pole_shift_hz", true},
      {"paper000/printed-model/spectral_radius", true},
  };
  std::map<std::string, bool> got;
  for (const ClaimConditions& cond : {IdealConditions(), SensorConditions(Paper000().stage)}) {
    ClaimOptions o;
    o.conditions = cond;
    o.seeds = 16;
    for (const ClaimCheck& c : CheckPaperClaims(o)) {
      CAPTURE(c.id, c.value, c.standard_error, c.lo, c.hi, c.message);
      CHECK(c.seeds ==
            (cond.name == "sensor" && c.id.find("/sensor/") != std::string::npos ? 16 : 1));
      CHECK(std::isfinite(c.value));
      CHECK(c.standard_error >= 0.0);
      got[c.id] = c.pass;
    }
  }
  for (const auto& [id, holds] : expected) {
    CAPTURE(id);
    REQUIRE(got.count(id) == 1);
    CHECK(got.at(id) == holds);
  }
  CHECK(got.size() == expected.size());
}

TEST_CASE("a claim under noise holds only if its mean's 2-standard-error interval does") {
  // Paper 002's sine ratio at 38.9 nm of sensor noise (the identification experiment's
  // 40 dB), where both controllers sit at the noise floor: one seed can land either side of
  // 1, the mean cannot.
  ClaimOptions o;
  o.conditions = {
      "sensor",
      {.sensor_std_um = 0.0389, .adc_lsb_um = SensorConditions(Paper002().stage).noise.adc_lsb_um}};
  int below = 0, above = 0;
  for (unsigned long long seed = 1; seed <= 8; ++seed) {
    o.seed = seed;
    o.seeds = 1;
    const ClaimCheck c =
        Get(CheckPaperClaims(o), "paper002/order/sensor/sine/noncausal_over_standard");
    (c.value < 1.0 ? below : above) += 1;
    CHECK(c.standard_error == 0.0);
  }
  CAPTURE(below, above);
  CHECK(below >= 1);  // single realisations straddle the bound...
  CHECK(above >= 1);
  o.seed = 7;
  o.seeds = 16;
  const ClaimCheck m =
      Get(CheckPaperClaims(o), "paper002/order/sensor/sine/noncausal_over_standard");
  CAPTURE(m.value, m.standard_error, m.message);
  CHECK(m.standard_error > 0.0);
  CHECK(m.value - 2.0 * m.standard_error > 1.0);  // ...the mean of 16 does not
  CHECK_FALSE(m.pass);
  o.seeds = 0;
  CHECK_THROWS_AS(CheckPaperClaims(o), std::invalid_argument);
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
  d.blocks = d.blocks.With("Q", TransferFunction::Gain(0.9, d.sample_period_s))
                 .With("P1", TransferFunction::Gain(1.0, d.sample_period_s));
  constexpr double kNewtonHz = 1e-6;  // Newton's accuracy on a 500-degree polynomial
  CHECK(RcPoleShiftHz(d, 200.0) < kNewtonHz);
  // A lead of 4 samples: 1 - 0.9 z^-(N-4): poles at k/(N-4) harmonics, shift k (1/(N-4) - 1/N) fs.
  d.blocks = d.blocks.With("P1", TransferFunction::Delay(-4, d.sample_period_s));
  const double n = d.period_samples, fs = 1.0 / d.sample_period_s;
  const int kmax = static_cast<int>(200.0 * n / fs);
  CHECK(RcPoleShiftHz(d, 200.0) ==
        Approx(kmax * fs * (1.0 / (n - 4) - 1.0 / n)).epsilon(0).margin(kNewtonHz));
}

}  // namespace
}  // namespace rcbench
