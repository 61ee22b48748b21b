// Identification benchmarks: the periodic ETFE for N = 250 ... 65536 with P = 16 (anchored
// by one RealFft of the same size in the same run) and the rational fit for orders 2 ... 8
// (anchored by the linear Levy/SK initial fit alone), and the order search on issue 26's
// 8-mode data up to where BIC stops improving (anchored by the search over orders 1..8).
#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <memory>
#include <vector>

#include "core/fft.h"
#include "plant/decorators.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"
#include "testing/eight_mode_data.h"

namespace rcbench {
namespace {

constexpr int kPeriods = 16;

struct EtfeData {
  std::vector<double> u, y;
};

EtfeData MakeEtfeData(int n) {
  ModalPlant plant(GetPlantPreset("paper-fir-inversion").spec);
  // A refined multisine: any N, O(N log N) to make (FlatBinary's flips are O(N^2)).
  const Excitation e = FlatMultisine({.period_samples = n, .refine_iterations = 10});
  const ExperimentData d = RunPeriodicExperiment(plant, e.period, {.periods = kPeriods});
  return {d.u, d.y};
}

void BM_Etfe(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const EtfeData d = MakeEtfeData(n);
  PeriodicEtfe etfe({.period_samples = n});
  for (auto _ : state) {
    FrequencyResponseData g = etfe.Estimate(d.u, d.y);
    benchmark::DoNotOptimize(g.value.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(n) * kPeriods);
}

// Anchor: one forward real FFT of size N (the ETFE does 2 P + 2 of them).
void BM_RealFftAnchor(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RealFft fft(n);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(0.1 * i);
  std::vector<std::complex<double>> s(n / 2 + 1);
  for (auto _ : state) {
    fft.Forward(x, s);
    benchmark::DoNotOptimize(s.data());
  }
}

// Stable order-n plant with poles spread in angle, radii 0.7 .. 0.95, and delay 1.
FrequencyResponseData FitData(int n) {
  std::vector<Complex> poles, zeros;
  for (int i = 0; i < n / 2; ++i) {
    const double r = 0.7 + 0.25 * i / std::max(1, n / 2 - 1);
    const double th = M_PI * (i + 0.5) / (n / 2 + 0.5);
    poles.push_back(std::polar(r, th));
    poles.push_back(std::polar(r, -th));
    zeros.push_back(std::polar(0.5, th + 0.3));
    zeros.push_back(std::polar(0.5, -th - 0.3));
  }
  if (n % 2) poles.push_back(0.3), zeros.push_back(-0.4);
  const TransferFunction g{PolyFromRoots(zeros), PolyFromRoots(poles), 1, 1e-4};
  return SampleOnGrid(g, 250);
}

void BM_Fit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const FrequencyResponseData data = FitData(n);
  const RationalFitOptions o{.num_order = n, .den_order = n, .max_delay = 3};
  for (auto _ : state) {
    RationalFitResult r = FitRational(data, o);
    benchmark::DoNotOptimize(r.final_cost);
  }
}

// Anchor: the same fit without the Ceres refinement (Levy + SK + delay search only).
void BM_FitLinearOnly(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const FrequencyResponseData data = FitData(n);
  const RationalFitOptions o{
      .num_order = n, .den_order = n, .max_delay = 3, .max_lm_iterations = 0};
  for (auto _ : state) {
    RationalFitResult r = FitRational(data, o);
    benchmark::DoNotOptimize(r.final_cost);
  }
}

// Arg: max_order (kMaxFitOrder = the default search; 8 = the search over 1..8 as anchor).
void BM_OrderSearch(benchmark::State& state) {
  static const FrequencyResponseData data = testing::EightModeEtfe();
  const RationalFitOptions o{.max_order = static_cast<int>(state.range(0))};
  RationalFitResult r;
  for (auto _ : state) {
    r = FitRational(data, o);
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.counters["order"] = r.den_order;
  state.counters["tried"] = static_cast<double>(r.order_trials.size());
}

BENCHMARK(BM_Etfe)->Arg(250)->Arg(500)->Arg(1024)->Arg(4096)->Arg(16384)->Arg(65536)->Unit(
    benchmark::kMicrosecond);
BENCHMARK(BM_RealFftAnchor)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(65536)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fit)->DenseRange(2, 8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitLinearOnly)->DenseRange(2, 8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrderSearch)->Arg(8)->Arg(kMaxFitOrder)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rcbench
