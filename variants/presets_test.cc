#include "variants/presets.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "plant/presets.h"
#include "variants/inverse_presets.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"

namespace rcbench {
namespace {

TEST_CASE("presets: the own-stage specs are paper 002's stated numbers") {
  // The cross-stage rules (docs/variants.md) must leave paper 002's own preset unchanged.
  const PidNotchSpec p = PaperNoncausalFirPidNotchSpec();
  CHECK(p.kp == 0.0);
  CHECK(p.ki_per_s == 500.0);
  CHECK(p.kd_s == 0.0);
  CHECK(p.notch_freq_hz == 509.0);
  CHECK(p.notch_zeta == 0.0045);
  CHECK(p.sample_period_s == 1e-4);
  const StandardRcSpec s = PaperNoncausalFirStandardRcSpec();
  CHECK(s.period_samples == 500);
  CHECK(s.q_cutoff_hz == 200.0);
  CHECK(s.m1_samples == 8);
  CHECK(s.m2_samples == 8);
  CHECK(s.d_ki_per_s == 200.0);
  CHECK(s.notch_freq_hz == 509.0);
  CHECK(s.notch_zeta == 0.0045);
  const NoncausalFirRcSpec f = PaperNoncausalFirNoncausalFirRcSpec();
  CHECK(f.period_samples == 500);
  CHECK(f.fir_taps == 0);
  CHECK(f.cutoff_hz == 400.0);
  CHECK(f.window == Window::kHamming);
  CHECK(f.rc_gain == 0.3);
  CHECK(f.c_ki_per_s == 1.0);
  // Paper 000's own identification: N = 250, order 6.
  const InversePresetIdentification id = InversePresetIdentificationFor("paper-fir-inversion");
  CHECK(id.period_samples == 250);
  CHECK(id.fit_order == 6);
}

TEST_CASE("presets: the leads of (18) cancel the low-frequency delay of the Q they follow") {
  // (18)'s z^4 is Q (17)'s rounded DC group delay at 5 kHz, where (17) was designed; the
  // preset's leads are the rounded delay of the Q it designs, at any rate and cut-off.
  constexpr double kPhaseStepRadPerSample = 1e-6;  // finite-difference step of the slope
  for (const double rate_hz : {5000.0, 10000.0, 20000.0, 200000.0}) {
    StandardRcSpec s = PaperNoncausalFirStandardRcSpec();
    s.sample_period_s = 1.0 / rate_hz;
    s.period_samples = static_cast<int>(rate_hz / 20.0);
    s.m1_samples = s.m2_samples = QLeadSamples(s.q_cutoff_hz, s.sample_period_s);
    const ControllerDesign d = DesignStandardRc(s);
    const TransferFunction& q = d.Block("Q");
    const double delay_samples =
        -std::arg(q.AtOmega(kPhaseStepRadPerSample)) / kPhaseStepRadPerSample;
    CAPTURE(rate_hz, delay_samples, s.m1_samples);
    CHECK(s.m1_samples == static_cast<int>(std::lround(delay_samples)));
  }
  CHECK(QLeadSamples(200.0, 1.0 / 5000.0) == 4);      // (18) as printed, at (17)'s rate
  CHECK(QLeadSamples(200.0, 1e-4) == 8);              // the presets' Q at 10 kHz
  CHECK(QLeadSamples(200.0, 1.0 / 200000.0) == 159);  // 159.15: not the 0.8 ms of 160
  CHECK(QLeadSamples(1000.0, 1e-4) == 2);             // a wider Q needs less lead (1.54)
  CHECK_THROWS_AS(QLeadSamples(200.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(QLeadSamples(5000.0, 1e-4), std::invalid_argument);  // at Nyquist
  CHECK_THROWS_AS(QLeadSamples(1e-300, 1e-4), std::invalid_argument);  // delay above 1e9
}

TEST_CASE("presets: every variant designs on every stage, own paper's stage first") {
  for (const VariantDescriptor& v : Variants()) {
    CAPTURE(v.name);
    const std::vector<std::string> names = ControllerPresetNames(v.name);
    REQUIRE(names.size() == PlantPresetNames().size());
    CHECK(names.front() == v.own_stage);
    for (const std::string& preset : names) {
      CAPTURE(preset);
      const ControllerDesign d = DesignFromPreset(v.name, preset);
      CHECK(d.variant == v.name);
      CHECK(d.structure == v.structure);
      // Each stage's design runs at that stage's own rate.
      CHECK(d.sample_period_s == GetPlantPreset(preset).spec.sample_period_s);
      if (d.structure != "feedback") CHECK(d.period_samples == PresetPeriodSamples(preset));
      // A cross-stage design says so in its notes.
      bool noted = false;
      for (const std::string& n : d.notes) noted = noted || n.find("cross-stage") != n.npos;
      CHECK(noted == (preset != names.front()));
      // The stage's actuator range, finite, is the design's.
      const PlantPreset::ActuatorRange range = GetPlantPreset(preset).actuator;
      REQUIRE(std::isfinite(range.u_min_v));
      REQUIRE(std::isfinite(range.u_max_v));
      CHECK(d.limits.u_min_v == range.u_min_v);
      CHECK(d.limits.u_max_v == range.u_max_v);
      auto c = MakeController(d);
      double u = 0.0;
      for (int n = 0; n < 2000; ++n) u = c->Step(std::sin(0.01 * n), 0.0);
      CHECK(std::isfinite(u));
    }
  }
}

TEST_CASE("presets: a design on a stage takes its actuator range, one from a model alone none") {
  const TransferFunction model = *GetPlantPreset("paper-noncausal-fir").printed_model;
  for (const VariantDescriptor& v : Variants()) {
    if (v.needs != DesignInput::kNone) continue;  // zpetc-rc, fir-inverse-rc: tested below
    CAPTURE(v.name);
    DesignRequest r;
    r.model = &model;
    const ControllerDesign from_model = v.design_from_request(r);
    CHECK_FALSE(from_model.limits.limited());
    // --preset with design options: the stage's range.
    DesignRequest on_stage;
    on_stage.stage = "hdd-pzt";
    if (v.Takes(kOptionCutoff)) on_stage.cutoff_hz = 300.0;
    const ControllerDesign d = v.design_from_request(on_stage);
    CHECK(d.limits.u_min_v == GetPlantPreset("hdd-pzt").actuator.u_min_v);
    CHECK(d.limits.u_max_v == GetPlantPreset("hdd-pzt").actuator.u_max_v);
  }
  // The data-based variants from a model or an ETFE alone: the paper's spec, unlimited.
  const InversePresetData data = IdentifyStage("paper-fir-inversion", {});
  DesignRequest r;
  r.model = &data.fitted_model;
  CHECK_FALSE(FindVariant("zpetc-rc").design_from_request(r).limits.limited());
  r.model = nullptr;
  r.etfe = &data.etfe;
  CHECK_FALSE(FindVariant("fir-inverse-rc").design_from_request(r).limits.limited());
}

TEST_CASE("presets: cross-stage paper-002 designs use N = 250 and the stage's first mode") {
  const ControllerDesign s = DesignFromPreset("standard-rc", "paper-fir-inversion");
  CHECK(s.period_samples == 250);
  CHECK(s.spec.As<StandardRcSpec>("test").notch_freq_hz == 509.0);
  const ControllerDesign f = DesignFromPreset("noncausal-fir-rc", "paper-fir-inversion");
  CHECK(f.spec.gains().at("L") == 499.0);  // 2N - 1
  const ControllerDesign z = DesignFromPreset("zpetc-rc", "paper-noncausal-fir");
  CHECK(z.period_samples == 500);
  const ControllerDesign i = DesignFromPreset("fir-inverse-rc", "paper-noncausal-fir");
  CHECK(i.period_samples == 500);
  CHECK(i.Block("H3").num.size() == 500);  // M = N taps
}

TEST_CASE("presets: every variant's own stage and every stage's paper references") {
  // The papers' pairings: paper 002 designs pid-notch, standard-rc and noncausal-fir-rc on
  // its stage; paper 000 designs zpetc-rc and fir-inverse-rc on its own.
  CHECK(OwnPreset("pid-notch") == "paper-noncausal-fir");
  CHECK(OwnPreset("standard-rc") == "paper-noncausal-fir");
  CHECK(OwnPreset("noncausal-fir-rc") == "paper-noncausal-fir");
  CHECK(OwnPreset("zpetc-rc") == "paper-fir-inversion");
  CHECK(OwnPreset("fir-inverse-rc") == "paper-fir-inversion");
  for (const std::string& v : VariantNames())
    CHECK(OwnPreset(v) == ControllerPresetNames(v).front());
  CHECK(PaperReferences("paper-fir-inversion") == std::vector<std::string>{"triangle:40Hz:5um"});
  CHECK(PaperReferences("paper-noncausal-fir") ==
        std::vector<std::string>{"sine:20Hz:1um", "triangle:20Hz:1um"});
  for (const std::string& p : PlantPresetNames()) {
    const std::string t = PaperTriangleReference(p);
    CHECK(t.rfind("triangle:", 0) == 0);
    // The stage's rate over the reference frequency is the preset's N (250 at 40 Hz, 500
    // at 20 Hz, both at 10 kHz; 840 at 120 Hz and 100.8 kHz).
    const double hz = std::stod(t.substr(t.find(':') + 1));
    CHECK(std::lround(1.0 / (hz * GetPlantPreset(p).spec.sample_period_s)) ==
          PresetPeriodSamples(p));
  }
  CHECK_THROWS_AS(OwnPreset("lqr"), std::invalid_argument);
  CHECK_THROWS_WITH(PaperReferences("paper-x"), Catch::Contains("paper-noncausal-fir"));
}

TEST_CASE("presets: unknown names are rejected with the allowed names") {
  CHECK_THROWS_WITH(DesignFromPreset("pid-notch", "paper-x"),
                    Catch::Contains("paper-noncausal-fir, paper-fir-inversion, hdd-pzt"));
  CHECK_THROWS_WITH(DesignFromPreset("zpetc-rc", "paper-x"),
                    Catch::Contains("paper-fir-inversion, paper-noncausal-fir, hdd-pzt"));
  CHECK_THROWS_WITH(ControllerPresetNames("lqr"), Catch::Contains("fir-inverse-rc"));
  CHECK_THROWS_AS(PresetPeriodSamples("paper-x"), std::invalid_argument);
}

}  // namespace
}  // namespace rcbench
