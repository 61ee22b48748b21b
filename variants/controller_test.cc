// The common checks, run on every variant's paper preset.
#include "variants/controller.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "plant/frequency_response_data.h"
#include "testing/alloc_counter.h"
#include "testing/controller_probe.h"
#include "variants/block_runtime.h"
#include "variants/design_file.h"
#include "variants/fir_inverse_rc.h"
#include "variants/high_order_rc.h"
#include "variants/inverse_presets.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/odd_harmonic_rc.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"
#include "variants/zpetc_rc.h"

namespace rcbench {
namespace {

ControllerDesign PresetOf(const std::string& variant) {
  return DesignFromPreset(variant, ControllerPresetNames(variant).front());
}

// The FIR memories run in double or float (FirPrecision); the sweeps cover both.
const std::vector<FirPrecision> kPrecisions = {FirPrecision::kDouble, FirPrecision::kFloat};
const char* Name(FirPrecision p) { return p == FirPrecision::kFloat ? "float" : "double"; }

std::vector<double> Noise(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> dist(0.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = dist(rng);
  return v;
}

TEST_CASE("every variant: allocation-free Step over 1e5 samples", "[controller]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  const FirPrecision precision = GENERATE(from_range(kPrecisions));
  CAPTURE(variant, Name(precision));
  const ControllerDesign d = PresetOf(variant);
  auto c = MakeController(d, precision);
  const std::vector<double> e = Noise(100000, 1);
  double sink = 0.0;
  testing::AllocCounter count;
  for (std::size_t n = 0; n < e.size(); ++n) {
    const double y = (n % 997 == 0) ? std::numeric_limits<double>::quiet_NaN() : e[n];
    sink += c->Step(0.0, y);
  }
  CHECK(count.count() == 0);
  CHECK(std::isfinite(sink));
  CHECK(c->fault_count() == 101);  // n = 0, 997, ..., 99703
}

TEST_CASE("every variant: finite readings beyond the signal limit are faults like NaN",
          "[controller]") {
  // r = 1e308, y = -1e308 are finite, but e = r - y is not: before the limit, inf x 0 lead
  // taps put a NaN into the FIR memories for good. Each such sample must be handled exactly
  // like a NaN one: the same outputs, the same fault count, no non-finite state afterwards.
  const std::string variant = GENERATE(from_range(VariantNames()));
  const FirPrecision precision = GENERATE(from_range(kPrecisions));
  CAPTURE(variant, Name(precision));
  const ControllerDesign d = PresetOf(variant);
  auto extreme = MakeController(d, precision);
  auto nan = MakeController(d, precision);
  const std::vector<double> e = Noise(20000, 4);
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double max = std::numeric_limits<double>::max();
  bool same = true, finite = true;
  for (std::size_t n = 0; n < e.size(); ++n) {
    double r = 0.3 * e[n], y = e[n];
    double rx = r, ry = y, nr = r, ny = y;
    if (n % 1009 == 5) rx = max, ry = -max, ny = kNan;  // e would be +inf
    if (n % 1013 == 7) ry = 1.5 * kSignalLimitUm, ny = kNan;
    if (n % 1019 == 9) rx = -max, nr = kNan;
    const double ux = extreme->Step(rx, ry), un = nan->Step(nr, ny);
    same = same && ux == un;
    finite = finite && std::isfinite(ux);
  }
  CHECK(same);
  CHECK(finite);
  CHECK(extreme->fault_count() == nan->fault_count());
  CHECK(extreme->fault_count() == 60);  // 20 + 20 + 20 samples
  // Readings at the limit are still accepted.
  const long before = extreme->fault_count();
  CHECK(std::isfinite(extreme->Step(kSignalLimitUm, -kSignalLimitUm)));
  CHECK(extreme->fault_count() == before);
}

TEST_CASE("every variant: a block whose coefficients over den[0] overflow is rejected",
          "[controller]") {
  // A design file can carry finite coefficients whose ratios to den[0] are not (den[0] =
  // 5e-324): no run-time may build on inf or NaN taps, gains or sections.
  const std::string variant = GENERATE(from_range(VariantNames()));
  const ControllerDesign d = PresetOf(variant);
  for (const NamedBlock& b : d.blocks) {
    ControllerDesign bad = d;
    TransferFunction tf = b.tf;
    for (double& c : tf.den) c *= std::numeric_limits<double>::denorm_min();
    bad.blocks = d.blocks.With(b.name, tf);
    CAPTURE(variant, b.name);
    CHECK_THROWS_AS(MakeController(bad), std::invalid_argument);
  }
}

TEST_CASE("every variant: Reset restores the initial output sequence", "[controller]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  const FirPrecision precision = GENERATE(from_range(kPrecisions));
  CAPTURE(variant, Name(precision));
  const ControllerDesign d = PresetOf(variant);
  auto c = MakeController(d, precision);
  const std::size_t n = 3 * static_cast<std::size_t>(std::max(d.period_samples, 300));
  const std::vector<double> r = Noise(n, 2), y = Noise(n, 3);
  std::vector<double> first(n), second(n);
  for (std::size_t k = 0; k < n; ++k) first[k] = c->Step(r[k], y[k]);
  c->Reset();
  CHECK(c->fault_count() == 0);
  for (std::size_t k = 0; k < n; ++k) second[k] = c->Step(r[k], y[k]);
  CHECK(first == second);
  // The sequence is not trivially zero.
  double energy = 0;
  for (double u : first) energy += u * u;
  CHECK(energy > 0.0);
}

// The run-time's response to z0^n, z0 = rho e^jw, against ControllerLaw(d) at z0.
void CheckRealisesLaw(const ControllerDesign& d) {
  const TransferFunction law = ControllerLaw(d);
  auto c = MakeController(d);
  // rho^-n = e^-25 ~ 1e-11 relative transient after 25000 samples; values stay < 1e11.
  constexpr double kRho = 1.001;
  constexpr int kSamples = 25000;
  // Round-off of the realisations relative to |C|, with the transient bound above.
  constexpr double kRelTol = 1e-6;
  for (double f_hz : {7.3, 33.7, 311.0, 1234.5}) {
    CAPTURE(f_hz);
    const std::complex<double> z0 =
        std::polar(kRho, 2.0 * std::numbers::pi * f_hz * d.sample_period_s);
    const std::complex<double> expected = law.AtZ(z0);
    const std::complex<double> got = testing::MeasuredResponse(*c, z0, kSamples);
    CAPTURE(expected, got);
    CHECK(std::abs(got - expected) < kRelTol * std::abs(expected));
  }
}

TEST_CASE("every variant and preset: the run-time realises ControllerLaw (at z0 = rho e^jw)",
          "[controller]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  // Every preset of the variant: its own stage's and the other stage's redesign.
  const std::string preset = GENERATE_COPY(from_range(ControllerPresetNames(variant)));
  CAPTURE(variant, preset);
  CheckRealisesLaw(testing::WithoutActuatorRange(DesignFromPreset(variant, preset)));
}

// Away from the presets: other periods, leads, tap counts, windows, gains and cut-offs, a
// PID with derivative and no notch, so that no block shape is exercised by the presets only.
TEST_CASE("every variant with non-preset options: the run-time realises ControllerLaw",
          "[controller]") {
  const InversePresetData id = IdentifyStage("paper-fir-inversion", {});
  std::vector<std::pair<std::string, ControllerDesign>> designs;
  {
    PidNotchSpec s;
    s.kp = 0.01, s.kd_s = 2e-6, s.notch = false;
    designs.emplace_back("pid-notch, PID no notch", DesignPidNotch(s));
    s.kp = 0.0, s.kd_s = 0.0, s.ki_per_s = 900.0, s.notch = true;
    s.notch_freq_hz = 733.0, s.notch_zeta = 0.02;
    designs.emplace_back("pid-notch, 733 Hz notch", DesignPidNotch(s));
  }
  {
    StandardRcSpec s;
    s.period_samples = 401, s.q_cutoff_hz = 350.0, s.m1_samples = 3, s.m2_samples = 6;
    s.d_ki_per_s = 50.0, s.notch = false;
    designs.emplace_back("standard-rc, N 401, no notch", DesignStandardRc(s));
    OddHarmonicRcSpec o{s};
    o.period_samples = 402;
    designs.emplace_back("odd-harmonic-rc, N 402, no notch", DesignOddHarmonicRc(o));
  }
  {
    NoncausalFirRcSpec s;
    s.period_samples = 300, s.fir_taps = 201, s.cutoff_hz = 800.0;
    s.window = Window::kKaiser, s.kaiser_beta = 5.0, s.rc_gain = 0.6, s.c_ki_per_s = 20.0;
    designs.emplace_back("noncausal-fir-rc, N 300, 201 Kaiser taps", DesignNoncausalFirRc(s));
  }
  {
    ZpetcRcSpec s;
    s.period_samples = 333, s.h1_cutoff_hz = 1500.0, s.h1_window = Window::kBlackman;
    designs.emplace_back("zpetc-rc, N 333, Blackman H1", DesignZpetcRc(s, id.fitted_model));
  }
  {
    FirInverseRcSpec s;  // N = 250: the ETFE's grid
    s.h1_cutoff_hz = 700.0, s.h1_window = Window::kHann, s.inverse_window = Window::kBlackman;
    designs.emplace_back("fir-inverse-rc, 700 Hz, Blackman inverse",
                         DesignFirInverseRc(s, id.etfe));
  }
  designs.emplace_back("high-order-rc, w = [3, -3, 1] on paper-fir-inversion",
                       testing::WithoutActuatorRange(DesignHighOrderRcOnStage(
                           "paper-fir-inversion", HighOrderWeights::kThirdOrder)));
  std::vector<std::string> covered;
  for (const auto& [what, d] : designs) {
    CAPTURE(what);
    CheckRealisesLaw(d);
    covered.push_back(d.variant);
  }
  for (const std::string& v : VariantNames())
    CHECK(std::find(covered.begin(), covered.end(), v) != covered.end());
}

// Float FIR memories against double on the same open-loop inputs (noise r, y over three
// periods): the float error is relative to sum |h_k x_k|, not to |C|, so it is checked on
// the command's RMS. Bound: float's unit round-off 6e-8 times a growth of the RC memory's
// error over the periods (each period adds the previous one's, gain ~1 at the
// harmonics), with margin; the measured values are printed.
TEST_CASE("FIR variants: the float path tracks the double path", "[controller]") {
  constexpr double kMaxRelRmsDiff = 1e-4;
  for (const std::string variant : {"noncausal-fir-rc", "zpetc-rc", "fir-inverse-rc"}) {
    for (const std::string& preset : ControllerPresetNames(variant)) {
      CAPTURE(variant, preset);
      const ControllerDesign d = DesignFromPreset(variant, preset);
      auto cd = MakeController(d), cf = MakeController(d, FirPrecision::kFloat);
      const std::size_t n = 3 * static_cast<std::size_t>(d.period_samples);
      const std::vector<double> r = Noise(n, 4), y = Noise(n, 5);
      double diff2 = 0, ref2 = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const double ud = cd->Step(r[k], y[k]), uf = cf->Step(r[k], y[k]);
        diff2 += (uf - ud) * (uf - ud);
        ref2 += ud * ud;
      }
      const double rel = std::sqrt(diff2 / ref2);
      std::printf("float vs double %-17s %-20s rel RMS diff %.3g\n", variant.c_str(),
                  preset.c_str(), rel);
      CHECK(rel > 0.0);  // the float path is really float
      CHECK(rel < kMaxRelRmsDiff);
    }
  }
}

TEST_CASE("every variant: non-finite inputs are rejected, the command held, faults counted",
          "[controller]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  const FirPrecision precision = GENERATE(from_range(kPrecisions));
  CAPTURE(variant, Name(precision));
  const ControllerDesign d = PresetOf(variant);
  auto c = MakeController(d, precision);
  const double ts = d.sample_period_s;
  auto ref = [&](int n) { return std::sin(2.0 * std::numbers::pi * 20.0 * n * ts); };
  double u = 0;
  int n = 0;
  for (; n < 2000; ++n) u = c->Step(ref(n), 0.5 * ref(n - 3));
  const double held = u;
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (int k = 0; k < 30; ++k, ++n) {
    const double v = bad[k % 3];
    const double out = (k % 2 == 0) ? c->Step(ref(n), v) : c->Step(v, 0.5 * ref(n - 3));
    REQUIRE(out == held);
  }
  CHECK(c->fault_count() == 30);
  // Recovery: finite commands again, and no non-finite value entered any memory.
  bool finite = true, changed = false;
  for (int k = 0; k < 3 * std::max(d.period_samples, 300); ++k, ++n) {
    const double out = c->Step(ref(n), 0.5 * ref(n - 3));
    finite = finite && std::isfinite(out);
    changed = changed || out != held;
  }
  CHECK(finite);
  CHECK(changed);
  CHECK(c->fault_count() == 30);
}

TEST_CASE("MakeController and ControllerLaw reject unknown variants and structures",
          "[controller]") {
  ControllerDesign d = PresetOf("pid-notch");
  d.variant = "lqg";
  CHECK_THROWS_WITH(MakeController(d), Catch::Contains("unknown variant 'lqg'"));
  d = PresetOf("standard-rc");
  d.structure = "feedback";
  CHECK_THROWS_AS(MakeController(d), std::invalid_argument);
  d.structure = "series-magic";
  CHECK_THROWS_WITH(ControllerLaw(d), Catch::Contains("unknown structure"));
  // The registry: unique names, each found under its own name.
  const std::vector<std::string> names = VariantNames();
  REQUIRE_FALSE(names.empty());
  for (std::size_t i = 0; i < names.size(); ++i) {
    CHECK(FindVariant(names[i]).name == names[i]);
    for (std::size_t j = 0; j < i; ++j) CHECK(names[i] != names[j]);
  }
  CHECK_THROWS_WITH(FindVariant("lqg"), Catch::Contains(VariantNameList()));
}

TEST_CASE("every design and design.json share the period limit kMaxPeriodSamples", "[controller]") {
  constexpr int kOver = kMaxPeriodSamples + 1;
  const auto names_period = Catch::Contains("period_samples");
  StandardRcSpec standard = StandardRcPresetSpec(OwnPreset("standard-rc"));
  standard.period_samples = kOver;
  CHECK_THROWS_WITH(DesignStandardRc(standard), names_period);
  NoncausalFirRcSpec noncausal = NoncausalFirRcPresetSpec(OwnPreset("noncausal-fir-rc"));
  noncausal.period_samples = kOver;
  CHECK_THROWS_WITH(DesignNoncausalFirRc(noncausal), names_period);
  const TransferFunction model{{0.0, 1.0}, {1.0, -0.5}, 0, 1e-4};
  CHECK_THROWS_WITH(DesignZpetcRc({.period_samples = kOver}, model), names_period);
  FrequencyResponseData etfe;
  etfe.sample_period_s = 1e-4;
  CHECK_THROWS_WITH(DesignFirInverseRc({.period_samples = kOver}, etfe), names_period);
  // design.json, for every variant (pid-notch included: N is read for all of them). At the
  // limit the blocks must agree with N (design_file.h): the memory block's delay moves with
  // it, and the spec, which restates the old N, is left out.
  const std::string variant = GENERATE(from_range(VariantNames()));
  CAPTURE(variant);
  nlohmann::ordered_json j = DesignToJson(PresetOf(variant));
  const int n = j["period_samples"].get<int>();
  j["period_samples"] = kOver;
  CHECK_THROWS_WITH(DesignFromJson(j, "design.json"), names_period);
  j["period_samples"] = kMaxPeriodSamples;
  j.erase("spec");
  for (const char* memory : {"H", "H2"})
    if (j["blocks"].contains(memory))
      j["blocks"][memory]["delay"] =
          j["blocks"][memory]["delay"].get<int>() + (kMaxPeriodSamples - n);
  if (variant == "pid-notch") {
    CHECK_THROWS_WITH(DesignFromJson(j, "design.json"), names_period);  // no period memory
  } else {
    CHECK_NOTHROW(DesignFromJson(j, "design.json"));
  }
}

TEST_CASE("every variant: an FIR tap beyond float's range is refused in float, built in double",
          "[controller]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  CAPTURE(variant);
  ControllerDesign d = PresetOf(variant);
  bool scaled = false;  // the first FIR block of at least 8 taps (a float memory)
  for (const NamedBlock& b : PresetOf(variant).blocks)
    if (!scaled && b.tf.den.size() == 1 && b.tf.num.size() >= 8) {
      CAPTURE(b.name);
      TransferFunction tf = b.tf;
      tf.num[tf.num.size() / 2] = 1e39;  // finite in double, inf in float
      d.blocks = d.blocks.With(b.name, tf);
      scaled = true;
    }
  if (!scaled) return;  // standard-rc, pid-notch: no long FIR block, no float memory
  CHECK_NOTHROW(MakeController(d, FirPrecision::kDouble));
  CHECK_THROWS_WITH(MakeController(d, FirPrecision::kFloat), Catch::Contains("float's range"));
}

TEST_CASE("ControllerLaw refuses a programmatic design with an empty block", "[controller]") {
  // MakeController validates every block; ControllerLaw, called directly, does not. With
  // H = {}/{}, 1 - H still has a (zero) numerator, since Parallel pads it, so Divide's
  // zero-block check refuses it before any coefficient is read out of range.
  ControllerDesign d = PresetOf("noncausal-fir-rc");
  TransferFunction h = d.Block("H");
  h.num.clear(), h.den.clear();
  d.blocks = d.blocks.With("H", h);
  CHECK_THROWS_WITH(ControllerLaw(d), Catch::Contains("ControllerLaw: division by"));
  // At delay 0, 1 - H = 1 - 0: the divisor is empty after trimming.
  h.delay = 0;
  d.blocks = d.blocks.With("H", h);
  CHECK_THROWS_WITH(ControllerLaw(d), Catch::Contains("ControllerLaw: division by"));
}

}  // namespace
}  // namespace rcbench
