#include "verify/stability.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/format.h"
#include "plant/frequency_response_data.h"
#include "plant/frf_file.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/presets.h"
#include "verify/hand_designs_test.h"
#include "verify/loop.h"

namespace rcbench {
namespace {

constexpr double kTs = 1e-4;

// A plant with an exact first-order inverse: G = z^-1 0.5 / (1 - 0.5 z^-1).
TransferFunction SimplePlant() { return {{0.5}, {1.0, -0.5}, 1, kTs}; }

// Hann-windowed linear-phase low-pass with `half` samples of delay (2 half + 1 taps).
std::vector<double> HannLowPass(int half, double cutoff_hz) {
  std::vector<double> h(2 * half + 1);
  double sum = 0.0;
  for (int n = -half; n <= half; ++n) {
    const double wc = 2.0 * std::numbers::pi * cutoff_hz * kTs;
    const double sinc = n == 0 ? wc / std::numbers::pi : std::sin(wc * n) / (std::numbers::pi * n);
    const double win = 0.5 + 0.5 * std::cos(std::numbers::pi * n / (half + 1));
    h[n + half] = sinc * win;
    sum += h[n + half];
  }
  for (double& x : h) x /= sum;
  return h;
}

// A fig2-rc design with an exact inverse: H3 G = z^-d, H2 = z^-d, H1 = low-pass z^-(N-d).
ControllerDesign ExactInverseFig2(int n, int d, double gain_error) {
  ControllerDesign c;
  c.variant = "hand-fig2";
  c.structure = "fig2-rc";
  c.sample_period_s = kTs;
  c.period_samples = n;
  std::vector<NamedBlock> named;
  named.push_back({"H1", TransferFunction::Fir(HannLowPass((n - d) / 2, 1000.0), 0, kTs)});
  named.push_back({"H2", TransferFunction::Delay(d, kTs)});
  // H3 = gain_error * 2 (1 - 0.5 z^-1) z^-(d-1).
  named.push_back({"H3", {{2.0 * gain_error, -1.0 * gain_error}, {1.0}, d - 1, kTs}});
  c.blocks = testing::BlocksOf(c.structure, named);
  return c;
}

TEST_CASE("RefinedPeak finds the continuous maximum of a lightly damped resonance") {
  ModalSpec s{.modes = {{509.0, 0.0045, 1.9}},
              .filter_poles_hz = {},
              .delay_samples = 0,
              .sample_period_s = kTs};
  const TransferFunction g = ToTransferFunction(ModalDiscrete(s));
  const int m = 1024;  // deliberately coarse: the peak falls between bins
  const std::vector<Complex> v = UniformResponse(g, m);
  std::vector<double> a;
  for (auto z : v) a.push_back(std::abs(z));
  const Peak p = RefinedPeak(
      a, m, [&](double w) { return std::abs(g.AtOmega(w)); }, 4);
  // Reference: brute force on a 2^22-point grid around the resonance.
  double best = 0.0;
  const double w0 = 2 * std::numbers::pi * 500 * kTs, w1 = 2 * std::numbers::pi * 520 * kTs;
  for (int i = 0; i <= (1 << 20); ++i)
    best = std::max(best, std::abs(g.AtOmega(w0 + (w1 - w0) * i / double(1 << 20))));
  constexpr double kPeakRelTol = 1e-6;  // brute-force grid step 2e-5 Hz on a 4.6 Hz wide peak
  CHECK(p.value == Approx(best).epsilon(kPeakRelTol));
  CHECK(p.value > *std::max_element(a.begin(), a.end()) * 1.01);  // refinement mattered
  CHECK(p.omega_rad_per_sample / (2 * std::numbers::pi * kTs) == Approx(509.0).epsilon(1e-3));
}

TEST_CASE("fig2-rc conditions: an exact inverse passes, a doubled gain violates (4)") {
  const TransferFunction g = SimplePlant();
  const auto ok = SmallGainChecks(ExactInverseFig2(100, 3, 1.0), g);
  REQUIRE(ok.size() == 5);
  CHECK(ok[0].name == "cond2");
  CHECK(ok[4].name == "G-stable");
  CHECK(ok[4].value == Approx(0.5).epsilon(1e-12));
  CHECK(ok[4].pass);
  constexpr double kExact = 1e-12;  // H2 - H3 G cancels exactly up to roundoff
  CHECK(ok[2].value < kExact);
  CHECK(ok[0].value < kExact);
  // A unit-DC Hann low-pass has |H1| >= 1 (DC) with a small pass-band ripple above it.
  CHECK(ok[1].value >= 1.0 - 1e-12);
  CHECK(ok[1].value < 1.01);
  CHECK(AllPass({ok[0], ok[2], ok[3]}));
  // Gain error 2.5: |H2 - H3 G| = |1 - 2.5| = 1.5 everywhere.
  const auto bad = SmallGainChecks(ExactInverseFig2(100, 3, 2.5), g);
  CHECK(bad[2].value == Approx(1.5).epsilon(1e-9));
  CHECK_FALSE(bad[2].pass);
}

TEST_CASE("fig2-rc: the three norms pass on an unstable plant, G-stable fails") {
  // cond2 bounds ||H1 (H2 - H3 G)||, which proves stability only if G is stable. Here H1 =
  // 0.5, H2 = 0, H3 = 0.9 and G = z^-1 / (1 - 2 z^-1): cond2 0.45, cond3 0.5, cond4 0.9, and
  // the closed loop has a pole at 1.55.
  ControllerDesign d;
  d.variant = "hand-fig2";
  d.structure = "fig2-rc";
  d.sample_period_s = kTs;
  d.period_samples = 100;
  std::vector<NamedBlock> named;
  named.push_back({"H1", TransferFunction::Gain(0.5, kTs)});
  named.push_back({"H2", TransferFunction::Gain(0.0, kTs)});
  named.push_back({"H3", TransferFunction::Gain(0.9, kTs)});
  d.blocks = testing::BlocksOf(d.structure, named);
  const TransferFunction g{{1.0}, {1.0, -2.0}, 1, kTs};
  const auto r = SmallGainChecks(d, g);
  REQUIRE(r.size() == 5);
  CHECK(r[0].value == Approx(0.45).epsilon(1e-9));
  CHECK(r[1].value == Approx(0.5).epsilon(1e-12));
  CHECK(r[2].value == Approx(0.9).epsilon(1e-9));
  CHECK(AllPass({r[0], r[1], r[2], r[3]}));
  CHECK(r[4].name == "G-stable");
  CHECK(r[4].value == Approx(2.0).epsilon(1e-12));
  CHECK_FALSE(r[4].pass);
  CHECK_FALSE(AllPass(r));
}

TEST_CASE("plug-in-rc: a condition at an integrator's pole is read as its limit, not lost") {
  // I integrates, so at DC I G S = inf * 0 on the grid; its limit is 1. With P2 = 0 the
  // condition is |W| = |Q|, a 1.6 Hz low-pass of DC gain 1.01 that falls below 1 within two
  // grid bins: the NaN DC bin (and its neighbour) must not drop out of the peak search,
  // or the check passes (reading 0.0 on the grid, 0.016 on the data, whose NaN DC bin the
  // next bin overwrites).
  ControllerDesign d;
  d.variant = "hand-plug-in";
  d.structure = "plug-in-rc";
  d.sample_period_s = kTs;
  d.period_samples = 100;
  const double a = 0.999;
  std::vector<NamedBlock> named;
  named.push_back({"Q", {{1.01 * (1 - a)}, {1.0, -a}, 0, kTs}});
  named.push_back({"P1", TransferFunction::Gain(1.0, kTs)});
  named.push_back({"P2", TransferFunction::Gain(0.0, kTs)});
  named.push_back({"D", {{0.02}, {1.0, -1.0}, 1, kTs}});
  d.blocks = testing::BlocksOf(d.structure, named);
  const auto r = SmallGainChecks(d, SimplePlant());
  REQUIRE(r[0].name == "small-gain");
  CHECK(r[0].value == Approx(1.01).epsilon(1e-9));
  CHECK(r[0].worst_freq_hz < 1e-3);
  CHECK_FALSE(r[0].pass);
  // On data with a DC bin, the same limit.
  const FrequencyResponseData data = SampleOnGrid(SimplePlant(), 100);
  REQUIRE(data.freq_hz.front() == 0.0);
  const auto rd = SmallGainChecksOnData(d, data);
  CHECK(rd[0].value == Approx(1.01).epsilon(1e-9));
  CHECK_FALSE(rd[0].pass);
}

TEST_CASE("checks refuse a plant at another sample period, naming both") {
  const ControllerDesign d = ExactInverseFig2(100, 3, 1.0);
  const TransferFunction g20k{{0.5}, {1.0, -0.5}, 1, 5e-5};
  CHECK_THROWS_WITH(SmallGainChecks(d, g20k),
                    Catch::Contains("sample_period_s = 0.0001 s") && Catch::Contains("5e-05 s"));
  CHECK_THROWS_AS(BuildLoop(d, PlantModel{.tf = g20k, .ss = std::nullopt}), std::invalid_argument);
  CHECK_THROWS_AS(ConditionInBand(d, g20k, "cond2", 0.0, 1000.0), std::invalid_argument);
  FrequencyResponseData data = SampleOnGrid(g20k, 100);
  CHECK_THROWS_AS(SmallGainChecksOnData(d, data), std::invalid_argument);
  // The same period printed differently (1/10000 and 1e-4 are one double) is no mismatch,
  // nor is a difference within kSamplePeriodRelTol.
  CHECK_NOTHROW(SmallGainChecks(d, {{0.5}, {1.0, -0.5}, 1, 1.0 / 10000.0}));
  CHECK_NOTHROW(SmallGainChecks(d, {{0.5}, {1.0, -0.5}, 1, 1e-4 * (1 + 1e-12)}));
}

TEST_CASE("checks on raw data agree with the model on the data's own bins") {
  const TransferFunction g = ToTransferFunction(ModalDiscrete({.modes = {{509.0, 0.0045, 1.9}},
                                                               .filter_poles_hz = {},
                                                               .delay_samples = 0,
                                                               .sample_period_s = kTs}));
  ControllerDesign d = ExactInverseFig2(250, 3, 0.9);
  const FrequencyResponseData data = SampleOnGrid(g, 250);
  const auto on_data = SmallGainChecksOnData(d, data);
  const auto on_model = SmallGainChecks(d, g);
  // The model adds G-stable, the plant's pole radius, which data cannot show.
  REQUIRE(on_data.size() + 1 == on_model.size());
  CHECK(on_model.back().name == "G-stable");
  for (size_t i = 0; i < 3; ++i) {
    CAPTURE(on_data[i].name);
    // The model grid contains the data bins and more: its peak can only be higher.
    CHECK(on_model[i].value >= on_data[i].value * (1 - 1e-12));
    // The worst data bin is one of the data's frequencies.
    const double bin_hz = 1.0 / (250 * kTs);
    CHECK(std::abs(std::remainder(on_data[i].worst_freq_hz, bin_hz)) < 1e-9);
  }
}

TEST_CASE("feedback structure on data: loop gain and sensitivity peak, for information only") {
  // L = 0.5 z^-1 / (1 - z^-1) on G = 1: 1 + L = (1 - 0.5 z^-1)/(1 - z^-1), so
  // |S| = |1 - z^-1| / |1 - 0.5 z^-1|, largest at Nyquist: 2 / 1.5. The loop is stable
  // (pole 0.5), yet |C G| is above 1 near DC: no small-gain verdict exists on data.
  const ControllerDesign d = testing::HandFeedback("hand-i", {{0.5}, {1.0, -1.0}, 1, kTs});
  const FrequencyResponseData data = SampleOnGrid(TransferFunction::Gain(1.0, kTs), 100);
  const auto r = SmallGainChecksOnData(d, data);
  REQUIRE(r.size() == 2);
  CHECK(r[0].name == "loop-on-data");
  CHECK(r[1].name == "sensitivity-on-data");
  CHECK(r[0].informational);
  CHECK(r[1].informational);
  CHECK_FALSE(r[0].pass);  // |C G| -> inf at DC
  CHECK(r[1].value == Approx(2.0 / 1.5).epsilon(1e-12));
  CHECK(r[1].worst_freq_hz == Approx(0.5 / kTs));
  CHECK(r[1].bound == kSensitivityPeakGuideline);
  CHECK(r[1].pass);
  // Informational values never fail AllPass; a real condition still does.
  CHECK(AllPass(r));
  std::vector<CheckResult> with_real = r;
  with_real.push_back({"cond", 2.0, 1.0, false, 0.0, "a real condition"});
  CHECK_FALSE(AllPass(with_real));
}

TEST_CASE("feedback structure: margins of a known loop") {
  // L = k z^-1 / (1 - z^-1): phase -90 - w/2 ... crosses -180 at w = pi where |L| = k/2.
  const ControllerDesign d = testing::HandFeedback("hand-i", {{0.5}, {1.0, -1.0}, 1, kTs});
  const auto r = SmallGainChecks(d, TransferFunction::Gain(1.0, kTs));
  REQUIRE(r.size() == 2);
  // Closed loop 1 - z^-1 + 0.5 z^-1: pole 0.5.
  CHECK(r[0].value == Approx(0.5).epsilon(1e-12));
  CHECK(r[0].pass);
  const Margins mg = LoopMargins(Series(d.blocks[0].tf, TransferFunction::Gain(1.0, kTs)));
  CHECK(mg.gain_margin == Approx(4.0).epsilon(1e-6));  // |L(-1)| = 0.5/2 = 0.25
}

TEST_CASE("feedback structure: an unstable loop has no gain margin to pass") {
  // C = 0.1 z^-1 / (1 - z^-1) on G = -z^-1 0.5 / (1 - 0.5 z^-1): the negative DC gain makes
  // the integrator push the wrong way (a closed-loop pole above 1), and the only phase
  // crossover on the circle is at w = pi with |L| = 0.05 / 3: 1/GM read 0.017 and passed.
  const ControllerDesign d = testing::HandFeedback("hand-i", {{0.1}, {1.0, -1.0}, 1, kTs});
  const TransferFunction g{{-0.5}, {1.0, -0.5}, 1, kTs};
  const auto r = SmallGainChecks(d, g);
  REQUIRE(r.size() == 2);
  CHECK(r[0].value > 1.0);
  CHECK_FALSE(r[0].pass);
  CHECK(r[1].name == "inverse-gain-margin");
  CHECK_FALSE(r[1].pass);
  CHECK(std::isinf(r[1].value));
  CHECK_THAT(r[1].message, Catch::Contains("unstable"));
  const Margins mg = LoopMargins(Series(d.blocks[0].tf, g));
  CHECK(1.0 / mg.gain_margin ==
        Approx(0.05 / 3.0).epsilon(1e-9));  // the finite reading of the margin alone
}

TEST_CASE("phase margin is signed: a loop past -180 deg at crossover reads negative") {
  // L = z^-3 / (1 - z^-1): |L| = 1 / (2 sin(w/2)) = 1 at w = pi/3, where arg L = -2.5 w -
  // pi/2 = -240 deg: PM = -60 deg (the closed loop z^3 - z^2 + 1 has poles of radius 1.15).
  const TransferFunction l{{1.0}, {1.0, -1.0}, 3, kTs};
  const Margins mg = LoopMargins(l);
  CHECK(mg.phase_margin_deg == Approx(-60.0).epsilon(1e-9));
  CHECK(mg.gain_crossover_hz == Approx(1.0 / (6 * kTs)).epsilon(1e-9));
  CHECK(FeedbackSpectralRadius(TransferFunction::Gain(1.0, kTs), l) > 1.0);
}

TEST_CASE("parallel-rc small gain is 1 - (1 - H)(1 + C G) from the law with its DC mode removed") {
  // The check evaluates |H (1 - K G) - G Cfb (1 - H)| with the root z = 1 that the
  // integrating Cfb and 1 - H share cancelled. Independently: with the total law
  // C = Cfb + K H/(1 - H) (ControllerLaw, variants/, which cancels the same root), the
  // function is 1 - (1 - H)(1 + C G). At DC, where the law is not defined, it has the closed
  // form 1 - G(1) (K + Ki Ts N): H(1) = 1 and (1 - H)/(1 - z^-1) at z = 1 is H's centroid
  // lag N (symmetric taps about lag N, unit sum), Cfb = Ki Ts z^-1/(1 - z^-1).
  for (const char* stage : {"paper-noncausal-fir", "paper-fir-inversion"}) {
    CAPTURE(stage);
    const ControllerDesign d = DesignFromPreset("noncausal-fir-rc", stage);
    REQUIRE(d.structure == "parallel-rc");
    const TransferFunction g = PlantModelFromSpec(GetPlantPreset(stage).spec).tf;
    const TransferFunction c = ControllerLaw(d);
    const TransferFunction h = d.Block("H");
    auto independent = [&](double f_hz) {
      return std::abs(1.0 - (1.0 - h.AtHz(f_hz)) * (1.0 + c.AtHz(f_hz) * g.AtHz(f_hz)));
    };
    const double nyquist_hz = 0.5 / d.sample_period_s;
    const CheckResult r = ConditionInBand(d, g, "small-gain", 0.0, nyquist_hz);
    CAPTURE(r.value, r.worst_freq_hz);
    // At the check's own worst frequency: the same number, to rounding of a 999-tap sum.
    constexpr double kSameNumberRel = 1e-9;
    CHECK(independent(r.worst_freq_hz) == Approx(r.value).epsilon(kSameNumberRel));
    // At DC (the band's lower end): the closed form, not the 1 of the undeflated function.
    const CheckResult dc = ConditionInBand(d, g, "small-gain", 0.0, 1e-9);
    const double ki_ts = d.spec.As<NoncausalFirRcSpec>("test").c_ki_per_s * d.sample_period_s;
    const double closed_form =
        std::abs(1.0 - g.AtHz(0.0).real() * (d.blocks.gains().at("K") + ki_ts * d.period_samples));
    CAPTURE(dc.value, closed_form);
    CHECK(dc.value == Approx(closed_form).epsilon(kSameNumberRel));
    // Over 0.1 Hz .. Nyquist on a 25 mHz grid: never above the check's maximum, and close to
    // it (the narrowest feature, the 509 Hz mode, is 2 zeta f = 5 Hz wide, 200 grid steps).
    constexpr int kPoints = 200000;
    constexpr double kLoHz = 0.1;
    constexpr double kGridRel = 1e-3;
    double grid_max = dc.value;
    for (int i = 0; i <= kPoints; ++i)
      grid_max = std::max(grid_max, independent(kLoHz + (nyquist_hz - kLoHz) * i / kPoints));
    CAPTURE(grid_max);
    CHECK(grid_max <= r.value * (1 + kSameNumberRel));
    CHECK(grid_max >= r.value * (1 - kGridRel));
    // A real condition: it holds over the whole band, DC included.
    CHECK(r.pass);
    CHECK(r.value < 1.0);
  }
}

TEST_CASE("PlantModelFromSpec refuses a coefficient form that has lost the modes") {
  ModalSpec s = GetPlantPreset("paper-fir-inversion").spec;
  CHECK_NOTHROW(PlantModelFromSpec(s));  // 10 kHz: 5.3e-8
  s.sample_period_s = 2e-5;              // 50 kHz: 4.3e-8
  CHECK_NOTHROW(PlantModelFromSpec(s));
  s.sample_period_s = 1e-5;  // 100 kHz: 2.1e-5 at the 509 Hz mode
  CHECK_THROWS_WITH(PlantModelFromSpec(s),
                    Catch::Contains("kPlantCoefficientRelTol") && Catch::Contains("Ts = 1e-05 s"));
  ModalSpec one = GetPlantPreset("paper-noncausal-fir").spec;  // one mode: 1e-11 at 100 kHz
  one.sample_period_s = 1e-5;
  CHECK_NOTHROW(PlantModelFromSpec(one));
}

}  // namespace
}  // namespace rcbench

