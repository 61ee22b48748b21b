#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "plant/decorators.h"
#include "plant/lti_plant.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/alloc_counter.h"

using namespace rcbench;

TEST_CASE("plant output never depends on the current input") {
  ModalPlant p(GetPlantPreset("paper-fir-inversion").spec);
  p.Step(1.0);
  const double before = p.Output();
  auto q = p.Clone();
  CHECK(p.Step(100.0) == before);
  CHECK(q->Step(-100.0) == before);
}

TEST_CASE("LTI plant steady-state sine matches the frequency response") {
  ModalPlant p(GetPlantPreset("paper-noncausal-fir").spec);
  const double ts = p.sample_period_s(), f = 250.0;  // 40 samples per period
  const int n_per = 40;
  double y_last[40];
  // ζ = 0.0045 at 509 Hz decays by e^-1 in 70 ms; 20000 samples (2 s) settle to ~1e-12.
  for (int n = 0; n < 20000 + n_per; ++n) {
    const double y = p.Step(std::sin(2 * std::numbers::pi * f * n * ts));
    if (n >= 20000) y_last[n - 20000] = y;
  }
  const Complex g = p.ResponseAtHz(f);
  for (int k = 0; k < n_per; ++k) {
    const int n = 20000 + k;
    const double expected = std::abs(g) * std::sin(2 * std::numbers::pi * f * n * ts + std::arg(g));
    CHECK(std::abs(y_last[k] - expected) < 1e-9);
  }
}

TEST_CASE("decorators: noise is seeded, quantisation rounds, saturation clips") {
  auto base = std::make_unique<ModalPlant>(GetPlantPreset("paper-noncausal-fir").spec);
  auto noisy = WithNoise(base->Clone(), {.std_um = 0.01, .seed = 42});
  auto again = WithNoise(base->Clone(), {.std_um = 0.01, .seed = 42});
  double sum2 = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double a = noisy->Step(0.0), b = again->Step(0.0);
    REQUIRE(a == b);
    sum2 += a * a;
  }
  CHECK(std::sqrt(sum2 / 20000) == Approx(0.01).epsilon(0.03));  // 3 % ~ 4 sigma at n = 2e4
  noisy->Reset();
  again->Reset();
  CHECK(noisy->Output() == again->Output());

  auto q = WithQuantization(base->Clone(), {.output_lsb_um = 0.1});
  for (int n = 0; n < 100; ++n) {
    const double y = q->Step(1.0);
    CHECK(std::abs(y / 0.1 - std::round(y / 0.1)) < 1e-9);
  }
  auto s = std::make_unique<SaturatedPlant>(base->Clone(), SaturationSpec{-1.0, 1.0});
  auto ref = base->Clone();
  for (int n = 0; n < 200; ++n) CHECK(s->Step(5.0) == ref->Step(1.0));
  CHECK(s->saturated_samples() == 200);
}

TEST_CASE("Bouc-Wen hysteresis makes a loop whose width grows with amplitude") {
  // Quasi-static sine through the hysteresis into a one-sample delay, so that after
  // Step(u[k]) the output is the actuator signal v[k]. The loop width is v at the rising
  // zero crossing of u minus v at the falling one.
  auto loop_width = [](double amp) {
    auto p = WithHysteresis(std::make_unique<LtiPlant>(TransferFunction{{1.0}, {1.0}, 1, 1e-4}),
                            HysteresisSpec{});
    const int n = 4000;  // samples per cycle: quasi-static for a rate-independent model
    double rising = 0.0, falling = 0.0;
    for (int k = 0; k <= 2 * n; ++k) {
      p->Step(amp * std::sin(2 * std::numbers::pi * k / n));
      if (k == 2 * n) rising = p->Output();
      if (k == 3 * n / 2) falling = p->Output();
    }
    return falling - rising;  // v lags u: higher on the way down
  };
  const double w1 = loop_width(1.0), w3 = loop_width(3.0);
  CHECK(w1 > 0.02);
  CHECK(w3 > 2.0 * w1);
}

TEST_CASE("plant Step makes no heap allocation") {
  auto p = WithHysteresis(
      WithSaturation(
          WithNoise(std::make_unique<ModalPlant>(GetPlantPreset("paper-fir-inversion").spec),
                    {.std_um = 1e-3}),
          {}),
      {});
  double acc = 0;
  rcbench::testing::AllocCounter c;
  for (int n = 0; n < 100000; ++n) acc += p->Step(std::sin(n * 1e-3));
  CHECK(c.count() == 0);
  CHECK(std::isfinite(acc));
}

TEST_CASE("invalid modal specs are rejected with the field named") {
  ModalSpec s;
  CHECK_THROWS_WITH(ModalPlant(s), Catch::Contains("modes"));
  s.modes = {{-1.0, 0.01, 1.0}};
  CHECK_THROWS_WITH(ModalPlant(s), Catch::Contains("modes[0].freq_hz"));
  s.modes = {{500.0, 1.5, 1.0}};
  CHECK_THROWS_WITH(ModalPlant(s), Catch::Contains("zeta"));
}
