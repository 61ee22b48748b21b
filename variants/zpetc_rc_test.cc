#include "variants/zpetc_rc.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/filters.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/alloc_counter.h"
#include "variants/inverse_presets.h"
#include "variants/presets.h"

namespace rcbench {
namespace {

// A controller that skipped a sample has its windows one slot further on; the SIMD Dot()
// sums in an alignment-dependent order (core/dot.h), so equal only to round-off.
constexpr double kSkipRel = 1e-10;  // relative: a few hundred ulps of 250-500-tap sums
constexpr double kSkipAbs = 1e-14;  // absolute, for commands near zero

TransferFunction TrueStage() {
  return ToTransferFunction(ModalDiscrete(GetPlantPreset("paper-fir-inversion").spec));
}

// Impulse response of a TF by long division (independent of the run-time filters).
std::vector<double> Impulse(const TransferFunction& g, int n) {
  std::vector<double> h(static_cast<size_t>(n), 0.0);
  const Poly& b = g.num;
  const Poly& a = g.den;
  for (int k = 0; k < n; ++k) {
    const int j = k - g.delay;
    double acc = (j >= 0 && j < static_cast<int>(b.size())) ? b[static_cast<size_t>(j)] : 0.0;
    for (size_t i = 1; i < a.size() && static_cast<int>(i) <= k; ++i)
      acc -= a[i] * h[static_cast<size_t>(k) - i];
    h[static_cast<size_t>(k)] = acc / a[0];
  }
  return h;
}

// u = clamp(H1 (H2 u + H3 e)) by plain convolution sums (the reference realisation).
std::vector<double> ReferenceFig2(const ControllerDesign& d, const std::vector<double>& e,
                                  double u_min, double u_max) {
  const int n = static_cast<int>(e.size());
  const std::vector<double> h1 = Impulse(d.Block("H1"), n);
  const std::vector<double> h3 = Impulse(d.Block("H3"), n);
  const int lag = d.Block("H2").delay;
  std::vector<double> w(e.size(), 0.0), v(e.size(), 0.0), u(e.size(), 0.0);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i <= k; ++i) w[k] += h3[i] * e[k - i];
    v[k] = (k >= lag ? u[k - lag] : 0.0) + w[k];
    double acc = 0.0;
    for (int i = 0; i <= k; ++i) acc += h1[i] * v[k - i];
    u[k] = std::clamp(acc, u_min, u_max);
  }
  return u;
}

TEST_CASE("ZPETC of the stage model: d, s and the zero-phase unit-DC product", "[zpetc-rc]") {
  const TransferFunction g = TrueStage();
  const ZpetcFactors f = FactorForZpetc(g, 1.0);
  // The simulated stage: ZOH (1 sample) + 1 sample computation delay; one sampling zero
  // outside the unit circle (near -3.3) from the relative degree of the continuous model.
  CHECK(f.d == 2);
  CHECK(f.s == 1);
  const ControllerDesign d = DesignZpetcRc({.period_samples = 250}, g);
  const TransferFunction& h3 = d.Block("H3");
  // z^{d+s} H3 G = C_ZPETC G = B_u(z) B_u(z^-1) / B_u(1)^2: real, positive, 1 at DC.
  constexpr double kPhaseTol = 1e-9;  // root splitting and re-multiplication round-off
  const double fs = 1.0 / g.sample_period_s;
  for (int i = 0; i <= 500; ++i) {
    const double f_hz = 0.5 * fs * i / 500.0;
    const Complex lead = std::polar(1.0, 2 * M_PI * f_hz * g.sample_period_s * (f.d + f.s));
    const Complex p = h3.AtHz(f_hz) * g.AtHz(f_hz) * lead;
    CAPTURE(f_hz, p);
    CHECK(std::abs(p.imag()) <= kPhaseTol * std::abs(p));
    CHECK(p.real() > 0.0);
  }
  const Complex p0 = h3.AtHz(0.0) * g.AtHz(0.0);
  constexpr double kDcTol = 1e-12;  // a few ulps of the 8th-order polynomial sums
  CHECK(std::abs(p0 - 1.0) < kDcTol);
  // H2 = z^-(d+s), H1 with 2(N-d-s)+1 taps, and H1 H2 = N samples of delay.
  CHECK(d.Block("H2").RelativeDelay() == 3);
  const TransferFunction& h1 = d.Block("H1");
  REQUIRE(h1.num.size() == static_cast<size_t>(2 * (250 - 3) + 1));
  for (size_t k = 0; k < h1.num.size(); ++k) CHECK(h1.num[k] == h1.num[h1.num.size() - 1 - k]);
  const double group_delay = 0.5 * (h1.num.size() - 1) + d.Block("H2").delay;
  CHECK(group_delay == 250.0);
}

