#include "variants/fir_inverse_rc.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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

// |1 - G H3 z^{D}| at frequency f: the error of the inverse (condition (4) with |H2| = 1).
double InverseError(const ControllerDesign& d, const TransferFunction& g, double f_hz) {
  const double w = 2 * M_PI * f_hz * d.sample_period_s;
  const Complex lead = std::polar(1.0, w * d.Block("H2").delay);
  return std::abs(1.0 - g.AtHz(f_hz) * d.Block("H3").AtHz(f_hz) * lead);
}

// Largest inverse error half-way between the bins, below f_max_hz.
double MaxBetweenBins(const ControllerDesign& d, const TransferFunction& g, double f_max_hz) {
  const double df = 1.0 / (d.period_samples * d.sample_period_s);
  double worst = 0.0;
  for (double f = 0.5 * df; f < f_max_hz; f += df) worst = std::max(worst, InverseError(d, g, f));
  return worst;
}

TEST_CASE("FIR inverse, rectangular window: G H3 = z^-N/2 exactly at the N bins (Fig. 8)",
          "[fir-inverse-rc]") {
  const TransferFunction g = TrueStage();
  for (int n : {250, 251, 64}) {
    CAPTURE(n);
    const FrequencyResponseData frd = SampleOnGrid(g, n);
    const ControllerDesign d =
        DesignFirInverseRc({.period_samples = n, .inverse_window = Window::kRectangular}, frd);
    REQUIRE(d.Block("H3").num.size() == static_cast<size_t>(n));
    CHECK(d.Block("H2").delay == n / 2);
    // An M-point inverse FFT and an M-term evaluation: round-off grows like M eps times
    // the dynamic range of 1/G (|1/G| up to ~1e2 near Nyquist).
    constexpr double kBinTol = 1e-10;
    double worst = 0.0;
    for (size_t i = 0; i < frd.size(); ++i)
      worst = std::max(worst, InverseError(d, g, frd.freq_hz[i]));
    CHECK(worst < kBinTol);
    // Linear-phase H1 (symmetric) with group delay N - floor(N/2): H1 H2 holds N samples.
    const Poly& h1 = d.Block("H1").num;
    for (size_t k = 0; k < h1.size(); ++k) CHECK(h1[k] == h1[h1.size() - 1 - k]);
    CHECK(0.5 * (h1.size() - 1) + d.Block("H2").delay == double(n));
    if (n % 2 == 0) CHECK(h1.size() == static_cast<size_t>(n + 1));
  }
}

TEST_CASE("FIR inverse: the Hann window is smoother between the bins than the rectangle",
          "[fir-inverse-rc]") {
  const TransferFunction g = TrueStage();
  const FrequencyResponseData frd = SampleOnGrid(g, 250);
  const auto design = [&](Window w) {
    return DesignFirInverseRc({.period_samples = 250, .inverse_window = w}, frd);
  };
  const double rect = MaxBetweenBins(design(Window::kRectangular), g, 1000.0);
  const double hann = MaxBetweenBins(design(Window::kHann), g, 1000.0);
  const double hamming = MaxBetweenBins(design(Window::kHamming), g, 1000.0);
  const double blackman = MaxBetweenBins(design(Window::kBlackman), g, 1000.0);
  CAPTURE(rect, hann, hamming, blackman);
  CHECK(hann < rect);
  CHECK(hamming < rect);
  CHECK(blackman < rect);
  // The paper's claim for Fig. 8: G H3 is about 1 up to 1 kHz with the Hann window.
  constexpr double kHannBound = 0.2;  // "approximately unity": 20 % inverse error at most
  CHECK(hann < kHannBound);
}

