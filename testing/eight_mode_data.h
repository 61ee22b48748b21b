// Issue 26's "8-mode data", for tests and benchmarks: the hdd-pzt stage at 100.8 kHz, a
// flat binary +-0.5 V excitation of N = 840 repeated 20 times (after the automatic settling
// periods, as `rcbench plant` runs it), output noise sigma = 1e-3 (seed 1), its ETFE with the
// first 4 periods dropped (as `rcbench identify --discard 4`).
//   const FrequencyResponseData g = testing::EightModeEtfe();
#pragma once

#include <memory>

#include "plant/decorators.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"

namespace rcbench::testing {

inline FrequencyResponseData EightModeEtfe() {
  const PlantPreset p = GetPlantPreset("hdd-pzt");
  auto plant = WithNoise(std::make_unique<ModalPlant>(p.spec), {.std_um = 1e-3, .seed = 1});
  const Excitation e = FlatBinary({.period_samples = 840, .amplitude_v = 0.5});
  const ExperimentData d = RunPeriodicExperiment(*plant, e.period, {.periods = 20});
  return Etfe(
      d.u, d.y,
      {.period_samples = 840, .sample_period_s = p.spec.sample_period_s, .discard_periods = 4});
}

}  // namespace rcbench::testing