TEST_CASE("ZPETC: a stricter radius moves lightly damped zeros into B_u", "[zpetc-rc]") {
  const TransferFunction g = TrueStage();
  // The 1.72 kHz anti-resonance pair sits at |z| = 0.9865.
  const ZpetcFactors f = FactorForZpetc(g, 0.98);
  CHECK(f.s == 3);
  const ControllerDesign d = DesignZpetcRc({.period_samples = 250, .unacceptable_radius = 0.98}, g);
  CHECK(d.Block("H2").delay == 5);
  constexpr double kPhaseTol = 1e-9;
  for (double f_hz : {10.0, 500.0, 1720.0, 4000.0}) {
    const Complex lead = std::polar(1.0, 2 * M_PI * f_hz * 1e-4 * 5);
    const Complex p = d.Block("H3").AtHz(f_hz) * g.AtHz(f_hz) * lead;
    CHECK(std::abs(p.imag()) <= kPhaseTol * std::abs(p));
  }
}

TEST_CASE("ZPETC of paper 000's printed model: d = 0 as printed, s = 4, flagged unstable",
          "[zpetc-rc]") {
  const TransferFunction printed = PrintedFirInversionModel();
  const ZpetcFactors f = FactorForZpetc(printed, 1.0);
  CHECK(f.d == 0);  // the printed numerator starts at z^0 (b0 = -0.02): feedthrough
  CHECK(f.s == 4);  // the paper says 3; the two-decimal rounding moved the zeros
  const ControllerDesign d = DesignZpetcRc({.period_samples = 250}, printed);
  bool flagged = false;
  for (const std::string& n : d.notes) flagged = flagged || n.find("unstable") != std::string::npos;
  CHECK(flagged);
  // Still a valid ZPETC of that model: zero phase, unit DC.
  constexpr double kPhaseTol = 1e-9;  // as above
  for (double f_hz : {0.0, 100.0, 1000.0, 3000.0}) {
    const Complex lead = std::polar(1.0, 2 * M_PI * f_hz * 1e-4 * 4);
    const Complex p = d.Block("H3").AtHz(f_hz) * printed.AtHz(f_hz) * lead;
    CHECK(std::abs(p.imag()) <= kPhaseTol * std::abs(p));
  }
  constexpr double kDcTol = 1e-12;  // a few ulps of the 7-coefficient polynomial sums
  CHECK(std::abs(d.Block("H3").AtHz(0.0) * printed.AtHz(0.0) - 1.0) < kDcTol);
}

