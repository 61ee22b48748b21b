#include "plant/presets.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/state_space.h"

using namespace rcbench;

TEST_CASE("paper 000's printed model is unstable, with DC gain near -0.33") {
  const auto c = Characterize(PrintedFirInversionModel());
  CHECK_FALSE(c.stable);
  CHECK(c.spectral_radius == Approx(1.057).margin(0.001));
  CHECK(c.dc_gain == Approx(-0.33).margin(0.005));
}

namespace {
double RoundTo(double v, double quantum) { return quantum * std::round(v / quantum); }
}  // namespace

TEST_CASE("paper 002's model (9) is the 10 kHz ZOH of its own mode, to its printed digits") {
  const TransferFunction printed = PrintedNoncausalFirModel(1e-4);
  const auto c = Characterize(printed);
  REQUIRE(c.stable);
  REQUIRE(c.resonances.size() == 1);
  const double f = c.resonances[0].freq_hz, zeta = c.resonances[0].zeta, k = c.dc_gain;
  CHECK(f == Approx(506.3).margin(0.1));
  CHECK(zeta == Approx(0.0044).margin(0.00005));
  CHECK(k == Approx(1.902).margin(0.001));
  // Re-discretise that mode at 10 kHz and round to the printed decimals.
  const TransferFunction g =
      ToTransferFunction(DiscretizeZoh(SecondOrderMode(2 * std::numbers::pi * f, zeta, k), 1e-4));
  REQUIRE(g.delay == 1);
  CHECK(RoundTo(g.num[0], 1e-5) == Approx(0.09535).margin(1e-12));
  CHECK(RoundTo(g.num[1], 1e-5) == Approx(0.09526).margin(1e-12));
  CHECK(RoundTo(g.den[1], 1e-3) == Approx(-1.897).margin(1e-12));
  CHECK(RoundTo(g.den[2], 1e-4) == Approx(0.9972).margin(1e-12));
  // Read at 5 kHz, as the paper's text says, the same numbers put the mode at 253 Hz.
  const auto at5k = Characterize(PrintedNoncausalFirModel(2e-4));
  CHECK(at5k.resonances[0].freq_hz == Approx(253.2).margin(0.2));
}

TEST_CASE("plant presets have the physical first mode and DC gain") {
  for (const auto& name : PlantPresetNames()) {
    const PlantPreset p = GetPlantPreset(name);
    const TransferFunction g = ToTransferFunction(ModalDiscrete(p.spec));
    const auto c = Characterize(g);
    CAPTURE(name);
    CHECK(c.stable);
    CHECK(c.dc_gain == Approx(1.9).margin(0.02));
    REQUIRE_FALSE(c.resonances.empty());
    CHECK(c.resonances[0].freq_hz == Approx(509.0).margin(0.5));
    CHECK(c.resonances[0].zeta == Approx(0.0045).margin(1e-5));
    // The polynomial form agrees with the exact state space near the resonance.
    const StateSpace ss = ModalDiscrete(p.spec);
    for (double f : {20.0, 505.0, 509.0, 1500.0})
      CHECK(std::abs(g.AtHz(f) - ss.AtHz(f)) < 1e-7 * std::abs(ss.AtHz(f)));
  }
  CHECK_THROWS_WITH(GetPlantPreset("nope"), Catch::Contains("paper-fir-inversion"));
}
