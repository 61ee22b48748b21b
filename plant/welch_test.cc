#include "plant/welch.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

#include "plant/decorators.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/lti_plant.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"

using namespace rcbench;

namespace {
// Welch on a smooth first-order plant with many segments: leakage bias of the Hann window
// on a 0.5-pole response over 256 samples plus random error of ~500 averages.
constexpr double kWelchSmoothRel = 0.02;
constexpr int kComparisonRuns = 20;
constexpr double kBandHz = 2000.0;  // paper 000 Fig. 5 band

void Record(const std::string& line) {
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(dir) + "/ident_measurements.txt", std::ios::app) << line << "\n";
}

double RmsRelError(const FrequencyResponseData& g, const Plant& plant, double band_hz) {
  double s = 0.0;
  int c = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.freq_hz[i] > band_hz) continue;
    const Complex t = plant.ResponseAtHz(g.freq_hz[i]);
    s += std::norm(g.value[i] - t) / std::norm(t);
    ++c;
  }
  return std::sqrt(s / c);
}
}  // namespace

TEST_CASE("Welch H1 converges on a smooth plant") {
  LtiPlant plant(TransferFunction{{0.5}, {1.0, -0.5}, 1, 1e-4});
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> u(256 * 256), y(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = normal(rng), y[i] = plant.Step(u[i]);
  const FrequencyResponseData g = WelchH1(u, y, {.segment_samples = 256});
  REQUIRE(g.size() == 128);
  CHECK(g.bin.front() == 1);
  CHECK(RmsRelError(g, plant, 1e9) <= kWelchSmoothRel);
  CHECK_THROWS_AS(WelchH1(u, std::vector<double>(10), {.segment_samples = 256}),
                  std::invalid_argument);
  CHECK_THROWS_AS(WelchH1(u, y, {.segment_samples = 256, .overlap_fraction = 1.0}),
                  std::invalid_argument);
}

TEST_CASE("Welch H1 refuses a non-finite sample and a non-finite sample period") {
  // A NaN sample made suu NaN: "suu <= 0" and "syy > 0" were both false, so the bin came
  // out as H = NaN with coherence 1 and no error; Etfe refuses the same data.
  std::vector<double> u(64, 1.0), y(64, 0.5);
  u[40] = std::nan("");
  CHECK_THROWS_WITH(WelchH1(u, y, {.segment_samples = 16}), Catch::Contains("index 40"));
  u[40] = 1.0;
  y[3] = INFINITY;
  CHECK_THROWS_WITH(WelchH1(u, y, {.segment_samples = 16}), Catch::Contains("index 3"));
  y[3] = 0.5;
  CHECK_NOTHROW(WelchH1(u, y, {.segment_samples = 16}));
  CHECK_THROWS_AS(WelchH1(u, y, {.segment_samples = 16, .sample_period_s = INFINITY}),
                  std::invalid_argument);
}

TEST_CASE("Welch H1: variances are >= 0 even when the coherence rounds above 1") {
  // One segment: coherence 1 in exact arithmetic at every bin, so 1 - coh is rounding only;
  // unclamped it came out negative at some bins, which FitRational refuses.
  LtiPlant plant(TransferFunction{{0.5}, {1.0, -0.5}, 1, 1e-4});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  int bins = 0;
  for (int run = 0; run < 20; ++run) {
    plant.Reset();
    std::vector<double> u(256), y(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = normal(rng), y[i] = plant.Step(u[i]);
    const FrequencyResponseData g = WelchH1(u, y, {.segment_samples = 256});
    for (double v : g.variance) CHECK(v >= 0.0);
    bins += static_cast<int>(g.size());
  }
  CHECK(bins == 20 * 128);
}

TEST_CASE(
    "paper-000 stage at 30 and 60 dB: periodic ETFE beats Welch H1 with equal sample counts") {
  const ModalSpec spec = GetPlantPreset("paper-fir-inversion").spec;
  const int n = 250;
  const Excitation e = FlatBinary({.period_samples = n});  // levels +-1 V, rms 1 V
  struct Case {
    double snr_db;
    int p;
    double min_ratio;  // asserted lower bound of Welch error / ETFE error in 0..2 kHz
  };
  // 1.0: the claim itself (ETFE more accurate). P = 8 at 30 dB is recorded, not asserted: its
  // ratio (~1.07) is too close to 1 for 20 runs to decide. 10.0 at 60 dB: there Welch's
  // leakage bias at the 509 Hz resonance dominates (measured ratio ~30).
  for (const Case c : {Case{30.0, 8, 0.0}, Case{30.0, 16, 1.0}, Case{60.0, 16, 10.0}}) {
    const int p = c.p;
    CAPTURE(c.snr_db, p);
    ModalPlant clean_plant(spec);
    const ExperimentData clean = RunPeriodicExperiment(clean_plant, e.period, {.periods = p});
    double rms = 0.0;
    for (double v : clean.y) rms += v * v;
    rms = std::sqrt(rms / clean.y.size());
    const double sigma = rms / std::pow(10.0, c.snr_db / 20.0);  // output SNR, time domain
    double etfe_sum = 0.0, welch_sum = 0.0, etfe_full = 0.0, welch_full = 0.0;
    for (int run = 0; run < kComparisonRuns; ++run) {
      auto noisy = WithNoise(std::make_unique<ModalPlant>(spec),
                             {.std_um = sigma, .seed = 100u + static_cast<unsigned>(run)});
      const ExperimentData d = RunPeriodicExperiment(*noisy, e.period, {.periods = p});
      const FrequencyResponseData ge = Etfe(d.u, d.y, {.period_samples = n});
      // Welch: Gaussian white input of the same rms, the same P N samples recorded after the
      // same P0 transient periods, segments of N with 50 % overlap (same frequency grid).
      noisy->Reset();
      std::mt19937_64 rng(500 + run);
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int i = 0; i < d.discard_periods * n; ++i) noisy->Step(normal(rng));
      std::vector<double> u(p * n), y(p * n);
      for (int i = 0; i < p * n; ++i) u[i] = normal(rng), y[i] = noisy->Step(u[i]);
      const FrequencyResponseData gw = WelchH1(u, y, {.segment_samples = n});
      etfe_sum += RmsRelError(ge, *noisy, kBandHz);
      welch_sum += RmsRelError(gw, *noisy, kBandHz);
      etfe_full += RmsRelError(ge, *noisy, 1e9);
      welch_full += RmsRelError(gw, *noisy, 1e9);
    }
    const double ratio = welch_sum / etfe_sum, ratio_full = welch_full / etfe_full;
    CAPTURE(ratio, ratio_full);
    CHECK(ratio > c.min_ratio);
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "welch vs periodic ETFE, paper stage, %.0f dB output SNR, P = %d, N = 250: RMS "
                  "relative error ETFE %.4g, Welch %.4g (0-2 kHz), ratio %.3g; all bins ratio %.3g",
                  c.snr_db, p, etfe_sum / kComparisonRuns, welch_sum / kComparisonRuns, ratio,
                  ratio_full);
    Record(buf);
  }
}

TEST_CASE("WelchEffectiveAverages is Welch's formula for the window and step") {
  constexpr double kPi = 3.14159265358979323846;
  const int l = 256;
  std::vector<double> hann(l), rect(l, 1.0);
  for (int i = 0; i < l; ++i) hann[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * i / l);
  CHECK(WelchEffectiveAverages(hann, l, 10) == 10.0);  // no overlap: independent
  CHECK(WelchEffectiveAverages(hann, l / 2, 1) == 1.0);
  // 50 % periodic Hann: rho(1) = 1/6 exactly, rho(2) = 0 (a hop of l).
  const double k = 100;
  CHECK(WelchEffectiveAverages(hann, l / 2, 100) ==
        Approx(k / (1.0 + 2.0 * (1.0 - 1.0 / k) / 36.0)).epsilon(1e-12));
  // Rectangular at 50 %: rho(1) = 1/2.
  CHECK(WelchEffectiveAverages(rect, l / 2, 2) == Approx(2.0 / (1.0 + 2.0 * 0.5 * 0.25)));
  CHECK_THROWS_AS(WelchEffectiveAverages(hann, 0, 3), std::invalid_argument);
}