TEST_CASE("ZPETC: infeasible specifications throw naming the value", "[zpetc-rc]") {
  const TransferFunction g = TrueStage();
  try {
    DesignZpetcRc({.period_samples = 3}, g);
    FAIL("N <= d + s accepted");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("N = 3") != std::string::npos);
    CHECK(what.find("d + s = 2 + 1 = 3") != std::string::npos);
  }
  CHECK_THROWS_AS(DesignZpetcRc({.period_samples = 250, .h1_cutoff_hz = 6000.0}, g),
                  std::invalid_argument);
  CHECK_THROWS_AS(DesignZpetcRc({.period_samples = 250, .unacceptable_radius = 1.2}, g),
                  std::invalid_argument);
  CHECK_THROWS_AS(DesignZpetcRc({.period_samples = 250, .u_min_v = 1.0, .u_max_v = -1.0}, g),
                  std::invalid_argument);
  // A bad model period is named as such (it read "h1_cutoff_hz = 1000, allowed (0, -5000)").
  TransferFunction neg = g;
  neg.sample_period_s = -1e-4;
  CHECK_THROWS_WITH(DesignZpetcRc({.period_samples = 250}, neg),
                    Catch::Contains("sample_period_s = -0.0001"));
  // No dead time and no unacceptable zero: H2 = z^0 is an algebraic loop.
  CHECK_THROWS_AS(
      DesignZpetcRc({.period_samples = 10}, TransferFunction{{1.0, 0.5}, {1.0, -0.5}, 0, 1e-4}),
      std::invalid_argument);
}

TEST_CASE("ZPETC: H1's Kaiser beta shapes H1, is recorded, and is checked", "[zpetc-rc]") {
  const TransferFunction g = TrueStage();
  const ControllerDesign a = DesignZpetcRc({.h1_window = Window::kKaiser}, g);
  const ControllerDesign b =
      DesignZpetcRc({.h1_window = Window::kKaiser, .h1_kaiser_beta = 3.0}, g);
  CHECK(b.Block("H1").num != a.Block("H1").num);
  CHECK(b.Block("H3").num == a.Block("H3").num);
  CHECK(b.spec.As<ZpetcRcRecord>("test").h1_kaiser_beta == 3.0);
  CHECK(b.spec.As<ZpetcRcRecord>("test").h1_window == Window::kKaiser);
  for (double beta : {-1.0, 101.0, std::numeric_limits<double>::quiet_NaN()}) {
    CAPTURE(beta);
    CHECK_THROWS_WITH(DesignZpetcRc({.h1_kaiser_beta = beta}, g),
                      Catch::Contains("h1_kaiser_beta") && Catch::Contains("[0, 100]"));
  }
}

// Every block of a design must be finite; Validate() is what the fuzz target checks.
bool AllBlocksValid(const ControllerDesign& d) {
  for (const NamedBlock& b : d.blocks) {
    try {
      b.tf.Validate();
    } catch (const std::invalid_argument&) {
      return false;
    }
  }
  return true;
}

