// Shared helpers for the rcbench benchmarks: the aligned-dot "machine limit" anchor
// measured in the same process, per-step latency histograms (rdtsc), allocation counts,
// and the standard counters every Step() benchmark reports.
//   StepStats s = MeasureStepLatency([&](std::size_t i) { return f.Step(x[i]); }, 200000);
//   ReportStep(state, ns_per_step, total_taps, s);   // ratio_to_limit, p999_ns, ...
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/aligned_fir.h"
#include "testing/alloc_counter.h"
#include "testing/noise.h"

namespace rcbench::bench {

// 64-byte aligned, zero-initialised doubles (std::vector's allocator gives only 16 bytes).
using AlignedBuffer = AlignedDoubles;

// Gaussian noise, deterministic.
inline std::vector<double> Noise(std::size_t n, unsigned seed) {
  return testing::GaussianNoise(n, seed);
}

// ns per call of the dispatched Dot() over two 64-byte-aligned buffers of `taps`
// doubles that stay put (the proxy for the machine's limit). Measured once per taps
// value and cached for the process (median of 11 batches).
double AlignedDotNs(std::size_t taps);

// Heap allocations so far in this process, counted by testing/alloc_counter (which
// replaces global operator new, or hooks the sanitizer's malloc under ASan).
inline std::size_t AllocationsSoFar() noexcept { return testing::AllocationsSoFar(); }

// Per-step latency histogram from `steps` single calls, each timed with rdtsc.
struct StepStats {
  double mean_ns = 0, median_ns = 0, p999_ns = 0, max_ns = 0;
  double allocs_per_step = 0;
  std::size_t discarded_chunks = 0;  // chunks re-run because the thread was away (see below)
  std::size_t kept_chunks = 0;
  double all_p999_ns = 0, all_max_ns = 0;  // over every timed step, discarded chunks included
};

// TSC ticks per ns, calibrated once against steady_clock.
double TscTicksPerNs();
std::uint64_t ReadTsc() noexcept;
// Timer overhead (ticks) of an empty timed region, subtracted from every sample.
std::uint64_t TscOverheadTicks();

StepStats SummariseTicks(std::vector<std::uint64_t>& ticks, std::size_t allocs);

// Steps are timed back to back in chunks of about 50 us, each step's rdtscp stamps
// following the last one's, so that every moment of a chunk is inside some interval. A
// chunk with an interval longer than kAwayNs (or kAwayOverMedian x the first chunk's
// median step, for long steps) is set aside, its steps re-run untimed (the caches are
// re-warmed), and the chunk timed again, up to 4x as many chunks: the thread was away,
// held by the timer interrupt, the hypervisor or a context switch, and the histogram is
// to show the step's own cost, not this shared machine's. StepStats also keeps p99.9
// and max over every timed step (all_*).
// Measured on this VM (pinned core, a 250-tap AlignedFir timed back to back, 50M steps):
// 1331 intervals per second above 0.5 us, 99 % of them above 10 us (the 1 kHz timer tick
// costs 10-50 us here), none between 0.5 and 1 us; on the other core 1608 per second, 9 %
// of them 2-10 us. Context switches (getrusage, 9 chunks) were all above 27 us. No step
// of this suite is dearer than a few times its median (AlignedFir's window wrap ~2x, the
// partitioned schedule's slices within ~1.2x), so 5 us, 50x a 100 ns step, cuts no step
// short.
// No system call runs inside the timed stream: the getrusage probe this harness used
// before, every chunk, made fir-inverse-rc's N = 1000 steps slow (2.4x the median) 0.53 %
// of the time instead of 0.08 % (ad-hoc driver, pinned core), however many untimed steps
// followed it (4 or 32), and so set the p99.9.
inline constexpr double kAwayNs = 5'000.0;
inline constexpr double kAwayOverMedian = 20.0;
// The away threshold in ticks: max(kAwayNs, kAwayOverMedian x the median of the first
// chunk's n steps), so that a step that is itself long never counts as the thread away.
std::uint64_t AwayTicks(const std::uint64_t* first_chunk_ticks, std::size_t n);
inline std::size_t LatencyChunk(double ns_per_step) noexcept {
  return std::clamp<std::size_t>(static_cast<std::size_t>(50'000.0 / (ns_per_step + 1.0)), 4, 512);
}

template <typename F>
StepStats MeasureStepLatency(F&& step, std::size_t steps, std::size_t chunk = 256) {
  const std::size_t max_chunks = 4 * (steps / chunk + 1);
  std::vector<std::uint64_t> ticks(steps), away(max_chunks * chunk);  // kept / discarded
  const std::size_t allocs0 = AllocationsSoFar();
  std::size_t kept = 0, k = 0, discarded = 0, away_steps = 0;
  std::uint64_t away_ticks = 0;
  for (std::size_t i = 0; i < 64; ++i, ++k) benchmark::DoNotOptimize(step(k));  // warm
  std::uint64_t prev = ReadTsc();
  for (std::size_t attempt = 0; kept < steps && attempt < max_chunks; ++attempt) {
    const std::size_t n = std::min(chunk, steps - kept);
    std::uint64_t longest = 0;
    for (std::size_t i = 0; i < n; ++i, ++k) {
      const std::uint64_t t0 = ReadTsc();
      benchmark::DoNotOptimize(step(k));
      const std::uint64_t t1 = ReadTsc();
      longest = std::max(longest, std::max(t0 - prev, t1 - t0));
      ticks[kept + i] = t1 - t0;
      prev = t1;
    }
    if (attempt == 0) away_ticks = AwayTicks(ticks.data(), n);
    if (longest <= away_ticks) {
      kept += n;
    } else {  // away: keep the chunk aside, re-warm the caches the other tenant took
      std::copy_n(ticks.begin() + kept, n, away.begin() + away_steps);
      away_steps += n;
      ++discarded;
      for (std::size_t i = 0; i < n; ++i, ++k) benchmark::DoNotOptimize(step(k));
      prev = ReadTsc();
    }
  }
  const std::size_t allocs = AllocationsSoFar() - allocs0;
  ticks.resize(kept);
  away.resize(away_steps);
  away.insert(away.end(), ticks.begin(), ticks.end());  // every timed step
  StepStats s = SummariseTicks(ticks, allocs);
  const StepStats all = SummariseTicks(away, allocs);
  s.allocs_per_step = double(allocs) / double(std::max<std::size_t>(k, 1));
  s.discarded_chunks = discarded;
  s.kept_chunks = (kept + chunk - 1) / chunk;
  s.all_p999_ns = all.p999_ns;
  s.all_max_ns = all.max_ns;
  return s;
}

// Thread CPU time in ns (CLOCK_THREAD_CPUTIME_ID): unaffected by time the thread spends
// switched out, which on a shared 2-core machine dominates wall-clock noise.
double ThreadCpuNs() noexcept;

// Thread-CPU ns per iteration of a timed loop: call Start() before `for (auto _ : state)`
// and Stop(state) after.
class LoopTimer {
 public:
  void Start() { t0_ = ThreadCpuNs(); }
  double StopNsPerIteration(const benchmark::State& state);

 private:
  double t0_ = 0;
};

const std::vector<double>& StepInput();  // below

// Thread-CPU ns per call of the aligned dot over `taps` (the limit), one batch of `calls`.
double AlignedDotBatchNs(std::size_t taps, std::size_t calls);

// ratio_to_limit measured robustly on a shared machine: kRatioRounds rounds, each a batch
// of steps (about 0.5 ms) right next to a batch of the aligned dot of `taps` (about as
// long), and the median of the per-round ratios. A neighbour's load that slows one
// round slows both halves alike (the cached AlignedDotNs() and a step time taken
// seconds apart do not share it).
inline constexpr int kRatioRounds = 15;
template <typename F>
double InterleavedRatioToLimit(F&& step, std::size_t taps, double ns_per_step) {
  const std::vector<double>& x = StepInput();
  const std::size_t steps = std::max<std::size_t>(64, std::size_t(500'000.0 / (ns_per_step + 1)));
  const std::size_t calls =
      std::max<std::size_t>(64, std::size_t(500'000.0 / (AlignedDotNs(taps) + 1)));
  std::vector<double> ratios;
  std::size_t k = 0;
  for (int round = 0; round <= kRatioRounds; ++round) {
    const double t0 = ThreadCpuNs();
    for (std::size_t i = 0; i < steps; ++i, ++k) benchmark::DoNotOptimize(step(x[k & 4095]));
    const double step_ns = (ThreadCpuNs() - t0) / double(steps);
    const double dot_ns = AlignedDotBatchNs(taps, calls);
    if (round > 0 && dot_ns > 0.0) ratios.push_back(step_ns / dot_ns);  // round 0 warms up
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

// Sets the counters of a Step() benchmark: ratio_to_limit (ns per step over the aligned
// dot of total_taps, same process; `ratio` if given, else against AlignedDotNs()), taps,
// mean/median/p999/max ns from the histogram, p999_over_median, allocs_per_step; plus
// items processed (one per iteration).
void ReportStep(benchmark::State& state, double ns_per_step, std::size_t total_taps,
                const StepStats& stats, double ratio = 0.0);

// Number of single steps timed for the latency histogram: at least 20000 (p99.9 then
// rests on 20 samples), fewer for long filters to bound the run time.
std::size_t LatencySteps(std::size_t total_taps) noexcept;

// 4096 samples of unit Gaussian noise, shared by all Step() benchmarks.
const std::vector<double>& StepInput();

// The standard Step() benchmark body: a timed loop of step(x) over StepInput(), then a
// latency histogram of single steps, then ReportStep(). `step` is double(double).
template <typename F>
void RunStepBenchmark(benchmark::State& state, std::size_t total_taps, F&& step) {
  const std::vector<double>& x = StepInput();
  std::size_t i = 0;
  LoopTimer timer;
  timer.Start();
  for (auto _ : state) benchmark::DoNotOptimize(step(x[i++ & 4095]));
  const double ns = timer.StopNsPerIteration(state);
  const StepStats stats = MeasureStepLatency([&](std::size_t k) { return step(x[k & 4095]); },
                                             LatencySteps(total_taps), LatencyChunk(ns));
  const double ratio = total_taps > 0 ? InterleavedRatioToLimit(step, total_taps, ns) : 0.0;
  ReportStep(state, ns, total_taps, stats, ratio);
}

}  // namespace rcbench::bench
