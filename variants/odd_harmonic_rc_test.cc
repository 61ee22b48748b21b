#include "variants/odd_harmonic_rc.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>

#include "io/input_error.h"
#include "plant/presets.h"
#include "variants/design_file.h"
#include "variants/presets.h"
#include "variants/registry.h"

namespace rcbench {
namespace {

constexpr const char* kOdd = "odd-harmonic-rc";
constexpr const char* kStage = "paper-noncausal-fir";  // paper 002's stage, N = 500 at 10 kHz

TEST_CASE("odd-harmonic-rc: N must be even, and the leads fit the half-period memory",
          "[odd_harmonic_rc]") {
  OddHarmonicRcSpec s = OddHarmonicRcPresetSpec(kStage);
  s.period_samples = 501;
  CHECK_THROWS_WITH(DesignOddHarmonicRc(s), Catch::Contains("period_samples = 501") &&
                                                Catch::Contains("even number in [4, 1e6]"));
  s.period_samples = 2;  // N/2 = 1 leaves no memory
  CHECK_THROWS_WITH(DesignOddHarmonicRc(s), Catch::Contains("period_samples = 2"));
  // m1 + m2 = 16 fits standard-rc's N - 1 = 29 but not the odd memory's N/2 - 1 = 14.
  s.period_samples = 30;
  CHECK_THROWS_WITH(DesignOddHarmonicRc(s), Catch::Contains("m1_samples + m2_samples = 16") &&
                                                Catch::Contains("N/2-1 = 14"));
  StandardRcSpec st = s;
  CHECK_NOTHROW(DesignStandardRc(st));
  // Every way to a design says so.
  const VariantDescriptor& v = FindVariant(kOdd);
  DesignRequest r;
  r.stage = kStage;
  r.period_samples = 499;
  CHECK_THROWS_WITH(v.design_from_request(r),
                    Catch::Contains("period_samples = 499") && Catch::Contains("even"));
  MeasuredPlant m{.sample_period_s = 1e-4,
                  .period_samples = 251,
                  .first_mode_hz = 500.0,
                  .first_mode_zeta = 0.01};
  CHECK_THROWS_WITH(v.design_from_data(m), Catch::Contains("period_samples = 251"));
  // Another field's error names the field, through standard-rc's checks on N/2.
  s = OddHarmonicRcPresetSpec(kStage);
  s.q_cutoff_hz = -1.0;
  CHECK_THROWS_WITH(DesignOddHarmonicRc(s),
                    Catch::Contains("DesignOddHarmonicRc") && Catch::Contains("q_cutoff_hz = -1"));
}

TEST_CASE("odd-harmonic-rc: design.json with an odd period is refused, naming the field",
          "[odd_harmonic_rc]") {
  const ControllerDesign d = DesignFromPreset(kOdd, kStage);
  nlohmann::ordered_json j = DesignToJson(d);
  CHECK(DesignFromJson(j, "d.json").period_samples == 500);  // the preset reads back
  j["period_samples"] = 499;
  j["spec"]["period_samples"] = 499;
  try {
    DesignFromJson(j, "d.json");
    FAIL("an odd period was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("d.json") && Catch::Contains("period_samples") &&
                             Catch::Contains("even number"));
  }
  // standard-rc's restatement checks run too.
  j = DesignToJson(d);
  j["gains"]["m1"] = 3;
  CHECK_THROWS_WITH(DesignFromJson(j, "d.json"), Catch::Contains("gains.m1"));
}

TEST_CASE("odd-harmonic-rc: half the memory of standard-rc on every stage", "[odd_harmonic_rc]") {
  const StructureDescriptor& odd_s = FindStructure(FindVariant(kOdd).structure);
  for (const std::string& stage : PlantPresetNames()) {
    CAPTURE(stage);
    const ControllerDesign odd = DesignFromPreset(kOdd, stage);
    const ControllerDesign std_d = DesignFromPreset("standard-rc", stage);
    const int n = PresetPeriodSamples(stage);
    REQUIRE(odd.period_samples == n);
    const int m1 = -odd.Block("P1").delay;
    REQUIRE(m1 == -std_d.Block("P1").delay);  // the same Q and leads as standard-rc
    // The memory loop W = -Q P1 z^-(N/2): its pure delay is N/2 - m1, standard-rc's N - m1.
    const TransferFunction w = odd_s.memory(odd_s.parts(odd));
    CHECK(w.delay == n / 2 - m1);
    const StructureDescriptor& std_s = FindStructure(std_d.structure);
    CHECK(std_s.memory(std_s.parts(std_d)).delay == n - m1);
    // Run time: the delay line of q holds N/2 - m1 samples instead of N - m1 (a mirrored
    // window, 2 doubles a sample); the filters are the same.
    const auto odd_c = MakeController(odd), std_c = MakeController(std_d);
    CHECK(std_c->state_bytes() - odd_c->state_bytes() ==
          static_cast<std::size_t>(n / 2) * 2 * sizeof(double));
  }
}

TEST_CASE("odd-harmonic-rc: C(z) has the internal model at the odd harmonics only",
          "[odd_harmonic_rc]") {
  const ControllerDesign d = DesignFromPreset(kOdd, kStage);
  const TransferFunction c = ControllerLaw(d);
  const ControllerDesign s = DesignFromPreset("standard-rc", kStage);
  const TransferFunction cs = ControllerLaw(s);
  const double f0 = 1.0 / (d.period_samples * d.sample_period_s);  // 20 Hz
  // 1/|1 - W|: at an odd harmonic 1 - W = 1 - |Q| e^{j phase error} is near 0; at an even
  // one 1 - W = 1 + Q P1 ~ 2. A factor 10 separates them (standard-rc's own test reads the
  // same factor between its harmonics and the valleys).
  constexpr double kPeakOverValley = 10.0;
  for (int k = 1; k <= 5; k += 2) {
    const double odd_peak = std::abs(c.AtHz(k * f0)), even = std::abs(c.AtHz((k + 1) * f0));
    CAPTURE(k, odd_peak, even);
    CHECK(odd_peak > kPeakOverValley * even);
    // standard-rc has its peak at the even harmonic too (where Q still passes: its peaks
    // fall with k, and by 120 Hz they are down to ~1.5).
    if (k + 1 <= 4) CHECK(std::abs(cs.AtHz((k + 1) * f0)) > kPeakOverValley * even);
  }
  // The memory's poles: z^(N/2) = -1 for Q = 1, so none at DC; the memory keeps C finite
  // there apart from D's integrator: (1 - z^-1) C(z) at z = 1 is finite for odd-harmonic-rc,
  // while standard-rc's 1/(1 - Q(1)) makes C a double integrator.
  const double near_dc_hz = 1e-3;
  const double w = 2 * std::numbers::pi * near_dc_hz * d.sample_period_s;
  const std::complex<double> one_minus_zinv = 1.0 - std::polar(1.0, -w);
  // odd-harmonic-rc: (1 - z^-1) C -> Ki Ts (1 - W + P2 W)/(1 - W) = 0.02 x 1/2 at DC, W(1) = -1.
  // standard-rc: it grows as Ki Ts / ((N - m1 + Q's delay) w), 62 at 1 mHz.
  constexpr double kDoubleIntegratorLevel = 1.0;
  CHECK(std::abs(one_minus_zinv * c.AtHz(near_dc_hz)) < kDoubleIntegratorLevel);
  CHECK(std::abs(one_minus_zinv * cs.AtHz(near_dc_hz)) > kDoubleIntegratorLevel);
}

TEST_CASE("odd-harmonic-rc: its run time is standard-rc's step on -Q and the half period",
          "[odd_harmonic_rc]") {
  ControllerDesign d = DesignFromPreset(kOdd, kStage);
  ControllerDesign p = OddHarmonicAsPlugIn(d);
  CHECK(p.period_samples == d.period_samples / 2);
  CHECK(p.Block("Q").num[0] == -d.Block("Q").num[0]);
  CHECK(p.Block("Q").den == d.Block("Q").den);
  // Same commands sample for sample from the variant's own controller and standard-rc's
  // controller on the equivalent plug-in design, with actuator limits hit.
  d.limits = {-0.05, 0.05};
  p.limits = d.limits;
  const auto a = MakeController(d), b = MakeController(p);
  int clipped = 0;
  for (int n = 0; n < 3000; ++n) {
    const double r = std::sin(2 * std::numbers::pi * n / 500.0);
    const double y = 0.5 * std::sin(2 * std::numbers::pi * n / 500.0 - 0.3);
    const double ua = a->Step(r, y);
    REQUIRE(ua == b->Step(r, y));
    clipped += std::abs(ua) == 0.05;
  }
  CHECK(clipped > 0);
  // An odd N never reaches a run time.
  ControllerDesign odd_n = DesignFromPreset(kOdd, kStage);
  odd_n.period_samples = 499;
  CHECK_THROWS_WITH(MakeController(odd_n), Catch::Contains("period_samples = 499"));
}

}  // namespace
}  // namespace rcbench