std::string RejectionOf(const ZpetcRcSpec& spec, const TransferFunction& model) {
  try {
    const ControllerDesign d = DesignZpetcRc(spec, model);
    return AllBlocksValid(d) ? "accepted" : "accepted with a non-finite block";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

TEST_CASE("ZPETC: a finite model whose den[0]-normalisation overflows is rejected (fuzz)",
          "[zpetc-rc]") {
  // fuzz/corpus/design_spec/regress-zpetc-den0-overflow: den / den[0] = {1, 1e300 / 5e-324}
  // = {1, inf}, which made H3 = A B_u_reversed / ... non-finite in a returned design.
  const double tiny = std::numeric_limits<double>::denorm_min();
  const TransferFunction overflowing{{tiny}, {tiny, 1e300}, 2, 1e-4};
  REQUIRE_NOTHROW(overflowing.Validate());  // the model itself is finite
  const std::string what = RejectionOf({.period_samples = 92}, overflowing);
  CAPTURE(what);
  CHECK(what.find("den[0]") != std::string::npos);
  CHECK(what.find("overflow") != std::string::npos);
  CHECK_THROWS_AS(FactorForZpetc(overflowing, 1.0), std::invalid_argument);
  // The same structure with a representable ratio designs, with finite blocks.
  const TransferFunction scaled{{1.0}, {1.0, 0.5}, 2, 1e-4};
  CHECK(RejectionOf({.period_samples = 92}, scaled) == "accepted");
}

TEST_CASE("ZPETC: an inverse whose ratio to den[0] overflows is rejected at design (fuzz)",
          "[zpetc-rc]") {
  // fuzz/corpus/design_spec/regress-zpetc-h3-den0-overflow: G = 5e-324 / -0.366 has a
  // finite inverse A / B_a = 1 / 5e-324 in num and den, but the controller runs H3 over
  // den[0], 1 / -1.35e-323 = -inf: the design was returned and MakeController refused it.
  const double tiny = std::numeric_limits<double>::denorm_min();
  const TransferFunction subnormal_gain{{tiny}, {-0.36607776658959601}, 5, 1e-4};
  const ZpetcRcSpec spec{.period_samples = 1539, .unacceptable_radius = 0.43527505305017833};
  const std::string what = RejectionOf(spec, subnormal_gain);
  CAPTURE(what);
  CHECK(what.find("H3") != std::string::npos);
  CHECK(what.find("overflow") != std::string::npos);
  // A gain of 1e-300 inverts to finite coefficients 3.7e299 x den[0], above the ratio that
  // design.json accepts (kMaxCoefficientRatio): refused at design, naming the block.
  const TransferFunction tiny_gain{{1e-300}, {-0.36607776658959601}, 5, 1e-4};
  CHECK_THROWS_WITH(DesignZpetcRc(spec, tiny_gain),
                    Catch::Contains("block H3") && Catch::Contains("kMaxCoefficientRatio"));
  // A small but invertible gain designs, and its controller builds.
  const TransferFunction small_gain{{1e-10}, {-0.36607776658959601}, 5, 1e-4};
  const ControllerDesign d = DesignZpetcRc(spec, small_gain);
  CHECK_NOTHROW(MakeController(d));
}

TEST_CASE("ZPETC: a model numerator above kMaxSosOrder is refused before its roots are sought",
          "[zpetc-rc]") {
  // Degree kMaxSosOrder + 1 after two leading zeros (which are dead time, not degree).
  Poly num(kMaxSosOrder + 4, 0.01);
  num[0] = num[1] = 0.0;
  const TransferFunction model{num, {1.0, -0.5}, 0, 1e-4};
  const std::string what = RejectionOf({.period_samples = 250}, model);
  CAPTURE(what);
  CHECK(what.find("degree 65") != std::string::npos);
  CHECK(what.find("kMaxSosOrder") != std::string::npos);
  // Degree kMaxSosOrder is factored (what follows may still reject the design).
  num.pop_back();
  CHECK_NOTHROW(FactorForZpetc({num, {1.0, -0.5}, 0, 1e-4}, 1.0));
}

TEST_CASE("ZPETC: a model denominator above kMaxSosOrder is refused before its radius is sought",
          "[zpetc-rc]") {
  // Its radius is an O(n^3) eigenvalue solve (a 3000-coefficient model took minutes).
  Poly den(kMaxSosOrder + 2, 0.0);
  den[0] = 1.0;
  den.back() = 0.5;
  const std::string what = RejectionOf({.period_samples = 250}, {{0.1}, den, 1, 1e-4});
  CAPTURE(what);
  CHECK(what.find("denominator of degree 65") != std::string::npos);
  den.pop_back();
  den.back() = 0.5;
  CHECK_NOTHROW(FactorForZpetc({{0.1}, den, 1, 1e-4}, 1.0));
}

TEST_CASE("ZPETC: N and the model delay near INT_MAX are rejected, not overflowed (fuzz)",
          "[zpetc-rc]") {
  const TransferFunction g{{1.0}, {1.0, 0.5}, 2, 1e-4};
  // regress-zpetc-period-int-max: 2 (N - d - s) + 1 overflowed int.
  const std::string big_n = RejectionOf({.period_samples = std::numeric_limits<int>::max()}, g);
  CAPTURE(big_n);
  CHECK(big_n.find("period_samples = 2147483647") != std::string::npos);
  CHECK(big_n.find(std::to_string(kMaxPeriodSamples)) != std::string::npos);
  // regress-zpetc-delay-int-max: d = delay + leading zeros overflowed int.
  TransferFunction late = g;
  late.delay = std::numeric_limits<int>::max();
  const std::string big_d = RejectionOf({.period_samples = 250}, late);
  CAPTURE(big_d);
  CHECK(big_d.find("dead time d = 2147483647") != std::string::npos);
  CHECK(big_d.find(std::to_string(kMaxPeriodSamples)) != std::string::npos);
  // The bound itself is allowed.
  CHECK(RejectionOf({.period_samples = kMaxPeriodSamples}, g) == "accepted");
}

TEST_CASE("ZPETC: a subnormal numerator whose B_a rounds onto the unit circle is rejected (fuzz)",
          "[zpetc-rc]") {
  // regress-zpetc-subnormal-numerator: every acceptable zero is inside the radius, but
  // B_a = b0 x monic is rounded to multiples of 5e-324, and its recomputed roots (the poles
  // of H3) reach |z| = 1: the design was returned and MakeController then rejected it.
  const double t = std::numeric_limits<double>::denorm_min();
  const TransferFunction g{{2 * t, -4 * t, 2 * t, 0.0, -t, 0.0, 0.0, 2 * t}, {1.0}, 2, 1e-4};
  const ZpetcRcSpec spec{.period_samples = 1592, .unacceptable_radius = 0.99876685049012226};
  CHECK_THROWS_WITH(DesignZpetcRc(spec, g),
                    Catch::Contains("H3's poles") && Catch::Contains("allowed < 1"));
  // The same zeros at a normal scale: designed, and the controller builds.
  const TransferFunction normal{{2.0, -4.0, 2.0, 0.0, -1.0, 0.0, 0.0, 2.0}, {1.0}, 2, 1e-4};
  const ControllerDesign d = DesignZpetcRc(spec, normal);
  CHECK(SpectralRadius(d.Block("H3").den) < 1.0);
  CHECK_NOTHROW(MakeController(d));
}

TEST_CASE("fig2-rc run-time equals the block equation, with and without limits", "[zpetc-rc]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> e(400);
  for (double& x : e) x = noise(rng);
  double unlimited_peak = 0.0;
  for (double limit : {std::numeric_limits<double>::infinity(), -1.0}) {
    if (limit < 0) limit = 0.5 * unlimited_peak;  // clips about half of the time
    ZpetcRcSpec spec{.period_samples = 40, .h1_cutoff_hz = 1000.0};
    if (std::isfinite(limit)) spec.u_min_v = -limit, spec.u_max_v = limit;
    const ControllerDesign d = DesignZpetcRc(spec, TrueStage());
    const std::vector<double> ref = ReferenceFig2(d, e, -limit, limit);
    ZpetcRc c(d);
    double worst = 0.0, scale = 0.0;
    int clipped = 0;
    for (size_t k = 0; k < e.size(); ++k) {
      const double u = c.Step(e[k], 0.0);
      worst = std::max(worst, std::abs(u - ref[k]));
      scale = std::max(scale, std::abs(ref[k]));
      if (std::abs(u) == limit) ++clipped;
    }
    CAPTURE(limit, clipped);
    constexpr double kRealisationTol = 1e-10;  // SOS vs long division of 1/B_a, 400 samples
    CHECK(worst <= kRealisationTol * scale);
    if (std::isfinite(limit)) CHECK(clipped > 0);  // the limit was exercised
    unlimited_peak = scale;
  }
}

TEST_CASE("fig2-rc: non-finite input holds the command and never enters memory", "[zpetc-rc]") {
  // A rejected sample holds the command and counts a fault; its error is replaced by 0 and
  // the windows still advance (memory stays in phase with the period, see
  // verify/faults_test.cc for the closed-loop consequence). No NaN reaches any state.
  const ControllerDesign d = DesignZpetcRc({.period_samples = 250}, TrueStage());
  ZpetcRc c(d), clean(d);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  double last = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double r = std::sin(2 * M_PI * k / 250.0), y = noise(rng);
    if (k == 300 || k == 301) {
      const double bad = k == 300 ? std::numeric_limits<double>::quiet_NaN()
                                  : std::numeric_limits<double>::infinity();
      CHECK(c.Step(r, bad) == last);
      CHECK(c.Step(bad, y) == last);
      clean.Step(r, y);
      clean.Step(r, y);
      continue;
    }
    last = c.Step(r, y);
    const double ref = clean.Step(r, y);
    REQUIRE(std::isfinite(last));
    if (k < 300) CHECK(last == Approx(ref).epsilon(kSkipRel).margin(kSkipAbs));
  }
  CHECK(c.fault_count() == 4);
  CHECK(clean.fault_count() == 0);
}

TEST_CASE("fig2-rc: Step is allocation-free and Reset restores the output", "[zpetc-rc]") {
  const ControllerDesign d = DesignZpetcRc({.period_samples = 250}, TrueStage());
  ZpetcRc c(d);
  std::vector<double> first(700), again(700);
  {
    testing::AllocCounter count;
    for (int k = 0; k < 700; ++k) first[k] = c.Step(std::cos(0.03 * k), 0.1 * std::sin(0.2 * k));
    CHECK(count.count() == 0);
  }
  c.Reset();
  for (int k = 0; k < 700; ++k) again[k] = c.Step(std::cos(0.03 * k), 0.1 * std::sin(0.2 * k));
  CHECK(first == again);
  CHECK(c.state_bytes() > 0);
  ControllerDesign other = d;
  other.variant = "fir-inverse-rc";
  CHECK_THROWS_AS(ZpetcRc(other), std::invalid_argument);
}

TEST_CASE("paper-fir-inversion preset, zpetc-rc: fitted d and s, small gain",
          "[zpetc-rc][preset]") {
  const ControllerDesign d = DesignFromPreset("zpetc-rc", "paper-fir-inversion");
  CHECK(d.variant == "zpetc-rc");
  CHECK(d.period_samples == 250);
  const int d_fit = d.spec.As<ZpetcRcRecord>("test").d, s_fit = d.spec.As<ZpetcRcRecord>("test").s;
  CHECK(d_fit >= 1);  // a sampled plant without feedthrough
  CHECK(d.Block("H2").delay == d_fit + s_fit);
  CHECK(d.Block("H1").num.size() == static_cast<size_t>(2 * (250 - d_fit - s_fit) + 1));
  ModalPlant plant(GetPlantPreset("paper-fir-inversion").spec);
  const SmallGainValues v = Fig2SmallGain(
      d, [&](double f) { return plant.ResponseAtHz(f); }, 1000.0);
  CAPTURE(d_fit, s_fit, v.h1_inf, v.inverse_error_inf, v.inverse_error_inf_below_cutoff, v.loop_inf,
          v.loop_worst_hz);
  CHECK(v.loop_inf < 1.0);  // condition (2) against the true stage: the RC loop is stable
  // Paper Fig. 6: C_ZPETC G is about 1 up to 1 kHz.
  constexpr double kBelowCutoffBound = 0.3;  // a fit within 5 % to 2 kHz, resonance included
  CHECK(v.inverse_error_inf_below_cutoff < kBelowCutoffBound);
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(dir) + "/variantsB_measurements.txt", std::ios::app)
        << "zpetc-rc paper-fir-inversion: d = " << d_fit << ", s = " << s_fit
        << ", ||H1|| = " << v.h1_inf << ", (4) below 1 kHz = " << v.inverse_error_inf_below_cutoff
        << ", (4) all = " << v.inverse_error_inf << " at " << v.inverse_error_worst_hz
        << " Hz, (2) = " << v.loop_inf << " at " << v.loop_worst_hz << " Hz\n";
}

}  // namespace
}  // namespace rcbench
