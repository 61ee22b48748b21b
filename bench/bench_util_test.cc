// MeasureStepLatency's bookkeeping: what it sets aside as "the thread away", what it
// must keep, and its allocation count. The steps busy-wait on the TSC, so the injected
// delays do not depend on the machine's speed; the machine's own interruptions only add
// set-aside chunks (each can move one held-up step into untimed re-warm steps, and
// counts itself).
#include "bench/bench_util.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace rcbench::bench {
namespace {

void SpinNs(double ns) {
  const std::uint64_t until = ReadTsc() + static_cast<std::uint64_t>(ns * TscTicksPerNs());
  while (ReadTsc() < until) {
  }
}

TEST_CASE("MeasureStepLatency sets aside chunks in which a step was held up") {
  // A 1 us step held up for 200 us once every 1000 calls: the away threshold is
  // max(kAwayNs, kAwayOverMedian x median) = ~20 us here, so every such chunk is set
  // aside, no kept step is that long, and the held-up steps are still in the all-steps
  // figures. (A genuinely slow step is set aside just the same: the harness's documented
  // limit, bench_util.h.)
  constexpr double kStepNs = 1'000.0, kHeldNs = 200'000.0;
  constexpr std::size_t kEvery = 1000, kSteps = 20'000, kChunk = 50;
  const StepStats s = MeasureStepLatency(
      [&](std::size_t k) {
        SpinNs(k % kEvery == kEvery - 1 ? kHeldNs : kStepNs);
        return 0.0;
      },
      kSteps, kChunk);
  CHECK(s.kept_steps == kSteps);
  // Each held-up step fell in a timed chunk (set aside) or in the untimed steps after a
  // chunk the machine's own interruptions set aside: at least one per 1000 timed steps.
  CHECK(s.away_chunks + s.migrations >= kSteps / kEvery);
  CHECK(s.away_threshold_ns >= kAwayOverMedian * kStepNs);
  CHECK(s.away_threshold_ns < kHeldNs);
  CHECK(s.max_ns <= s.away_threshold_ns);
  CHECK(s.all_max_ns >= kHeldNs);
  CHECK(s.median_ns >= 0.8 * kStepNs);
  CHECK(s.median_ns < 2.0 * kStepNs);
}

TEST_CASE("MeasureStepLatency keeps steps that are themselves long") {
  // 30 us per step, above kAwayNs: the threshold follows the median (kAwayOverMedian), so
  // the steps are kept and the histogram fills.
  constexpr double kStepNs = 30'000.0;
  constexpr std::size_t kSteps = 400, kChunk = 8;
  const StepStats s = MeasureStepLatency(
      [&](std::size_t) {
        SpinNs(kStepNs);
        return 0.0;
      },
      kSteps, kChunk);
  CHECK(s.kept_steps == kSteps);
  CHECK(s.median_ns >= 0.9 * kStepNs);
  CHECK(s.p999_ns >= s.median_ns);
}

TEST_CASE("MeasureStepLatency counts the step's allocations and no others") {
  const StepStats none = MeasureStepLatency([](std::size_t k) { return double(k); }, 5000, 100);
  CHECK(none.allocs_per_step == 0.0);
  const StepStats one = MeasureStepLatency(
      [](std::size_t k) {
        auto p = std::make_unique<double>(double(k));
        benchmark::DoNotOptimize(p.get());
        return *p;
      },
      5000, 100);
  CHECK(one.allocs_per_step == Approx(1.0));
}

TEST_CASE("StepInput is one page-aligned 4 KiB page of noise, read with wrap-around") {
  const StepInputPage& x = StepInput();
  const auto first = reinterpret_cast<std::uintptr_t>(&x[0]);
  CHECK(first % 4096 == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(&x[kStepInputSamples - 1]) - first == 4096 - 8);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < kStepInputSamples; ++k) {
    CHECK(&x[k + 3 * kStepInputSamples] == &x[k]);
    sum += x[k];
    sum2 += x[k] * x[k];
  }
  // Unit Gaussian noise: 512 samples give a mean within ~4 / sqrt(512) = 0.18 of 0 and a
  // variance within 0.3 of 1 at more than 4 sigma (the seed is fixed; this checks the copy).
  CHECK(std::abs(sum / kStepInputSamples) < 0.18);
  CHECK(std::abs(sum2 / kStepInputSamples - 1.0) < 0.3);
}

}  // namespace
}  // namespace rcbench::bench
