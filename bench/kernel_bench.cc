// Kernels and filters against the machine's limit: the aligned dot product (the limit),
// each dispatched ISA, FirFilter / FloatFirFilter / PartitionedFirFilter Step(), and
// the anchors (plain strict-IEEE loop over a mirrored buffer, modulo-indexed circular
// buffer, liquid-dsp firfilt_rrrf), over 64 ... 65536 taps.
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/bench_util.h"
#include "core/dot.h"
#include "core/filters.h"
#include "core/float_fir.h"
#include "core/partitioned_fir.h"

#ifdef RCBENCH_HAVE_LIQUID
#include <complex.h>  // liquid.h uses C99 complex types
#include <liquid/liquid.h>
#endif

namespace rcbench::bench {
namespace {

constexpr long kScaling[] = {64, 256, 1024, 4096, 16384, 65536};

// Taps normalised to sum |h| = 1 so that feedback loops with gain < 1 stay bounded.
std::vector<double> Taps(std::size_t n) {
  auto h = Noise(n, 7 + static_cast<unsigned>(n));
  double s = 0.0;
  for (double v : h) s += std::abs(v);
  for (double& v : h) v /= s;
  return h;
}

void ScalingArgs(benchmark::internal::Benchmark* b) {
  for (long t : kScaling) b->Arg(t);
}

// --- The limit and the dispatched kernels, aligned and stationary operands ---------------

void BM_AlignedDot(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  AlignedBuffer a(n), b(n);
  const auto h = Taps(n), x = Noise(n, 3);
  std::copy(h.begin(), h.end(), a.data());
  std::copy(x.begin(), x.end(), b.data());
  LoopTimer t;
  t.Start();
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(Dot(a.data(), b.data(), n));
  }
  const double ns = t.StopNsPerIteration(state);
  state.counters["taps"] = double(n);
  state.counters["ratio_to_limit"] = ns / AlignedDotNs(n);
  state.counters["taps_per_ns"] = double(n) / ns;
  state.SetLabel(IsaName(DotIsa()));
}
BENCHMARK(BM_AlignedDot)->Apply(ScalingArgs);

void BM_DotKernel(benchmark::State& state) {
  const auto isa = static_cast<Isa>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  if (!IsaSupported(isa)) {
    state.SkipWithError("ISA not supported on this CPU");
    return;
  }
  const DotFn f = DotKernel(isa);
  AlignedBuffer a(n), b(n);
  const auto h = Taps(n), x = Noise(n, 3);
  std::copy(h.begin(), h.end(), a.data());
  std::copy(x.begin(), x.end(), b.data());
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(f(a.data(), b.data(), n));
  }
  state.counters["taps"] = double(n);
  state.SetLabel(IsaName(isa));
}
BENCHMARK(BM_DotKernel)->ArgsProduct({{0, 1, 2}, {64, 256, 1024, 4096}});

void BM_DotKernelFloat(benchmark::State& state) {
  const auto isa = static_cast<Isa>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  if (!IsaSupported(isa)) {
    state.SkipWithError("ISA not supported on this CPU");
    return;
  }
  const DotFnF f = DotKernelF(isa);
  std::vector<float> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = float(i % 7) * 0.1f, b[i] = float(i % 5) * 0.2f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(f(a.data(), b.data(), n));
  }
  state.counters["taps"] = double(n);
  state.SetLabel(IsaName(isa));
}
BENCHMARK(BM_DotKernelFloat)->ArgsProduct({{0, 1, 2}, {256, 1024, 4096}});

// --- FIR Step(): the filters and the anchors ----------------------------------------------

void BM_FirStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  FirFilter f(Taps(n));
  RunStepBenchmark(state, n, [&](double x) { return f.Step(x); });
  state.SetLabel(IsaName(DotIsa()));
}
BENCHMARK(BM_FirStep)->Apply(ScalingArgs);

void BM_FloatFirStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto h = Taps(n);
  FloatFirFilter f(h);
  RunStepBenchmark(state, n, [&](double x) { return f.Step(x); });
  // Output error of the float path against the double filter on the same input.
  FloatFirFilter ff(h);
  FirFilter fd(h);
  double err = 0.0, scale = 0.0;
  const auto& x = StepInput();
  for (std::size_t i = 0; i < 4 * n + 4096; ++i) {
    const double yd = fd.Step(x[i]);
    err = std::max(err, std::abs(ff.Step(x[i]) - yd));
    scale = std::max(scale, std::abs(yd));
  }
  state.counters["max_rel_err_vs_double"] = err / scale;
  state.counters["state_bytes"] = double(f.state_bytes());
}
BENCHMARK(BM_FloatFirStep)->Apply(ScalingArgs);