namespace rcbench {
namespace {

// issue 30 item 6: a design verify cannot finish is refused at design time. The grids of
// the small-gain checks and of the argument principle are 16x the longest block span,
// rounded up to a power of two; at kMaxPeriodSamples they stay at 2^22 points (verify of
// noncausal-fir-rc at N = 1e5: 41 s, 320 MB), where N = 1e6 made 2^25 (past 120 s, 2.3 GB).
constexpr int kMaxVerifyGridPoints = 1 << 22;

TEST_CASE("verify's grids at the longest accepted N stay at 2^22 points, and N = 1e6 is refused",
          "[stability][long_memory]") {
  const PlantModel plant = PlantModelFromSpec(GetPlantPreset("paper-noncausal-fir").spec);
  NoncausalFirRcSpec nc = NoncausalFirRcPresetSpec("paper-noncausal-fir");
  StandardRcSpec sr = StandardRcPresetSpec("paper-noncausal-fir");
  nc.period_samples = sr.period_samples = kMaxPeriodSamples;
  for (const ControllerDesign& d : {DesignNoncausalFirRc(nc), DesignStandardRc(sr)}) {
    CAPTURE(d.variant);
    const int grid = GridSizeFor(LongestBlockSpan(BuildLoop(d, plant)), 16, 1024);
    CHECK(grid <= kMaxVerifyGridPoints);
  }
  nc.period_samples = 1000000;  // the design: 64 MB of design.json
  CHECK_THROWS_WITH(DesignNoncausalFirRc(nc),
                    Catch::Contains("period_samples") &&
                        Catch::Contains("[2, " + std::to_string(kMaxPeriodSamples) + "]"));
}

}  // namespace
}  // namespace rcbench

