// Verification costs: each stability check at N = 250, 500, 10^4 (dense spectrum only
// where O(n^3) is affordable) and closed-loop simulation throughput per variant.
// Compare ratios within one run (docs/verification.md), never lone absolute times.
#include <benchmark/benchmark.h>

#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/presets.h"
#include "variants/standard_rc.h"
#include "verify/argument_principle.h"
#include "verify/closed_loop.h"
#include "verify/loop.h"
#include "verify/simulate.h"
#include "verify/stability.h"

namespace rcbench {
namespace {

ControllerDesign DesignFor(int variant, int n) {
  if (variant == 0) {
    StandardRcSpec s;
    s.period_samples = n;
    return DesignStandardRc(s);
  }
  NoncausalFirRcSpec s;
  s.period_samples = n;
  return DesignNoncausalFirRc(s);
}

const PlantModel& Stage() {
  static const PlantModel p = PlantModelFromSpec(GetPlantPreset("paper-noncausal-fir").spec);
  return p;
}

// Args: {variant (0 standard-rc, 1 noncausal-fir-rc), N}.
void BM_SmallGain(benchmark::State& st) {
  const ControllerDesign d =
      DesignFor(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(SmallGainChecks(d, Stage().tf));
}
void BM_ArgumentPrinciple(benchmark::State& st) {
  const ControllerDesign d =
      DesignFor(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const LoopModel loop = BuildLoop(d, Stage());
  int refined = 0;
  for (auto _ : st) {
    const ArgumentPrincipleResult r = ArgumentPrincipleTest(loop);
    refined = r.refined_points;
    benchmark::DoNotOptimize(r);
  }
  st.counters["refined_points"] = refined;
}
void BM_ClosedLoopEigen(benchmark::State& st) {
  const ControllerDesign d =
      DesignFor(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const LoopModel loop = BuildLoop(d, Stage());
  int states = 0;
  for (auto _ : st) {
    const ClosedLoopSpectrum s = ClosedLoopEigen(loop);
    states = s.states;
    benchmark::DoNotOptimize(s);
  }
  st.counters["states"] = states;
}
#define RCBENCH_STABILITY_ARGS \
  Args({0, 250})->Args({0, 500})->Args({0, 10000})->Args({1, 250})->Args({1, 500})->Args({1, 10000})
BENCHMARK(BM_SmallGain)->RCBENCH_STABILITY_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArgumentPrinciple)->RCBENCH_STABILITY_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopEigen)
    ->Args({0, 250})
    ->Args({0, 500})
    ->Args({1, 250})
    ->Args({1, 500})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Closed-loop simulation throughput: Args {variant index in VariantNames()}.
void BM_Simulate(benchmark::State& st) {
  const std::string v = VariantNames()[st.range(0)];
  const std::string preset = OwnPreset(v);
  const ControllerDesign d = DesignFromPreset(v, preset);
  const ReferenceSpec ref = ParseReference(PaperTriangleReference(preset));
  ModalPlant p(GetPlantPreset(preset).spec);
  auto c = MakeController(d);
  SimulationOptions so;
  so.periods = 20;
  long samples = 0;
  for (auto _ : st) samples += Simulate(*c, p, ref, so).samples;
  st.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  st.SetLabel(v);
}
BENCHMARK(BM_Simulate)
    ->DenseRange(0, static_cast<int>(VariantNames().size()) - 1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rcbench
