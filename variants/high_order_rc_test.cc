#include "variants/high_order_rc.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/state_space.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/controller_probe.h"
#include "variants/design_file.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"

namespace rcbench {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

HighOrderRcSpec PaperSpec(HighOrderWeights w) { return {PaperNoncausalFirStandardRcSpec(), w}; }

// Zeros of 1 - a sum_i w_i delta^i inside the unit circle, by the winding number of its
// values on the circle (the argument principle: an independent count of the roots).
int RootsInsideUnitDisk(Complex a, const std::vector<double>& w) {
  constexpr int kPoints = 20000;  // the phase steps stay far below pi for |a| <= 4
  double turns = 0.0;
  Complex prev;
  for (int k = 0; k <= kPoints; ++k) {
    const Complex d = std::polar(1.0, 2.0 * kPi * k / kPoints);
    Complex p = 0.0, dk = 1.0;
    for (double wi : w) p += wi * (dk *= d);
    const Complex f = 1.0 - a * p;
    if (k > 0) turns += std::arg(f / prev);
    prev = f;
  }
  return static_cast<int>(std::lround(turns / (2.0 * kPi)));
}

TEST_CASE("high-order-rc: the named weight sets sum to one", "[high_order_rc]") {
  for (HighOrderWeights c : {HighOrderWeights::kSecondOrder, HighOrderWeights::kThirdOrder}) {
    const std::vector<double> w = HighOrderWeightsOf(c);
    CHECK(static_cast<int>(w.size()) == HighOrderOf(c));
    double sum = 0.0;
    for (double x : w) sum += x;
    CHECK(sum == 1.0);
    CHECK(HighOrderWeightsFromOrder(HighOrderOf(c)) == c);
  }
  CHECK(HighOrderWeightsOf(HighOrderWeights::kSecondOrder) == std::vector<double>{2.0, -1.0});
  CHECK(HighOrderWeightsOf(HighOrderWeights::kThirdOrder) == std::vector<double>{3.0, -3.0, 1.0});
  CHECK_THROWS_WITH(HighOrderWeightsFromOrder(4),
                    Catch::Contains("order = 4") && Catch::Contains("{2, 3}"));
}

TEST_CASE("high-order-rc: the root bound of the sharp small-gain condition", "[high_order_rc]") {
  const std::vector<double> w2 = HighOrderWeightsOf(HighOrderWeights::kSecondOrder);
  const std::vector<double> w3 = HighOrderWeightsOf(HighOrderWeights::kThirdOrder);
  constexpr double kRoundoff = 1e-12;
  // m = 2, mu^2 - 2 a mu + a = 0: a in (0, 1) gives mu = a +- j sqrt(a - a^2), |mu| = sqrt(a);
  // a = -r gives r + sqrt(r^2 + r), below 1 only for r < 1/3 (the plain bound's 3 |a| < 1).
  for (double a : {0.1, 0.5, 0.99})
    CHECK(HighOrderRootBound(a, w2) == Approx(std::sqrt(a)).margin(kRoundoff));
  for (double r : {0.1, 1.0 / 3.0, 0.5})
    CHECK(HighOrderRootBound(-r, w2) == Approx(r + std::sqrt(r * r + r)).margin(kRoundoff));
  // m = 3 at a = 1: (mu - 1)^3, a triple root (Durand-Kerner converges linearly there).
  constexpr double kTripleRootTol = 1e-4;
  CHECK(HighOrderRootBound(1.0, w3) == Approx(1.0).margin(kTripleRootTol));
  CHECK(HighOrderRootBound(0.0, w3) < kTripleRootTol);
  // The sharp condition is far less conservative than |a| sum |w_i| < 1: a = 0.9 passes it
  // at m = 2 though 0.9 * 3 is far above 1.
  CHECK(HighOrderRootBound(0.9, w2) < 1.0);
  // bound < 1 exactly when no root delta lies inside the unit circle, over a grid of a.
  int checked = 0;
  for (const std::vector<double>& w : {w2, w3})
    for (double re = -1.5; re <= 1.5; re += 0.125)
      for (double im = -1.5; im <= 1.5; im += 0.125) {
        const Complex a(re, im);
        const double b = HighOrderRootBound(a, w);
        constexpr double kNearCircle = 1e-3;  // roots on the circle: the count is ambiguous
        if (std::abs(b - 1.0) < kNearCircle) continue;
        CAPTURE(w.size(), re, im, b);
        CHECK((RootsInsideUnitDisk(a, w) == 0) == (b < 1.0));
        ++checked;
      }
  CHECK(checked > 1200);  // of the 2 x 25 x 25 grid points
}

TEST_CASE("high-order-rc designs on every stage from standard-rc's specification",
          "[high_order_rc]") {
  const VariantDescriptor& v = FindVariant("high-order-rc");
  for (const std::string& stage : PlantPresetNames()) {
    CAPTURE(stage);
    const ControllerDesign d = DesignFromPreset("high-order-rc", stage);
    const ControllerDesign s = DesignFromPreset("standard-rc", stage);
    CHECK(d.structure == "high-order-plug-in-rc");
    CHECK(d.period_samples == PresetPeriodSamples(stage));
    CHECK(d.sample_period_s == s.sample_period_s);
    for (const char* b : {"D", "N"}) {  // standard-rc's I on the stage
      CHECK(d.Block(b).num == s.Block(b).num);
      CHECK(d.Block(b).den == s.Block(b).den);
    }
    CHECK(d.spec.As<HighOrderRcSpec>("test").base.q_cutoff_hz <=
          s.spec.As<StandardRcSpec>("test").q_cutoff_hz);
    CHECK(d.blocks.As<HighOrderRcBlocks>("test").weights == HighOrderWeights::kSecondOrder);
    CHECK(d.blocks.gains() == BlockGainValues{{"w1", 2.0}, {"w2", -1.0}});  // design.json's
    CHECK(d.spec.gains().count("w1") == 0);  // one place: the block set
    CHECK(d.spec.As<HighOrderRcSpec>("test").weights ==
          HighOrderWeights::kSecondOrder);  // spec.order restates it
    CHECK(DesignToJson(d)["spec"]["order"] == 2.0);
    // The structure's sharp condition holds on the stage's model at every grid frequency.
    const StructureDescriptor& st = FindStructure(d.structure);
    const StructureParts p = st.parts(d);
    const PartsFunction sharp = st.conditions[0].bind(p);
    const TransferFunction g = ToTransferFunction(ModalDiscrete(GetPlantPreset(stage).spec));
    double worst = 0.0;
    for (int k = 1; k < 2000; ++k) {
      const double om = kPi * (k + 0.5) / 2000;  // between the design's own grid points
      worst = std::max(worst, std::abs(sharp(g.AtOmega(om), PartResponsesAt(p, om))));
    }
    CAPTURE(worst);
    CHECK(worst < 1.0);
    // Memory: 2 N - m1 samples (mirrored), against standard-rc's N - m1.
    auto c = v.make(d, FirPrecision::kDouble);
    auto cs = MakeController(s);
    const long n = d.period_samples, m1 = -d.Block("P1").delay, m1s = -s.Block("P1").delay;
    CHECK(static_cast<long>(c->state_bytes() - cs->state_bytes()) ==
          2 * static_cast<long>(sizeof(double)) * ((2 * n - m1) - (n - m1s)));
  }
  DesignRequest r;
  r.period_samples = 400;
  r.cutoff_hz = 300.0;
  const ControllerDesign d = v.design_from_request(r);
  CHECK(d.period_samples == 400);
  CHECK(d.spec.As<HighOrderRcSpec>("test").base.q_cutoff_hz <=
        300.0);  // the option is the fit's starting cut-off
  CHECK(d.spec.As<HighOrderRcSpec>("test").weights == HighOrderWeights::kSecondOrder);
}

TEST_CASE("high-order-rc on hdd-pzt keeps Q above fs/N and learns the fundamental",
          "[high_order_rc]") {
  // hdd-pzt: fs/N = 120 Hz. Lowering Q alone with P1 = P2 needs Q at 30 Hz there; the rule
  // keeps Q at or above fs/N and searches P2's lead instead (docs/variants.md).
  const ControllerDesign d = DesignFromPreset("high-order-rc", "hdd-pzt");
  const ControllerDesign s = DesignFromPreset("standard-rc", "hdd-pzt");
  const double f0 = 1.0 / (d.period_samples * d.sample_period_s);
  CHECK(d.spec.As<HighOrderRcSpec>("test").base.q_cutoff_hz >= f0);
  const TransferFunction g = ToTransferFunction(ModalDiscrete(GetPlantPreset("hdd-pzt").spec));
  auto e_over_r = [&](const ControllerDesign& c, double f) {
    return std::abs(1.0 / (1.0 + ControllerLaw(c).AtHz(f) * g.AtHz(f)));
  };
  const double ho = e_over_r(d, f0), st = e_over_r(s, f0);
  INFO("|E/R(fs/N)|: high-order-rc " << ho << ", standard-rc " << st);
  // Measured 0.383 (standard-rc 0.254); Q at 30 Hz gave 0.961, no learning at all.
  constexpr double kFundamentalErrorBound = 0.5;
  CHECK(ho < kFundamentalErrorBound);
}

TEST_CASE("high-order-rc designs from measured data: the fitted model decides Q",
          "[high_order_rc]") {
  const PlantPreset pp = GetPlantPreset("paper-noncausal-fir");
  const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
  MeasuredPlant m;
  m.fitted_model = &g;
  m.sample_period_s = g.sample_period_s;
  m.period_samples = pp.period_samples;
  m.first_mode_hz = pp.spec.modes[0].freq_hz;
  m.first_mode_zeta = pp.spec.modes[0].zeta;
  const ControllerDesign d = FindVariant("high-order-rc").design_from_data(m);
  CHECK(d.period_samples == pp.period_samples);
  CHECK(d.spec.As<HighOrderRcSpec>("test").base.notch_freq_hz == m.first_mode_hz);
  CHECK(d.spec.As<HighOrderRcSpec>("test").weights == HighOrderWeights::kSecondOrder);
  const StructureDescriptor& st = FindStructure(d.structure);
  const StructureParts p = st.parts(d);
  const PartsFunction sharp = st.conditions[0].bind(p);
  double worst = 0.0;
  for (int k = 1; k < 2000; ++k) {
    const double om = kPi * (k + 0.5) / 2000;
    worst = std::max(worst, std::abs(sharp(g.AtOmega(om), PartResponsesAt(p, om))));
  }
  CAPTURE(worst);
  CHECK(worst < 1.0);
}

TEST_CASE("high-order-rc realisation is its law, for both weight sets", "[high_order_rc]") {
  for (HighOrderWeights w : {HighOrderWeights::kSecondOrder, HighOrderWeights::kThirdOrder}) {
    // The law is probed by a growing input (to ~1e11): without the stage's actuator range.
    const ControllerDesign d =
        testing::WithoutActuatorRange(DesignHighOrderRcOnStage("paper-noncausal-fir", w));
    HighOrderRcController c(d);
    const TransferFunction law = ControllerLaw(d);
    constexpr double kRho = 1.001;    // transient rho^-25000 ~ 1e-11 relative
    constexpr double kRelTol = 1e-6;  // round-off relative to |C|, as in standard_rc_test.cc
    for (double f_hz : {7.3, 20.0, 311.0}) {
      CAPTURE(HighOrderOf(w), f_hz);
      const Complex z0 = std::polar(kRho, 2.0 * kPi * f_hz * d.sample_period_s);
      const Complex expected = law.AtZ(z0), got = testing::MeasuredResponse(c, z0, 25000);
      CAPTURE(expected, got);
      CHECK(std::abs(got - expected) < kRelTol * std::abs(expected));
    }
  }
}

TEST_CASE("high-order-rc tracks a 20 Hz sine: the error falls to its law's", "[high_order_rc]") {
  const ControllerDesign d = DesignFromPreset("high-order-rc", "paper-noncausal-fir");
  const PlantPreset pp = GetPlantPreset("paper-noncausal-fir");
  ModalPlant plant(pp.spec);
  auto ctl = MakeController(d);
  const double ts = d.sample_period_s;
  const int n = d.period_samples;
  std::vector<double> period_max;
  double m = 0;
  for (int k = 0; k < 80 * n; ++k) {
    const double r = std::sin(2 * kPi * 20.0 * k * ts);
    const double y = plant.Output();
    plant.Step(ctl->Step(r, y));
    m = std::max(m, std::abs(r - y));
    if ((k + 1) % n == 0) period_max.push_back(m), m = 0;
  }
  const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
  const double expected = std::abs(1.0 / (1.0 + ControllerLaw(d).AtHz(20.0) * g.AtHz(20.0)));
  INFO("high-order-rc: max |e| period 2 " << period_max[1] << ", period 80 " << period_max.back()
                                          << ", |E/R(20 Hz)| " << expected);
  CHECK(period_max.back() < 0.1 * period_max[1]);  // it learns
  constexpr double kSteadyTol = 0.02;  // sampled peak of a 500-point sine, residual transient
  CHECK(period_max.back() == Approx(expected).epsilon(kSteadyTol));
}

TEST_CASE("high-order-rc anti-windup keeps the command inside the limits and recovers",
          "[high_order_rc]") {
  ControllerDesign d = DesignHighOrderRcOnStage("paper-noncausal-fir", kDefaultHighOrderWeights);
  SetActuatorLimits(d, -0.6, 0.6);  // as standard-rc's test: 0.6 V is tight but feasible
  const PlantPreset pp = GetPlantPreset("paper-noncausal-fir");
  ModalPlant plant(pp.spec);
  HighOrderRcController c(d);
  double umax = 0, last_err = 0;
  for (int k = 0; k < 80 * 500; ++k) {
    const double r = (k < 10000 ? 2.0 : 1.0) * std::sin(2 * kPi * 20.0 * k * 1e-4);
    const double y = plant.Output();
    const double u = c.Step(r, y);
    plant.Step(u);
    umax = std::max(umax, std::abs(u));
    if (k >= 79 * 500) last_err = std::max(last_err, std::abs(r - y));
  }
  CHECK(umax <= 0.6);
  const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
  const double expected = std::abs(1.0 / (1.0 + ControllerLaw(d).AtHz(20.0) * g.AtHz(20.0)));
  INFO("after 1 s of an infeasible 2 um reference, last-period max |e| = "
       << last_err << ", |E/R(20 Hz)| " << expected);
  constexpr double kSteadyTol = 0.02;  // as the tracking test
  CHECK(last_err == Approx(expected).epsilon(kSteadyTol));
}

TEST_CASE("high-order-rc rejects bad specifications and designs", "[high_order_rc]") {
  HighOrderRcSpec s = PaperSpec(HighOrderWeights::kThirdOrder);
  // 3 N samples of memory, just above kMaxPeriodSamples.
  s.base.period_samples = kMaxPeriodSamples / 3 + 1;
  CHECK_THROWS_WITH(DesignHighOrderRc(s),
                    Catch::Contains("period_samples = " + std::to_string(s.base.period_samples)) &&
                        Catch::Contains("[2, " + std::to_string(kMaxPeriodSamples / 3) + "]"));
  s = PaperSpec(HighOrderWeights::kSecondOrder);
  s.base.m1_samples = 300;
  s.base.m2_samples = 200;
  CHECK_THROWS_WITH(DesignHighOrderRc(s), Catch::Contains("m1_samples + m2_samples = 500"));
  ControllerDesign d = DesignHighOrderRc(PaperSpec(HighOrderWeights::kSecondOrder));
  // The weights are a named set by type; design.json's w1..wm are read into one or refused.
  CHECK_THROWS_WITH(d.blocks.WithGain("w2", -0.5),  // sum 1.5: no named set
                    Catch::Contains("[2, -0.5]") && Catch::Contains("[3, -3, 1]"));
  const StructureDescriptor& st = FindStructure(d.structure);
  const DesignBlocks third =
      st.blocks_from_named(d.blocks.named(), {{"w1", 3.0}, {"w2", -3.0}, {"w3", 1.0}});
  CHECK(third.As<HighOrderRcBlocks>("test").weights == HighOrderWeights::kThirdOrder);
  CHECK_THROWS_WITH(st.blocks_from_named(d.blocks.named(), {{"w1", 3.0}, {"w2", -3.0}}),
                    Catch::Contains("gains w1..w2 = [3, -3] are not a named weight set"));
  d.structure = "plug-in-rc";
  CHECK_THROWS_WITH(HighOrderRcController(d), Catch::Contains("expected high-order-rc"));
}

}  // namespace
}  // namespace rcbench