TEST_CASE("FIR inverse: unmeasured bins are filled, bins above max are zero", "[fir-inverse-rc]") {
  const TransferFunction g = TrueStage();
  const int n = 250;
  FrequencyResponseData frd = SampleOnGrid(g, n), holes;
  holes.sample_period_s = frd.sample_period_s;
  holes.period_samples = n;
  const std::vector<int> missing{0, 30, 31, 80};  // DC (ETFE default), 1.2 kHz, 3.2 kHz
  for (size_t i = 0; i < frd.size(); ++i) {
    if (std::find(missing.begin(), missing.end(), frd.bin[i]) != missing.end()) continue;
    holes.bin.push_back(frd.bin[i]);
    holes.freq_hz.push_back(frd.freq_hz[i]);
    holes.value.push_back(frd.value[i]);
    holes.variance.push_back(0.0);
  }
  const InverseSpectrum inv = InverseOnGrid(holes, n, 0.0);
  CHECK(inv.filled == 4);
  CHECK(inv.zeroed == 0);
  // Away from resonances 1/G is smooth on the 40 Hz grid: interpolation within 1 %.
  constexpr double kFillTol = 0.01;
  for (int k : missing) {
    const Complex truth = 1.0 / g.AtHz(k / (n * g.sample_period_s));
    CAPTURE(k, inv.value[k], truth);
    CHECK(std::abs(inv.value[k] - truth) < kFillTol * std::abs(truth));
    CHECK_FALSE(inv.measured[k]);
  }
  CHECK(inv.value[0].imag() == 0.0);
  // The measured bins stay exact with the rectangular window.
  const ControllerDesign d =
      DesignFirInverseRc({.period_samples = n, .inverse_window = Window::kRectangular}, holes);
  constexpr double kBinTol = 1e-10;  // as in the exact-grid case
  for (double f : holes.freq_hz) CHECK(InverseError(d, g, f) < kBinTol);
  // Cut above 2 kHz: H3 is zero on the bins above, so |1 - G H3 z^D| = 1 there.
  const ControllerDesign cut = DesignFirInverseRc(
      {.period_samples = n, .inverse_window = Window::kRectangular, .inverse_max_hz = 2000.0}, frd);
  CHECK(cut.spec.As<FirInverseRcRecord>("test").zeroed_bins == 125 - 50);
  CHECK(InverseError(cut, g, 3000.0) == Approx(1.0).margin(kBinTol));
  CHECK(InverseError(cut, g, 1000.0) < kBinTol);
}

TEST_CASE("FIR inverse: bad ETFE and spec are rejected", "[fir-inverse-rc]") {
  const FrequencyResponseData frd = SampleOnGrid(TrueStage(), 250);
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 200}, frd), std::invalid_argument);
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 250, .h1_cutoff_hz = 0.0}, frd),
                  std::invalid_argument);
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 2}, SampleOnGrid(TrueStage(), 2)),
                  std::invalid_argument);
  FrequencyResponseData bad = frd;
  bad.value[7] = Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 250}, bad), std::invalid_argument);
  bad = frd;
  bad.bin[3] = 400;
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 250}, bad), std::invalid_argument);
  // A bad ETFE period is named as such (NaN read "h1_cutoff_hz = ..., allowed (0, 0)").
  bad = frd;
  bad.sample_period_s = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(DesignFirInverseRc({.period_samples = 250}, bad),
                    Catch::Contains("sample_period_s = nan"));
  FrequencyResponseData none = frd;
  none.bin.clear(), none.freq_hz.clear(), none.value.clear(), none.variance.clear();
  CHECK_THROWS_AS(DesignFirInverseRc({.period_samples = 250}, none), std::invalid_argument);
}

TEST_CASE("FIR inverse: the Kaiser windows' betas shape H1 and H3, are recorded, and are checked",
          "[fir-inverse-rc]") {
  const FrequencyResponseData frd = SampleOnGrid(TrueStage(), 250);
  const FirInverseRcSpec kaiser{.h1_window = Window::kKaiser, .inverse_window = Window::kKaiser};
  FirInverseRcSpec other = kaiser;
  other.h1_kaiser_beta = 3.0, other.inverse_kaiser_beta = 12.0;
  const ControllerDesign a = DesignFirInverseRc(kaiser, frd), b = DesignFirInverseRc(other, frd);
  // Each block is the window's: beta 3 is flatter, so H3's end taps weigh more.
  CHECK(b.Block("H1").num != a.Block("H1").num);
  CHECK(b.Block("H3").num != a.Block("H3").num);
  CHECK(b.Block("H3").num ==
        FirInverseTaps(InverseOnGrid(frd, 250, 0.0), 250, Window::kKaiser, 12.0));
  CHECK(b.spec.As<FirInverseRcRecord>("test").h1_kaiser_beta == 3.0);
  CHECK(b.spec.As<FirInverseRcRecord>("test").inverse_kaiser_beta == 12.0);
  CHECK(b.spec.As<FirInverseRcRecord>("test").inverse_window == Window::kKaiser);
  // Another window ignores its beta, but a beta out of range is refused whatever the window.
  const FirInverseRcSpec hann_b3{.h1_kaiser_beta = 3.0, .inverse_kaiser_beta = 3.0};
  CHECK(DesignFirInverseRc(hann_b3, frd).Block("H3").num ==
        DesignFirInverseRc({}, frd).Block("H3").num);
  for (double beta : {-1.0, 101.0, std::numeric_limits<double>::quiet_NaN()}) {
    CAPTURE(beta);
    CHECK_THROWS_WITH(DesignFirInverseRc({.h1_kaiser_beta = beta}, frd),
                      Catch::Contains("h1_kaiser_beta") && Catch::Contains("[0, 100]"));
    CHECK_THROWS_WITH(DesignFirInverseRc({.inverse_kaiser_beta = beta}, frd),
                      Catch::Contains("inverse_kaiser_beta") && Catch::Contains("[0, 100]"));
  }
}