// Anchor: a plain strict-IEEE loop (DotReference: one accumulator, in order) over the
// same mirrored window FirFilter uses.
void BM_PlainLoopStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto h = Taps(n);
  MirroredWindow w(n);
  RunStepBenchmark(state, n, [&](double x) {
    w.Push(x);
    return DotReference(h.data(), w.Window(), n);
  });
}
BENCHMARK(BM_PlainLoopStep)->Apply(ScalingArgs);

// Anchor: a modulo-indexed circular buffer (one buffer of L, an index per tap).
class ModuloFir {
 public:
  explicit ModuloFir(std::vector<double> h) : h_(std::move(h)), buf_(h_.size(), 0.0) {}
  double Step(double x) noexcept {
    const std::size_t n = h_.size();
    buf_[pos_] = x;
    double acc = 0.0;
    for (std::size_t k = 0; k < n; ++k) acc += h_[k] * buf_[(pos_ + n - k) % n];
    pos_ = (pos_ + 1) % n;
    return acc;
  }

 private:
  std::vector<double> h_, buf_;
  std::size_t pos_ = 0;
};

void BM_ModuloStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ModuloFir f(Taps(n));
  RunStepBenchmark(state, n, [&](double x) { return f.Step(x); });
}
BENCHMARK(BM_ModuloStep)->Apply(ScalingArgs);

#ifdef RCBENCH_HAVE_LIQUID
// Anchor: liquid-dsp's float FIR (firfilt_rrrf: push, then execute). liquid has no
// real-double FIR object, so the double comparison is against this float one.
void BM_LiquidStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto hd = Taps(n);
  std::vector<float> h(hd.begin(), hd.end());
  firfilt_rrrf q = firfilt_rrrf_create(h.data(), static_cast<unsigned>(n));
  RunStepBenchmark(state, n, [&](double x) {
    float y;
    firfilt_rrrf_push(q, static_cast<float>(x));
    firfilt_rrrf_execute(q, &y);
    return double(y);
  });
  firfilt_rrrf_destroy(q);
}
BENCHMARK(BM_LiquidStep)->Apply(ScalingArgs);
#endif

// --- The ordering hint: the newest sample consumed last vs first, in a feedback loop ------

// Forward-order AVX-512 kernel (index 0, the newest sample, consumed first): the
// comparison for the summation order Dot() uses.
__attribute__((target("avx512f,avx2,fma"))) double DotNewestFirstAvx512(const double* a,
                                                                        const double* b,
                                                                        std::size_t n) noexcept {
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    s0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s0);
    s1 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 8), _mm512_loadu_pd(b + i + 8), s1);
    s2 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 16), _mm512_loadu_pd(b + i + 16), s2);
    s3 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 24), _mm512_loadu_pd(b + i + 24), s3);
  }
  for (; i + 8 <= n; i += 8)
    s0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), s0);
  if (i < n) {
    const __mmask8 m = static_cast<__mmask8>((1u << (n - i)) - 1);
    s1 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(m, a + i), _mm512_maskz_loadu_pd(m, b + i), s1);
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, _mm512_add_pd(_mm512_add_pd(s0, s1), _mm512_add_pd(s2, s3)));
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) +
         ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
}

// x[n] = r[n] - 0.5 y[n-1], y = FIR(x): every Step() needs the previous output.
void BM_FeedbackStep(benchmark::State& state) {
  const bool newest_last = state.range(0) == 1;
  const auto n = static_cast<std::size_t>(state.range(1));
  if (!newest_last && !IsaSupported(Isa::kAvx512)) {
    state.SkipWithError("needs AVX-512");
    return;
  }
  const DotFn kernel = newest_last ? DotKernel(DotIsa()) : &DotNewestFirstAvx512;
  const auto h = Taps(n);
  MirroredWindow w(n);
  double y = 0.0;
  RunStepBenchmark(state, n, [&](double r) {
    w.Push(r - 0.5 * y);
    y = kernel(h.data(), w.Window(), n);
    return y;
  });
  state.SetLabel(newest_last ? "Dot (newest last)" : "newest first");
}
BENCHMARK(BM_FeedbackStep)->ArgsProduct({{0, 1}, {64, 256, 500, 1000, 4096}});

// --- Long filters: partitioned vs direct ---------------------------------------------------

