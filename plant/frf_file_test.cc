#include "plant/frf_file.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/format.h"
#include "core/state_space.h"
#include "io/input_error.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"

using namespace rcbench;

namespace {

// Two readings of one response in different column conventions differ by the rounding of
// the conversions (dB and degrees, rad/s, 17 digits): measured at most 6.4e-16 relative per
// point. Fitted at the plant's own order (8/8), the fit (LM, then its Gauss-Newton polish,
// plant/rational_fit.cc) moves the optimum by that perturbation times its sensitivity:
// measured 1.9e-13 on the response and 4e-15 on the denominator's coefficients, an
// amplification of about 300. Issue 26's 1e-9 leaves a factor 5000 for other data and
// platforms; LM alone (stopped by the cost's change) ends 9.4e-9 and 2.1e-8 apart and fails
// it, as does a broken unit conversion (O(1)).
constexpr double kSameFitRelTol = 1e-9;
// A value read from a 17-digit file and converted once (pow, polar): a few ulps.
constexpr double kConversionRelTol = 1e-13;

constexpr double kFs = 10000.0;

struct Refusal {
  std::string field;
  int line = 0;
  std::string what;
};

Refusal Refused(const std::string& text, const FrfReadOptions& o = {}) {
  try {
    ParseFrfCsv(text, "f.csv", o);
  } catch (const InputError& e) {
    CHECK(e.file() == "f.csv");
    return {e.field(), e.line(), e.what()};
  }
  return {"(accepted)", 0, ""};
}

std::string Num(double v) { return FormatSignificant(v, kRoundTripDigits); }

// One response as an analyzer would give it: the paper-000 stage, perturbed by a fixed 2 %
// pseudo-random error (so the fit is a real least-squares compromise, weighted by the
// coherence), on a log-spaced grid of 120 points from 20 Hz to 4.5 kHz.
struct Measured {
  std::vector<double> f_hz, coherence;
  std::vector<Complex> g;
};

Measured KnownResponse() {
  const TransferFunction truth =
      ToTransferFunction(ModalPlant(GetPlantPreset("paper-fir-inversion").spec).model());
  Measured m;
  m.f_hz = LogGridHz(20.0, 4500.0, 120);
  std::mt19937_64 rng(26);
  std::normal_distribution<double> n(0.0, 0.02);
  std::uniform_real_distribution<double> c(0.7, 0.99);
  for (double f : m.f_hz) {
    m.g.push_back(truth.AtHz(f) * Complex(1.0 + n(rng), n(rng)));
    m.coherence.push_back(c(rng));
  }
  return m;
}

enum class Convention { kReImHz, kReImRadS, kMagDbPhaseDeg, kMagLinPhaseRad };

std::string Write(const Measured& m, Convention c) {
  std::string s = "# sample_rate_hz = " + Num(kFs) + "\n";
  switch (c) {
    case Convention::kReImHz:
      s += "freq_hz,re,im,coherence\n";
      break;
    case Convention::kReImRadS:
      s += "freq_rad_s,re,im,coherence\n";
      break;
    case Convention::kMagDbPhaseDeg:
      s += "freq_hz,mag_db,phase_deg,coherence\n";
      break;
    case Convention::kMagLinPhaseRad:
      s += "freq_hz,mag,phase_rad,coherence\n";
      break;
  }
  for (std::size_t i = 0; i < m.f_hz.size(); ++i) {
    const Complex g = m.g[i];
    std::string a, b, f = Num(m.f_hz[i]);
    switch (c) {
      case Convention::kReImHz:
        a = Num(g.real()), b = Num(g.imag());
        break;
      case Convention::kReImRadS:
        f = Num(2.0 * M_PI * m.f_hz[i]), a = Num(g.real()), b = Num(g.imag());
        break;
      case Convention::kMagDbPhaseDeg:
        a = Num(20.0 * std::log10(std::abs(g))), b = Num(std::arg(g) * 180.0 / M_PI);
        break;
      case Convention::kMagLinPhaseRad:
        a = Num(std::abs(g)), b = Num(std::arg(g));
        break;
    }
    s += f + "," + a + "," + b + "," + Num(m.coherence[i]) + "\n";
  }
  return s;
}

double RelDiff(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("frf file: the four column conventions give the same data and the same fit") {
  const Measured m = KnownResponse();
  const std::vector<Convention> all = {Convention::kReImHz, Convention::kReImRadS,
                                       Convention::kMagDbPhaseDeg, Convention::kMagLinPhaseRad};
  std::vector<RationalFitResult> fits;
  for (Convention c : all) {
    CAPTURE(static_cast<int>(c));
    const FrequencyResponseData g = ParseFrfCsv(Write(m, c), "f.csv", {});
    REQUIRE(g.size() == m.f_hz.size());
    CHECK(g.sample_period_s == 1.0 / kFs);
    CHECK(g.period_samples == 0);
    CHECK(g.bin.empty());
    for (std::size_t i = 0; i < g.size(); ++i) {
      CHECK(std::abs(g.freq_hz[i] / m.f_hz[i] - 1.0) <= kConversionRelTol);
      CHECK(RelDiff(g.value[i], m.g[i]) <= kConversionRelTol);
      const double var =
          FrfVarianceFromCoherence(std::abs(m.g[i]), m.coherence[i], kFrfDefaultAverages);
      CHECK(std::abs(g.variance[i] / var - 1.0) <= kConversionRelTol);
    }
    // The stage's order 8/8, the delay searched: the 1/sigma weights come from the coherence.
    fits.push_back(FitRational(g, {.num_order = 8, .den_order = 8}));
    CAPTURE(fits.back().message, fits.back().linear_condition);
    REQUIRE(fits.back().success);
  }
  const RationalFitResult& ref = fits[0];
  for (std::size_t c = 1; c < fits.size(); ++c) {
    CAPTURE(c);
    CHECK(fits[c].delay == ref.delay);
    double worst = 0.0;
    for (double f : m.f_hz)
      worst = std::max(worst, RelDiff(fits[c].model.AtHz(f), ref.model.AtHz(f)));
    CHECK(worst <= kSameFitRelTol);
    for (std::size_t i = 0; i < ref.model.den.size(); ++i)
      CHECK(std::abs(fits[c].model.den[i] - ref.model.den[i]) <=
            kSameFitRelTol * std::abs(ref.model.den[i]) + kSameFitRelTol);
  }
  // The weighting matters: the same data without coherence gives another fit, so the test
  // above compares weighted fits, not the uniform one four times.
  FrequencyResponseData flat = ParseFrfCsv(Write(m, Convention::kReImHz), "f.csv", {});
  for (double& v : flat.variance) v = 0.0;
  const RationalFitResult uniform = FitRational(flat, {.num_order = 8, .den_order = 8});
  double diff = 0.0;
  for (double f : m.f_hz) diff = std::max(diff, RelDiff(uniform.model.AtHz(f), ref.model.AtHz(f)));
  // Another fit, not round-off: measured 9 (max relative difference of the responses).
  constexpr double kOtherFitRel = 0.1;
  CHECK(diff > kOtherFitRel);
}

TEST_CASE("frf file: coherence gives |G|^2 (1 - gamma^2) / (n_d gamma^2)") {
  CHECK(FrfVarianceFromCoherence(2.0, 0.8, 4) == Approx(4.0 * 0.2 / (4 * 0.8)).epsilon(1e-15));
  CHECK(FrfVarianceFromCoherence(3.0, 1.0, 2) == 0.0);
  CHECK_THROWS_AS(FrfVarianceFromCoherence(1.0, 0.0, 2), std::invalid_argument);
  CHECK_THROWS_AS(FrfVarianceFromCoherence(1.0, 0.5, 0), std::invalid_argument);
  // The averages option scales the variance as 1/n_d.
  const std::string text = "freq_hz,re,im,coherence\n10,1,0,0.5\n20,0,2,0.8\n";
  const FrequencyResponseData a = ParseFrfCsv(text, "f.csv", {.sample_period_s = 1e-4});
  const FrequencyResponseData b =
      ParseFrfCsv(text, "f.csv", {.sample_period_s = 1e-4, .averages = 8});
  CHECK(a.variance[0] == Approx(1.0 * 0.5 / (kFrfDefaultAverages * 0.5)).epsilon(1e-15));
  CHECK(b.variance[1] == Approx(4.0 * 0.2 / (8 * 0.8)).epsilon(1e-15));
  // Without coherence the variance is unknown: 0.
  CHECK(ParseFrfCsv("freq_hz,re,im\n10,1,0\n", "f.csv", {.sample_period_s = 1e-4}).variance ==
        std::vector<double>{0.0});
}

TEST_CASE("frf file: columns named by options, units from options or headers") {
  const std::string text = "# sample_rate_hz = 1000\nFreq,Gain,Phase\n10,0,90\n20,-20,180\n";
  FrfReadOptions o;
  o.freq_column = "Freq";
  o.mag_column = "Gain";
  o.phase_column = "Phase";
  o.frequency_unit = FrfFrequencyUnit::kHz;
  o.magnitude_unit = FrfMagnitudeUnit::kDb;
  o.phase_unit = FrfPhaseUnit::kDegrees;
  const FrequencyResponseData g = ParseFrfCsv(text, "f.csv", o);
  REQUIRE(g.size() == 2);
  CHECK(g.freq_hz[1] == 20.0);
  CHECK(std::abs(g.value[0] - Complex(0.0, 1.0)) <= kConversionRelTol);
  CHECK(std::abs(g.value[1] - Complex(-0.1, 0.0)) <= kConversionRelTol);
  // Generic header names take their unit from the options.
  const FrequencyResponseData r =
      ParseFrfCsv("frequency,magnitude,phase\n6.283185307179586,2,3.141592653589793\n", "f.csv",
                  {.sample_period_s = 1e-3,
                   .frequency_unit = FrfFrequencyUnit::kRadPerS,
                   .magnitude_unit = FrfMagnitudeUnit::kLinear,
                   .phase_unit = FrfPhaseUnit::kRadians});
  CHECK(std::abs(r.freq_hz[0] - 1.0) <= kConversionRelTol);
  CHECK(std::abs(r.value[0] - Complex(-2.0, 0.0)) <= kConversionRelTol);
}

TEST_CASE("frf file: an analyzer's headers state their units in brackets") {
  const FrequencyResponseData g = ParseFrfCsv(
      "# sample_rate_hz = 1000\nFrequency (rad/s),Magnitude (dB),PHASE [deg],Coherence ()\n"
      "6.283185307179586,-20,-90,1\n",
      "f.csv", {});
  CHECK(std::abs(g.freq_hz[0] - 1.0) <= kConversionRelTol);
  CHECK(std::abs(g.value[0] - Complex(0.0, -0.1)) <= kConversionRelTol);
  const FrequencyResponseData r =
      ParseFrfCsv("Freq [Hz],Re (um/V),Im (um/V)\n10,1,2\n", "f.csv", {.sample_period_s = 1e-3});
  CHECK(r.freq_hz[0] == 10.0);
  CHECK(r.value[0] == Complex(1.0, 2.0));
  const Refusal bad = Refused("# sample_rate_hz = 1000\nfreq (Hz),mag,phase (grad)\n10,1,0\n");
  CHECK(bad.field == "phase (grad)");
  CHECK(bad.line == 2);
  CHECK_THAT(bad.what, Catch::Contains("'grad' is not recognised"));
  const Refusal both = Refused("# sample_rate_hz = 1000\nfreq_hz (rad/s),re,im\n10,1,0\n");
  CHECK(both.field == "freq_hz (rad/s)");
  CHECK_THAT(both.what, Catch::Contains("different frequency units"));
}

TEST_CASE("frf file: a Nyquist row printed with rounding reads as Nyquist") {
  // pi * 1000 rad/s rounded in its last digits, 5.7e-10 above Nyquist, inside
  // kEtfeSamplePeriodRelTol; the data hold exactly Nyquist, never a frequency above it.
  const FrequencyResponseData g = ParseFrfCsv(
      "# sample_rate_hz = 1000\nFrequency (rad/s),Magnitude (dB),Phase (deg)\n"
      "31.83185307179586,0,-10\n3141.592655389793,-40,-175\n",
      "f.csv", {});
  REQUIRE(g.freq_hz.size() == 2);
  CHECK(g.freq_hz[1] == 500.0);
  // Two rows that both round to Nyquist are one frequency: refused as not ascending.
  const Refusal twice =
      Refused("# sample_rate_hz = 1000\nfreq_hz,re,im\n10,1,0\n500.0000001,1,0\n500.0000002,1,0\n");
  CHECK(twice.line == 5);
  CHECK_THAT(twice.what, Catch::Contains("strictly ascending"));
  // Beyond the tolerance the row is refused, naming Nyquist.
  const Refusal above = Refused("# sample_rate_hz = 1000\nfreq_hz,re,im\n10,1,0\n500.001,1,0\n");
  CHECK(above.line == 4);
  CHECK_THAT(above.what, Catch::Contains("Nyquist"));
}

TEST_CASE("frf file: bad input names the file, the line and the field") {
  const std::string rate = "# sample_rate_hz = 1000\n";
  struct Case {
    std::string text;
    FrfReadOptions o;
    std::string field;
    int line;
    std::string says;
  };
  const std::vector<Case> cases = {
      // No sample rate anywhere.
      {"freq_hz,re,im\n10,1,0\n", {}, "sample_rate_hz", 1, "sample rate unknown"},
      // A rate that disagrees with the metadata.
      {rate + "freq_hz,re,im\n10,1,0\n",
       {.sample_period_s = 1.0 / 2000, .sample_period_origin = "--sample-rate-hz 2000"},
       "sample_rate_hz",
       1,
       "--sample-rate-hz 2000"},
      // Units not given and not in the header.
      {rate + "freq,re,im\n10,1,0\n", {}, "freq", 2, "--frf-freq-unit"},
      {rate + "freq_hz,magnitude,phase_deg\n10,1,0\n", {}, "magnitude", 2, "--frf-mag-unit"},
      {rate + "freq_hz,mag_db,phase\n10,1,0\n", {}, "phase", 2, "--frf-phase-unit"},
      // A header unit against the option's.
      {rate + "freq_hz,re,im\n10,1,0\n",
       {.frequency_unit = FrfFrequencyUnit::kRadPerS},
       "freq_hz",
       2,
       "another"},
      // A non-finite row (the CSV layer), a non-increasing frequency, above Nyquist.
      {rate + "freq_hz,re,im\n10,1,0\n20,nan,0\n", {}, "re", 4, "finite"},
      {rate + "freq_hz,re,im\n10,1,0\n10,1,0\n", {}, "freq_hz", 4, "strictly ascending"},
      {rate + "freq_hz,re,im\n10,1,0\n501,1,0\n", {}, "freq_hz", 4, "Nyquist"},
      // Ascending in rad/s by one ulp, one frequency in Hz.
      {rate + "freq_rad_s,re,im\n1000,1,0\n1000.0000000000001,1,0\n",
       {},
       "freq_rad_s",
       4,
       "also in Hz"},
      {rate + "freq_rad_s,re,im\n10,1,0\n3200,1,0\n", {}, "freq_rad_s", 4, "rad/s"},
      {rate + "freq_hz,re,im\n-1,1,0\n", {}, "freq_hz", 3, "allowed [0"},
      // Magnitudes: negative linear, dB that overflows; coherence out of (0, 1].
      {rate + "freq_hz,mag,phase_deg\n10,-1,0\n", {}, "mag", 3, ">= 0"},
      {rate + "freq_hz,mag_db,phase_deg\n10,7000,0\n", {}, "mag_db", 3, "overflows"},
      {rate + "freq_hz,re,im,coherence\n10,1,0,0\n", {}, "coherence", 3, "(0, 1]"},
      {rate + "freq_hz,re,im,coherence\n10,1,0,1.5\n", {}, "coherence", 3, "(0, 1]"},
      // Column sets: missing, mixed, duplicated, unknown, named but absent.
      {rate + "freq_hz,re\n10,1\n", {}, "imaginary part", 2, "beside re"},
      {rate + "freq_hz,re,im,mag_db\n10,1,0,0\n", {}, "mag_db", 2, "give one pair"},
      {rate + "freq_hz,f_hz,re,im\n10,10,1,0\n", {}, "f_hz", 2, "second frequency"},
      {rate + "freq_hz,re,im,var\n10,1,0,0\n", {}, "var", 2, "unknown column"},
      {rate + "freq_hz,re,im\n10,1,0\n", {.coherence_column = "Coh"}, "Coh", 2, "missing"},
      {rate + "re,im\n1,0\n", {}, "frequency", 2, "no frequency column"},
      {rate + "freq_hz,x\n10,1\n", {}, "re", 2, "no response columns"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.text, c.field);
    const Refusal r = Refused(c.text, c.o);
    CHECK(r.field == c.field);
    CHECK(r.line == c.line);
    CHECK_THAT(r.what, Catch::Contains(c.says));
    CHECK_THAT(r.what, Catch::Contains("f.csv"));
  }
  CHECK_THROWS_AS(ParseFrfCsv(rate + "freq_hz,re,im\n10,1,0\n", "f.csv", {.averages = 0}),
                  std::invalid_argument);
}

TEST_CASE("frf file: interpolation onto the N-bin grid") {
  // A pure delay times a gain on an uneven grid: log-magnitude and unwrapped phase are linear
  // in f, so the interpolated bins are exact (to rounding).
  constexpr double kTs = 1e-4;
  const TransferFunction g =
      Series(TransferFunction::Delay(3, kTs), TransferFunction::Gain(2.5, kTs));
  FrequencyResponseData d;
  d.sample_period_s = kTs;
  for (double f : LogGridHz(10.0, 5000.0, 200)) {
    d.freq_hz.push_back(f);
    d.value.push_back(g.AtHz(f));
    d.variance.push_back(1e-6 * f);
  }
  d.freq_hz.back() = 5000.0;  // Nyquist, bin N/2
  d.value.back() = g.AtHz(5000.0);
  const GridInterpolation gi = InterpolateOntoGrid(d, 100);
  REQUIRE(gi.grid.period_samples == 100);
  REQUIRE(gi.grid.bin.front() == 1);  // no data at DC
  REQUIRE(gi.grid.bin.back() == 50);
  REQUIRE(gi.grid.size() == 50);
  CHECK(gi.interpolated_bins == 49);  // bin 50 is a point of the data
  CHECK_THAT(gi.note, Catch::Contains("interpolated 49 of 50 bins"));
  CHECK_THAT(gi.note, Catch::Contains("bin 0 (DC) not measured"));
  constexpr double kDelayRelTol = 1e-12;  // the phase of 200 points, unwrapped and summed
  for (std::size_t i = 0; i < gi.grid.size(); ++i) {
    CAPTURE(i);
    CHECK(gi.grid.freq_hz[i] == gi.grid.bin[i] / (100 * kTs));
    CHECK(RelDiff(gi.grid.value[i], g.AtHz(gi.grid.freq_hz[i])) <= kDelayRelTol);
    CHECK(gi.grid.variance[i] >= 1e-6 * 10.0);
  }
  // re/im interpolation across a resonance would dip; log-magnitude keeps a peak's neighbours:
  // two points of equal magnitude 90 degrees apart interpolate to that magnitude, not 0.707 x.
  FrequencyResponseData r;
  r.sample_period_s = kTs;
  r.freq_hz = {0.0, 5000.0};
  r.value = {Complex(1.0, 0.0), Complex(0.0, -1.0)};
  r.variance = {0.0, 0.0};
  const GridInterpolation ri = InterpolateOntoGrid(r, 4);
  REQUIRE(ri.grid.bin == std::vector<int>{0, 1, 2});
  CHECK(std::abs(std::abs(ri.grid.value[1]) - 1.0) <= kConversionRelTol);
  CHECK(std::abs(std::arg(ri.grid.value[1]) + M_PI / 4) <= kConversionRelTol);

  // Refused: a band the data do not cover (bin 1 at 100 Hz, bin 50 at Nyquist).
  FrequencyResponseData late = d;
  late.freq_hz.front() = 150.0;
  REQUIRE_THROWS_WITH(InterpolateOntoGrid(late, 100),
                      Catch::Contains("covers [150") && Catch::Contains("not extrapolated"));
  FrequencyResponseData short_top = d;
  short_top.freq_hz.pop_back(), short_top.value.pop_back(), short_top.variance.pop_back();
  CHECK_THROWS_WITH(InterpolateOntoGrid(short_top, 100), Catch::Contains("bins 1..50"));
  FrequencyResponseData zero = d;
  zero.value[10] = 0.0;
  CHECK_THROWS_WITH(InterpolateOntoGrid(zero, 100), Catch::Contains("|G| > 0"));
  CHECK_THROWS_AS(InterpolateOntoGrid(d, 3), std::invalid_argument);
}

TEST_CASE("frf file: log-magnitude/phase interpolation beats re/im across a resonance") {
  // The paper-000 stage (509 Hz, zeta 0.0045) at 1000 log-spaced points (a 0.5 % spacing,
  // about half the resonance's half-power bandwidth), onto the 250-bin grid: the bins between
  // points near the resonance are where the two differ (measured: 0.020 against 0.028 max
  // relative error; 0.086 against 0.094 at 400 points).
  const TransferFunction truth =
      ToTransferFunction(ModalPlant(GetPlantPreset("paper-fir-inversion").spec).model());
  FrequencyResponseData d;
  d.sample_period_s = truth.sample_period_s;
  for (double f : LogGridHz(30.0, 0.5 / truth.sample_period_s, 1000)) {
    d.freq_hz.push_back(f);
    d.value.push_back(truth.AtHz(f));
    d.variance.push_back(0.0);
  }
  const GridInterpolation gi = InterpolateOntoGrid(d, 250);
  double polar = 0.0, rect = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < gi.grid.size(); ++i) {
    const double f = gi.grid.freq_hz[i];
    while (j + 2 < d.size() && d.freq_hz[j + 1] <= f) ++j;
    const double t = (f - d.freq_hz[j]) / (d.freq_hz[j + 1] - d.freq_hz[j]);
    const Complex lin = (1 - t) * d.value[j] + t * d.value[j + 1];
    const Complex g = truth.AtHz(f);
    polar = std::max(polar, RelDiff(gi.grid.value[i], g));
    rect = std::max(rect, RelDiff(lin, g));
  }
  CHECK(polar < rect);
}
