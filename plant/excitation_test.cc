#include "plant/excitation.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "core/fft.h"

using namespace rcbench;

namespace {
// Spectral flatness of an exact multisine: FFT round-off over N <= 4096 points.
constexpr double kFlatRoundoff = 1e-12;
// Binary flatness floor: the measured min/mean of FlatBinary is 0.60-0.65 at N = 250..500
// (docs/identification.md); 0.55 guards against regressions without tracking noise.
constexpr double kBinaryFlatnessFloor = 0.55;
// An MLS with levels +-1 has |U(k)| = sqrt(N + 1) exactly; FFT round-off.
constexpr double kMlsRoundoff = 1e-12;

void Record(const std::string& line) {
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(dir) + "/ident_measurements.txt", std::ios::app) << line << "\n";
}
}  // namespace

TEST_CASE("every MLS tap set of order 3..20 has period 2^n - 1") {
  for (int order = 3; order <= 20; ++order) {
    CAPTURE(order);
    const std::vector<int> taps = MlsTaps(order);
    CHECK(taps.front() == order);
    CHECK(LfsrPeriod(order, taps) == (1L << order) - 1);
  }
  // A non-maximal tap set is detected: x^4 + x^2 + 1 is not primitive.
  const std::vector<int> bad{4, 2};
  CHECK(LfsrPeriod(4, bad) < 15);
  CHECK_THROWS_AS(MlsTaps(2), std::invalid_argument);
  CHECK_THROWS_AS(MlsTaps(21), std::invalid_argument);
}

TEST_CASE("MLS is binary with an exactly flat spectrum") {
  const int order = GENERATE(5, 8, 11);
  CAPTURE(order);
  const Excitation e = MaximumLengthSequence(order, 2.0);
  const int n = (1 << order) - 1;
  REQUIRE(static_cast<int>(e.period.size()) == n);
  for (double v : e.period) REQUIRE(std::abs(v) == 2.0);
  RealFft fft(n);
  std::vector<std::complex<double>> s(n / 2 + 1);
  fft.Forward(e.period, s);
  for (int k = 1; k <= n / 2; ++k)
    CHECK(std::abs(s[k]) == Approx(2.0 * std::sqrt(n + 1.0)).epsilon(kMlsRoundoff));
  CHECK(e.crest_factor == Approx(1.0));
}

TEST_CASE("multisine is flat on the exact N-bin grid and refinement lowers the crest factor") {
  const int n = GENERATE(250, 251, 500, 1000);
  CAPTURE(n);
  const Excitation schroeder = FlatMultisine({.period_samples = n, .refine_iterations = 0});
  const Excitation e = FlatMultisine({.period_samples = n, .amplitude_v = 3.0});
  REQUIRE(static_cast<int>(e.period.size()) == n);
  CHECK(e.min_to_mean_magnitude >= 1.0 - kFlatRoundoff);
  CHECK(static_cast<int>(e.excited_bins.size()) == n / 2);
  double peak = 0.0;
  for (double v : e.period) peak = std::max(peak, std::abs(v));
  CHECK(peak == Approx(3.0));
  CHECK(e.crest_factor < schroeder.crest_factor);
  char buf[160];
  std::snprintf(buf, sizeof buf, "multisine N %d: crest factor Schroeder %.4f, refined %.4f", n,
                schroeder.crest_factor, e.crest_factor);
  Record(buf);
  CHECK(e.crest_factor >= 1.0);
  // Zero mean (DC bin not excited).
  double sum = 0.0;
  for (double v : e.period) sum += v;
  CHECK(std::abs(sum) < 1e-9 * n);
}

TEST_CASE("multisine band limits: bins outside the band carry no energy") {
  const Excitation e = FlatMultisine({.period_samples = 250, .first_bin = 3, .last_bin = 50});
  RealFft fft(250);
  std::vector<std::complex<double>> s(126);
  fft.Forward(e.period, s);
  double in = 0.0, out = 0.0;
  for (int k = 0; k <= 125; ++k) (k >= 3 && k <= 50 ? in : out) += std::norm(s[k]);
  CHECK(out < kFlatRoundoff * in);
  CHECK_THROWS_AS(FlatMultisine({.period_samples = 250, .last_bin = 126}), std::invalid_argument);
}

TEST_CASE("binary sequence of any length: two levels, flat spectrum") {
  const int n = GENERATE(250, 251, 500);
  CAPTURE(n);
  const Excitation e = FlatBinary({.period_samples = n, .amplitude_v = 0.5});
  REQUIRE(static_cast<int>(e.period.size()) == n);
  for (double v : e.period) REQUIRE(std::abs(v) == 0.5);
  CHECK(e.crest_factor == Approx(1.0));
  CHECK(e.min_to_mean_magnitude >= kBinaryFlatnessFloor);
  char buf[160];
  std::snprintf(buf, sizeof buf, "binary N %d: min|U(k)|/mean|U(k)| = %.4f", n,
                e.min_to_mean_magnitude);
  Record(buf);
  CHECK(e.min_to_mean_magnitude == Approx(MinToMeanMagnitude(e.period, e.excited_bins)));
  // Deterministic for a seed.
  CHECK(FlatBinary({.period_samples = n, .amplitude_v = 0.5}).period == e.period);
}

TEST_CASE("excitation input validation") {
  CHECK_THROWS_AS(FlatBinary({.period_samples = 3}), std::invalid_argument);
  CHECK_THROWS_AS(FlatMultisine({.period_samples = 250, .amplitude_v = 0.0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(RepeatPeriods(std::vector<double>{1.0}, 0), std::invalid_argument);
  CHECK(RepeatPeriods(std::vector<double>{1.0, 2.0}, 3) ==
        std::vector<double>{1.0, 2.0, 1.0, 2.0, 1.0, 2.0});
}
