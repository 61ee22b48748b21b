#include "plant/fault_decorators.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/alloc_counter.h"

namespace rcbench {
namespace {

std::unique_ptr<Plant> Stage() {
  return std::make_unique<ModalPlant>(GetPlantPreset("paper-fir-inversion").spec);
}

double Drive(long n) { return std::sin(0.01 * static_cast<double>(n)) + 0.3; }

TEST_CASE("dropout: a scheduled window reports NaN, Inf or the stale sample", "[plant][faults]") {
  constexpr long kStart = 300, kLength = 40, kTotal = 1000;
  for (const DropoutKind kind : {DropoutKind::kNaN, DropoutKind::kInf, DropoutKind::kStale}) {
    CAPTURE(static_cast<int>(kind));
    auto ref = Stage();
    DropoutPlant p(Stage(),
                   {.kind = kind, .window_start_sample = kStart, .window_samples = kLength});
    double last_good = 0.0;
    for (long n = 0; n < kTotal; ++n) {
      const double truth = ref->Step(Drive(n));
      const double y = p.Step(Drive(n));
      const bool in_window = n >= kStart && n < kStart + kLength;
      if (!in_window) {
        REQUIRE(y == truth);  // bit-exact outside the dropout: the inner plant is untouched
        last_good = truth;
        continue;
      }
      switch (kind) {
        case DropoutKind::kNaN:
          REQUIRE(std::isnan(y));
          break;
        case DropoutKind::kInf:
          REQUIRE(std::isinf(y));
          break;
        case DropoutKind::kStale:
          REQUIRE(y == last_good);
          break;
      }
    }
    CHECK(p.dropped_samples() == kLength);
    CHECK(p.sample_index() == kTotal);
  }
}

TEST_CASE("dropout: random bursts have the stated length and rate, seeded", "[plant][faults]") {
  constexpr double kP = 0.01;
  constexpr int kBurst = 5;
  constexpr long kTotal = 200000;
  DropoutSpec spec{
      .kind = DropoutKind::kNaN, .burst_probability = kP, .burst_samples = kBurst, .seed = 11};
  DropoutPlant a(Stage(), spec), b(Stage(), spec);
  std::vector<int> runs;
  int run = 0;
  std::vector<bool> first_pass;
  for (long n = 0; n < kTotal; ++n) {
    const double ya = a.Step(0.0), yb = b.Step(0.0);
    REQUIRE(std::isnan(ya) == std::isnan(yb));
    first_pass.push_back(std::isnan(ya));
    if (std::isnan(ya)) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  REQUIRE(runs.size() > 100);
  for (int r : runs) REQUIRE(r % kBurst == 0);  // back-to-back bursts merge into multiples
  // Renewal process: a burst of L starts after a geometric gap; dropped fraction
  // p L / (1 + p (L - 1)) = 0.0481. 200000 samples hold ~1900 bursts: 3 sigma ~ 7 %.
  const double expected = kP * kBurst / (1.0 + kP * (kBurst - 1));
  constexpr double kRateTolerance = 0.07;
  CHECK(static_cast<double>(a.dropped_samples()) / kTotal ==
        Approx(expected).epsilon(kRateTolerance));
  a.Reset();
  for (long n = 0; n < 1000; ++n) REQUIRE(std::isnan(a.Step(0.0)) == first_pass[n]);
}

TEST_CASE("dropout: stale before any good sample repeats the rest output", "[plant][faults]") {
  DropoutPlant p(Stage(),
                 {.kind = DropoutKind::kStale, .window_start_sample = 0, .window_samples = 3});
  CHECK(p.dropped());
  CHECK(p.Step(5.0) == 0.0);
  CHECK(p.Step(5.0) == 0.0);
  CHECK(p.Step(5.0) == 0.0);
  CHECK_FALSE(p.dropped());
  CHECK(p.Output() != 0.0);  // the real response to the 5 V steps shows again
}

TEST_CASE("fault decorators: invalid specifications are rejected", "[plant][faults]") {
  CHECK_THROWS_AS(DropoutPlant(Stage(), {.burst_probability = -0.1}), std::invalid_argument);
  CHECK_THROWS_AS(DropoutPlant(Stage(), {.burst_probability = 1.5}), std::invalid_argument);
  CHECK_THROWS_AS(DropoutPlant(Stage(), {.burst_probability = std::nan("")}),
                  std::invalid_argument);
  CHECK_THROWS_AS(DropoutPlant(Stage(), {.burst_samples = 0}), std::invalid_argument);
  CHECK_THROWS_AS(DropoutPlant(Stage(), {.window_samples = -1}), std::invalid_argument);
  CHECK_THROWS_AS(JitteredPlant(Stage(), {.sensor_max_s = 2e-4}), std::invalid_argument);
  CHECK_THROWS_AS(JitteredPlant(Stage(), {.actuator_max_s = -1e-6}), std::invalid_argument);
  CHECK_THROWS_AS(JitteredPlant(Stage(), {.sensor_max_s = std::nan("")}), std::invalid_argument);
  CHECK_THROWS_AS(JitteredPlant(nullptr, {}), std::invalid_argument);
}

TEST_CASE("jitter: zero bounds change nothing, sensor jitter interpolates", "[plant][faults]") {
  auto ref = Stage();
  JitteredPlant none(Stage(), {});
  JitteredPlant sensor(Stage(), {.sensor_max_s = 1e-4, .seed = 5});
  double prev = ref->Output();
  double a_sum = 0.0;
  int a_count = 0;
  for (long n = 0; n < 20000; ++n) {
    const double y = ref->Output();
    REQUIRE(none.Step(Drive(n)) == y);
    const double ys = sensor.Step(Drive(n));
    // A convex combination of y[n] and y[n-1]: between them, up to rounding.
    constexpr double kRoundoff = 1e-12;  // um; a few ulps of outputs of order 1 um
    REQUIRE(ys >= std::min(y, prev) - kRoundoff);
    REQUIRE(ys <= std::max(y, prev) + kRoundoff);
    if (std::abs(prev - y) > 1e-4) {
      a_sum += (y - ys) / (y - prev);
      ++a_count;
    }
    prev = y;
    ref->Step(Drive(n));
  }
  // a_n is uniform on [0, 1]: its mean is 1/2; with > 1e4 samples 3 sigma is ~0.01.
  REQUIRE(a_count > 10000);
  constexpr double kMeanTolerance = 0.01;
  CHECK(std::abs(a_sum / a_count - 0.5) < kMeanTolerance);
}

// Phase (rad) of the output relative to a sine input at freq_hz after settling, by lock-in.
double PhaseLag(Plant& p, double freq_hz) {
  const double w = 2 * std::numbers::pi * freq_hz * p.sample_period_s();
  constexpr long kSettle = 20000, kMeasure = 100000;  // 100 exact periods of 100 Hz at 10 kHz
  double c = 0.0, s = 0.0;
  for (long n = 0; n < kSettle + kMeasure; ++n) {
    const double y = p.Step(std::sin(w * n));
    if (n >= kSettle) {
      c += y * std::cos(w * n);
      s += y * std::sin(w * n);
    }
  }
  return std::atan2(c, s);
}

TEST_CASE("jitter: the mean extra lag is half the bound, on either side", "[plant][faults]") {
  constexpr double kFreqHz = 100.0, kTs = 1e-4;
  auto ref = Stage();
  const double base = PhaseLag(*ref, kFreqHz);
  JitteredPlant act(Stage(), {.actuator_max_s = kTs, .seed = 2});
  JitteredPlant sen(Stage(), {.sensor_max_s = kTs, .seed = 3});
  const double expected = -2 * std::numbers::pi * kFreqHz * kTs / 2;  // -0.0314 rad
  // The random part averages over 1e5 samples; 10 % covers it and the interpolation error.
  constexpr double kLagTolerance = 0.1;
  CHECK((PhaseLag(act, kFreqHz) - base) == Approx(expected).epsilon(kLagTolerance));
  // Sampling early by delta reads an older value: also a lag of mean delta.
  CHECK((PhaseLag(sen, kFreqHz) - base) == Approx(expected).epsilon(kLagTolerance));
  CHECK(act.ResponseAtHz(kFreqHz) == ref->ResponseAtHz(kFreqHz));
}

TEST_CASE("fault decorators: Step allocates nothing and Clone keeps state", "[plant][faults]") {
  auto p = WithJitter(WithDropout(Stage(), {.burst_probability = 0.05, .burst_samples = 3}),
                      {.sensor_max_s = 5e-5, .actuator_max_s = 5e-5});
  for (int n = 0; n < 100; ++n) p->Step(Drive(n));
  auto q = p->Clone();
  rcbench::testing::AllocCounter counter;
  for (int n = 100; n < 10100; ++n) {
    const double a = p->Step(Drive(n)), b = q->Step(Drive(n));
    REQUIRE((a == b || (std::isnan(a) && std::isnan(b))));
  }
  CHECK(counter.count() == 0);
}

}  // namespace
}  // namespace rcbench
