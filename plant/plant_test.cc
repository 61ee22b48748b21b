#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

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

  CHECK_THROWS_WITH(WithQuantization(base->Clone(), {.output_lsb_um = INFINITY}),
                    Catch::Contains("output_lsb_um") && Catch::Contains("finite"));
  CHECK_THROWS_WITH(WithQuantization(base->Clone(), {.input_lsb_v = NAN}),
                    Catch::Contains("input_lsb_v"));
  // Output quantisation: each reading is the true output's nearest grid point, so the
  // error never exceeds half a step and, on a signal sweeping many steps, is uniform with
  // rms lsb / sqrt(12).
  constexpr double kLsbUm = 0.01;
  auto q = WithQuantization(base->Clone(), {.output_lsb_um = kLsbUm});
  auto truth = base->Clone();
  double err2 = 0.0;
  int steps_seen = 0;
  constexpr int kSamples = 20000;
  for (int n = 0; n < kSamples; ++n) {
    const double u = std::sin(2 * std::numbers::pi * n / 500.0);  // +-0.57 um at 20 Hz
    const double y = q->Step(u), y_true = truth->Step(u);
    CHECK(y == kLsbUm * std::nearbyint(y_true / kLsbUm));
    CHECK(std::abs(y - y_true) <= 0.5 * kLsbUm * (1 + 1e-12));
    err2 += (y - y_true) * (y - y_true);
    steps_seen += std::abs(y_true) > 10 * kLsbUm;
  }
  REQUIRE(steps_seen > kSamples / 2);  // the signal spans many steps
  // 5 % ~ 3 sigma of the rms of 2e4 uniform errors (rel. sd of the mean square 0.9/sqrt(n)).
  CHECK(std::sqrt(err2 / kSamples) == Approx(kLsbUm / std::sqrt(12.0)).epsilon(0.05));
  // Input quantisation: the stage sees the command's nearest grid point (1.1 -> 1.0).
  auto qi = WithQuantization(base->Clone(), {.input_lsb_v = 0.25});
  auto on_grid = base->Clone();
  for (int n = 0; n < 200; ++n) CHECK(qi->Step(1.1) == on_grid->Step(1.0));
  CHECK(on_grid->Output() != 0.0);  // the stage moved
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

TEST_CASE("Bouc-Wen hysteresis: exact per step, bounded for any input") {
  // Output after Step(u[k]) through a one-sample delay is v[k] = d u[k] - h[k].
  const HysteresisSpec hs{};
  const double h_bound = hs.alpha * hs.d / (hs.beta + hs.gamma);
  auto make = [&] {
    return WithHysteresis(std::make_unique<LtiPlant>(TransferFunction{{1.0}, {1.0}, 1, 1e-4}), hs);
  };
  // Alternating +-3 V: the explicit Euler update grew h by |1 - (beta - gamma) 6| = 1.4 per
  // sample and overflowed; the exact step keeps |h| <= alpha d / (beta + gamma).
  auto p = make();
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double u = (k % 2 ? 3.0 : -3.0);
    p->Step(u);
    worst = std::max(worst, std::abs(hs.d * u - p->Output()));
  }
  CHECK(std::isfinite(worst));
  CHECK(worst <= h_bound * (1.0 + 1e-12));
  CHECK(worst > 0.9 * h_bound);  // large steps drive h to its bound
  // Against explicit Euler in 20000 substeps per sample along a linear u (the model is rate
  // independent, so this is the same path): Euler's error is O(beta |du| / 20000) per sample.
  constexpr int kSubsteps = 20000;
  constexpr double kEulerReferenceTol = 1e-3;  // V; Euler's global error here is ~1e-4
  auto q = make();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> dist(-3.0, 3.0);
  double h_ref = 0.0, u_prev = 0.0, max_diff = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double u = dist(rng);
    const double dv = (u - u_prev) / kSubsteps;
    for (int j = 0; j < kSubsteps; ++j)
      h_ref +=
          hs.alpha * hs.d * dv - hs.beta * std::abs(dv) * h_ref - hs.gamma * dv * std::abs(h_ref);
    u_prev = u;
    q->Step(u);
    max_diff = std::max(max_diff, std::abs((hs.d * u - q->Output()) - h_ref));
  }
  CHECK(max_diff < kEulerReferenceTol);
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