bool AllTapsFinite(const ControllerDesign& d) {
  for (const NamedBlock& b : d.blocks)
    for (double c : b.tf.num)
      if (!std::isfinite(c)) return false;
  return true;
}

TEST_CASE("FIR inverse: an infinite inverse_max_hz is rejected, design.json keeps it (fuzz)",
          "[fir-inverse-rc]") {
  // regress-fir-inverse-max-hz-inf: +inf was accepted, stored in the spec and then
  // rejected by the design.json reader.
  const FrequencyResponseData frd = SampleOnGrid(TrueStage(), 250);
  try {
    DesignFirInverseRc(
        {.period_samples = 250, .inverse_max_hz = std::numeric_limits<double>::infinity()}, frd);
    FAIL("inverse_max_hz = inf accepted");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("inverse_max_hz = inf") != std::string::npos);
    CHECK(what.find("finite") != std::string::npos);
  }
  // N is bounded before the ETFE grid is looked at (2 (N - N/2) + 1 would overflow int).
  try {
    DesignFirInverseRc({.period_samples = std::numeric_limits<int>::max()}, frd);
    FAIL("period_samples = INT_MAX accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("allowed [4, " + std::to_string(kMaxPeriodSamples) + "]") !=
          std::string::npos);
  }
}

TEST_CASE("FIR inverse: ETFE values too small to invert never give non-finite taps (fuzz)",
          "[fir-inverse-rc]") {
  const FrequencyResponseData frd = SampleOnGrid(TrueStage(), 250);
  // regress-fir-inverse-tiny-gain: 1/G of a denormal |G| is inf. Such a bin is as good as
  // 0, so it is treated as unexcited and filled from its neighbours.
  FrequencyResponseData denormal = frd;
  const size_t k = 10;
  REQUIRE(denormal.bin[k] == 10);
  denormal.value[k] = Complex(1e-320, 0.0);
  const InverseSpectrum inv = InverseOnGrid(denormal, 250, 0.0);
  CHECK_FALSE(inv.measured[10]);
  CHECK(inv.filled == InverseOnGrid(frd, 250, 0.0).filled + 1);
  const ControllerDesign d = DesignFirInverseRc({.period_samples = 250}, denormal);
  CHECK(AllTapsFinite(d));
  // regress-fir-inverse-idft-overflow: each 1/G = 1e308 is finite, their IDFT sum is not.
  FrequencyResponseData huge = frd;
  for (size_t i = 10; i < 14; ++i) huge.value[i] = Complex(1e-308, 0.0);
  try {
    const ControllerDesign h = DesignFirInverseRc({.period_samples = 250}, huge);
    FAIL("accepted, taps finite: " << AllTapsFinite(h));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("H3") != std::string::npos);
    CHECK(what.find("overflows") != std::string::npos);
  }
}

TEST_CASE("FirInverseRc: NaN held, never enters memory, allocation-free", "[fir-inverse-rc]") {
  const ControllerDesign d =
      DesignFirInverseRc({.period_samples = 250}, SampleOnGrid(TrueStage(), 250));
  FirInverseRc c(d), clean(d);
  double last = 0.0;
  testing::AllocCounter count;
  for (int k = 0; k < 800; ++k) {
    const double r = std::sin(2 * M_PI * k / 250.0), y = 0.3 * std::cos(0.1 * k);
    if (k == 400) {  // held; e = 0 enters H3 and the windows advance (memory in phase)
      CHECK(c.Step(r, std::numeric_limits<double>::quiet_NaN()) == last);
      clean.Step(r, y);
      continue;
    }
    last = c.Step(r, y);
    const double ref = clean.Step(r, y);
    REQUIRE(std::isfinite(last));
    if (k < 400) CHECK(last == Approx(ref).epsilon(kSkipRel).margin(kSkipAbs));
  }
  CHECK(count.count() == 0);
  CHECK(c.fault_count() == 1);
  ControllerDesign other = d;
  other.variant = "zpetc-rc";
  CHECK_THROWS_AS(FirInverseRc(other), std::invalid_argument);
}