namespace rcbench {
namespace {

TEST_CASE("checks on raw data take a measured response at any spacing (frf.csv)") {
  const TransferFunction g = ToTransferFunction(ModalDiscrete({.modes = {{509.0, 0.0045, 1.9}},
                                                               .filter_poles_hz = {},
                                                               .delay_samples = 0,
                                                               .sample_period_s = kTs}));
  const ControllerDesign d = ExactInverseFig2(250, 3, 0.9);
  // An analyzer's log-spaced points, through the frf.csv reader (no grid).
  std::string text = "# sample_rate_hz = 10000\nfreq_hz,re,im\n";
  for (double f : LogGridHz(10.0, 4900.0, 157)) {
    const Complex v = g.AtHz(f);
    text += FormatSignificant(f, kRoundTripDigits) + "," +
            FormatSignificant(v.real(), kRoundTripDigits) + "," +
            FormatSignificant(v.imag(), kRoundTripDigits) + "\n";
  }
  const FrequencyResponseData data = ParseFrfCsv(text, "frf.csv", {});
  REQUIRE(data.period_samples == 0);
  const auto on_data = SmallGainChecksOnData(d, data);
  const auto on_model = SmallGainChecks(d, g);
  REQUIRE(on_data.size() + 1 == on_model.size());
  // 17 digits of the frequency and the value: a condition's value agrees to ~1e-15; a band of
  // 1e-9 relative around a point moves a 509 Hz, zeta 0.0045 resonance's response by ~1e-7.
  constexpr double kAtPointRelTol = 1e-6;
  for (size_t i = 0; i < 3; ++i) {
    CAPTURE(on_data[i].name);
    CHECK(on_model[i].value >= on_data[i].value * (1 - 1e-12));
    // The worst point is one of the response's own frequencies, not a grid bin ...
    const double f = on_data[i].worst_freq_hz;
    CHECK(std::find(data.freq_hz.begin(), data.freq_hz.end(), f) != data.freq_hz.end());
    // ... and the value is the model's condition there.
    const CheckResult at = ConditionInBand(d, g, on_data[i].name, f * (1 - 1e-9), f * (1 + 1e-9));
    CHECK(std::abs(at.value / on_data[i].value - 1.0) <= kAtPointRelTol);
  }
}

}  // namespace
}  // namespace rcbench