void BM_PartitionedStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto block = static_cast<std::size_t>(state.range(1));
  const auto far_block = static_cast<std::size_t>(state.range(2));
  PartitionedFirFilter f(Taps(n), block, far_block);
  double ns = 0.0;
  {
    const auto& x = StepInput();
    std::size_t i = 0;
    LoopTimer t;
    t.Start();
    for (auto _ : state) benchmark::DoNotOptimize(f.Step(x[i++]));
    ns = t.StopNsPerIteration(state);
    // Whole blocks in the histogram so that every slice of the schedule is sampled.
    const std::size_t steps = std::max<std::size_t>(200'000 / f.block_size(), 100) * f.block_size();
    const std::size_t chunk = LatencyChunk(ns);
    auto step_k = [&](std::size_t k) { return f.Step(x[k]); };
    // The machine's floors for a step of this cost, timed in alternation with it (see
    // RecordInterleaved): a direct FirFilter, a Dot over two fixed buffers (no moving
    // window), and the same Dot plus the spectra's memory traffic, level by level.
    std::vector<StreamedLevel> levels;
    if (f.spectra_bytes() > 0)
      levels.push_back({f.spectra_bytes(), double(f.spectra_bytes()) / double(f.block_size())});
    if (f.far_spectra_bytes() > 0)
      levels.push_back(
          {f.far_spectra_bytes(), double(f.far_spectra_bytes()) / double(f.far_block_size())});
    const StepBesideFloors r = RecordBesideFloors(step_k, steps, chunk, [&](double median_ns) {
      std::vector<FloorStream> floors;
      floors.push_back(MatchedFloor(median_ns, steps, chunk, [&](std::size_t taps) {
        return [ref = FirFilter(Taps(taps)), &x](std::size_t k) mutable { return ref.Step(x[k]); };
      }));
      floors.push_back(DotFloor(median_ns, steps, chunk));
      if (!levels.empty()) floors.push_back(StreamFloor(median_ns, levels, steps, chunk));
      return floors;
    });
    // Interleaved with the dot of n taps, as every Step() row (it was the cached dot).
    auto partitioned_x = [&](double v) { return f.Step(v); };
    ReportStep(state, ns, n, r.step, InterleavedRatioToLimit(partitioned_x, n));
    state.counters["floor_taps"] = double(r.floors[0].size.taps);
    state.counters["floor_reps"] = double(r.floors[0].size.reps);
    ReportFloor(state, "floor", r.floors[0].stream->Summary());
    ReportFloor(state, "floor_dot", r.floors[1].stream->Summary());
    if (r.floors.size() > 2) ReportFloor(state, "floor_stream", r.floors[2].stream->Summary());
    double per_step = 0.0;
    for (const StreamedLevel& l : levels) per_step += l.bytes_per_step;
    state.counters["spectra_bytes_per_step"] = per_step;
  }
  state.counters["block_size"] = double(f.block_size());
  state.counters["partitions"] = double(f.partitions());
  state.counters["far_block_size"] = double(f.far_block_size());
  state.counters["far_partitions"] = double(f.far_partitions());
  // Deterministic balance of the (near level's) schedule: the dearest sample's scheduled
  // work over the mean, in the class's cost model (1 = perfectly even slices).
  double worst = 0.0, mean = 0.0;
  for (std::size_t s = 0; s < f.block_size(); ++s) {
    const double c = f.ScheduledCost(f.ScheduledWork(s));
    worst = std::max(worst, c);
    mean += c / double(f.block_size());
  }
  state.counters["schedule_max_over_mean"] = mean > 0.0 ? worst / mean : 1.0;
  // The direct FirFilter of the same taps, timed in alternation with the filter.
  FirFilter direct(Taps(n));
  auto partitioned_step = [&](double x) { return f.Step(x); };
  auto direct_step = [&](double x) { return direct.Step(x); };
  state.counters["speedup_vs_direct"] = InterleavedSpeedup(partitioned_step, direct_step);
  state.counters["state_bytes"] = double(f.state_bytes());
}
BENCHMARK(BM_PartitionedStep)
    ->ArgsProduct({{4096, 16384, 65536}, {0}, {0}})
    ->ArgsProduct({{4096}, {16, 32, 64, 128}, {0}})
    ->ArgsProduct({{16384}, {32, 64, 128, 256, 512, 1024}, {0}})
    ->ArgsProduct({{65536}, {64, 128, 256, 512, 1024}, {0}})
    // The boundary of the two-level default (8192 taps is one level of 128), and two
    // levels: block, far block (16384 / 0 / 0 is 64 / 1024, 65536 / 0 / 0 128 / 2048;
    // 16384 / 32 / 512 is the rule without its 1024 floor, 256 / 4096 the 65536 default
    // before the buffers were cache-line aligned).
    ->Args({8192, 0, 0})
    ->Args({8192, 64, 512})
    ->Args({16384, 32, 512})
    ->Args({16384, 128, 1024})
    ->Args({16384, 64, 512})
    ->Args({65536, 64, 2048})
    ->Args({65536, 256, 2048})
    ->Args({65536, 128, 1024})
    ->Args({65536, 256, 4096});

void BM_PartitionedConstruct(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto h = Taps(n);
  for (auto _ : state) {
    PartitionedFirFilter f(h);
    benchmark::DoNotOptimize(&f);
  }
  state.counters["taps"] = double(n);
}
BENCHMARK(BM_PartitionedConstruct)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(65536)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rcbench::bench
