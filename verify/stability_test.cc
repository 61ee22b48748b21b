#include "verify/stability.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "plant/frequency_response_data.h"
#include "plant/modal_plant.h"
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
  c.blocks.push_back({"H1", TransferFunction::Fir(HannLowPass((n - d) / 2, 1000.0), 0, kTs)});
  c.blocks.push_back({"H2", TransferFunction::Delay(d, kTs)});
  // H3 = gain_error * 2 (1 - 0.5 z^-1) z^-(d-1).
  c.blocks.push_back({"H3", {{2.0 * gain_error, -1.0 * gain_error}, {1.0}, d - 1, kTs}});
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
  REQUIRE(ok.size() == 4);
  CHECK(ok[0].name == "cond2");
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

TEST_CASE("checks on raw data agree with the model on the data's own bins") {
  const TransferFunction g = ToTransferFunction(ModalDiscrete({.modes = {{509.0, 0.0045, 1.9}},
                                                               .filter_poles_hz = {},
                                                               .delay_samples = 0,
                                                               .sample_period_s = kTs}));
  ControllerDesign d = ExactInverseFig2(250, 3, 0.9);
  const FrequencyResponseData data = SampleOnGrid(g, 250);
  const auto on_data = SmallGainChecksOnData(d, data);
  const auto on_model = SmallGainChecks(d, g);
  REQUIRE(on_data.size() == on_model.size());
  for (size_t i = 0; i < 3; ++i) {
    CAPTURE(on_data[i].name);
    // The model grid contains the data bins and more: its peak can only be higher.
    CHECK(on_model[i].value >= on_data[i].value * (1 - 1e-12));
    // The worst data bin is one of the data's frequencies.
    const double bin_hz = 1.0 / (250 * kTs);
    CHECK(std::abs(std::remainder(on_data[i].worst_freq_hz, bin_hz)) < 1e-9);
  }
}

TEST_CASE("feedback structure: margins of a known loop") {
  // L = k z^-1 / (1 - z^-1): phase -90 - w/2 ... crosses -180 at w = pi where |L| = k/2.
  ControllerDesign d;
  d.variant = "hand-i";
  d.structure = "feedback";
  d.sample_period_s = kTs;
  d.blocks.push_back({"PID", {{0.5}, {1.0, -1.0}, 1, kTs}});
  const auto r = SmallGainChecks(d, TransferFunction::Gain(1.0, kTs));
  REQUIRE(r.size() == 2);
  // Closed loop 1 - z^-1 + 0.5 z^-1: pole 0.5.
  CHECK(r[0].value == Approx(0.5).epsilon(1e-12));
  CHECK(r[0].pass);
  const Margins mg = LoopMargins(Series(d.blocks[0].tf, TransferFunction::Gain(1.0, kTs)));
  CHECK(mg.gain_margin == Approx(4.0).epsilon(1e-6));  // |L(-1)| = 0.5/2 = 0.25
}

}  // namespace
}  // namespace rcbench