TEST_CASE("paper-fir-inversion preset, fir-inverse-rc: Fig. 8 on the simulated ETFE",
          "[fir-inverse-rc][preset]") {
  const InversePresetData data = IdentifyStage("paper-fir-inversion", {});
  const FrequencyResponseData& etfe = data.etfe;
  // Rectangular window: H3 times the ETFE is z^-N/2 at every measured bin.
  const ControllerDesign rect =
      DesignFirInverseRc({.period_samples = 250, .inverse_window = Window::kRectangular}, etfe);
  constexpr double kBinTol = 1e-10;  // as for the exact grid
  for (size_t i = 0; i < etfe.size(); ++i) {
    const double w = 2 * M_PI * etfe.freq_hz[i] * etfe.sample_period_s;
    const Complex p =
        etfe.value[i] * rect.Block("H3").AtHz(etfe.freq_hz[i]) * std::polar(1.0, 125 * w);
    CHECK(std::abs(1.0 - p) < kBinTol);
  }
  const ControllerDesign hann = DesignFromPreset("fir-inverse-rc", "paper-fir-inversion");
  CHECK(hann.Block("H1").num.size() == 251);
  CHECK(hann.Block("H2").delay == 125);
  ModalPlant plant(GetPlantPreset("paper-fir-inversion").spec);
  const auto g = [&](double f) { return plant.ResponseAtHz(f); };
  const SmallGainValues vr = Fig2SmallGain(rect, g, 1000.0);
  const SmallGainValues vh = Fig2SmallGain(hann, g, 1000.0);
  CAPTURE(vr.inverse_error_inf_below_cutoff, vh.inverse_error_inf_below_cutoff, vh.loop_inf,
          vh.h1_inf, vh.inverse_error_inf);
  CHECK(vh.inverse_error_inf_below_cutoff < vr.inverse_error_inf_below_cutoff);
  CHECK(vh.loop_inf < 1.0);  // condition (2) against the true stage
  CHECK(vr.loop_inf > 1.0);  // the rectangular inverse violates it near the resonance
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(dir) + "/variantsB_measurements.txt", std::ios::app)
        << "fir-inverse-rc paper-fir-inversion (ETFE, "
        << hann.spec.As<FirInverseRcRecord>("test").snr_db.value()
        << " dB): max |1 - G H3 z^125| below 1 kHz rect = " << vr.inverse_error_inf_below_cutoff
        << ", hann = " << vh.inverse_error_inf_below_cutoff << "; hann ||H1|| = " << vh.h1_inf
        << ", (4) all = " << vh.inverse_error_inf << ", (2) = " << vh.loop_inf << " at "
        << vh.loop_worst_hz << " Hz; rect (2) = " << vr.loop_inf << "\n";
}

TEST_CASE("paper-fir-inversion presets track a 40 Hz triangle on the simulated stage",
          "[fir-inverse-rc][zpetc-rc][preset]") {
  constexpr int kPeriods = 60;
  // RC converges geometrically (rate ~ |1 - H1 H3 G| at the harmonics); after 60 periods
  // the error must have dropped by at least 100x from the first period.
  constexpr double kReduction = 0.01;
  for (const std::string v : {"zpetc-rc", "fir-inverse-rc"}) {
    CAPTURE(v);
    const ControllerDesign d = DesignFromPreset(v, "paper-fir-inversion");
    std::unique_ptr<Controller> c = MakeController(d);
    ModalPlant plant(GetPlantPreset("paper-fir-inversion").spec);
    const int n = d.period_samples;
    double rms0 = 0.0, rms_end = 0.0, max_end = 0.0;
    for (int k = 0; k < kPeriods * n; ++k) {
      const double t = double(k % n) / n;  // triangle, +-1 um, period N
      const double r = t < 0.25 ? 4 * t : (t < 0.75 ? 2 - 4 * t : 4 * t - 4);
      const double y = plant.Output();
      const double e = r - y;
      plant.Step(c->Step(r, y));
      if (k < n) rms0 += e * e;
      if (k >= (kPeriods - 1) * n) rms_end += e * e, max_end = std::max(max_end, std::abs(e));
    }
    rms0 = std::sqrt(rms0 / n);
    rms_end = std::sqrt(rms_end / n);
    CAPTURE(rms0, rms_end, max_end);
    CHECK(rms_end < kReduction * rms0);
    CHECK(c->fault_count() == 0);
    if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
      std::ofstream(std::string(dir) + "/variantsB_measurements.txt", std::ios::app)
          << v << " paper-fir-inversion closed loop, 40 Hz +-1 um triangle, noise-free: e_rms "
          << "period 1 = " << rms0 << " um, period " << kPeriods << " e_rms = " << rms_end
          << " um, e_max = " << max_end << " um\n";
  }
}

}  // namespace
}  // namespace rcbench
