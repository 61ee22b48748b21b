// The papers' claims as named checks, and the built-in results set that CI gates on.
//   std::vector<ClaimCheck> c = CheckPaperClaims({});
//   ResultSet r = ComputeDefaultResults({});   // what `rcbench verify --all` writes
#pragma once

#include <string>
#include <vector>

#include "variants/controller.h"
#include "verify/floor.h"
#include "verify/gate.h"
#include "verify/simulate.h"

namespace rcbench {

struct ClaimCheck {
  std::string id;  // e.g. "paper000/table1/fir-inverse-rc/e_rms_pct"
  std::string description;
  double value = 0.0;
  double lo = 0.0, hi = 0.0;  // the claim holds iff lo <= value <= hi
  bool pass = false;
  std::string message;
  // Under noise the value is the mean over `seeds` noise realisations, and the claim holds
  // only if [value - 2 standard_error, value + 2 standard_error] lies in [lo, hi]
  // (kClaimConfidenceZ in claims.cc); noise-free runs are one deterministic realisation.
  int seeds = 1;
  double standard_error = 0.0;
};

// The noise models the claims are run with. "ideal": the linear stage, no noise. "sensor":
// the stage's measurement chain (plant/presets.h PlantPreset::sensor, plant/sensor.h):
// white sensor noise of the sensor's density over the chain's noise bandwidth, plus the
// ADC's step (the papers' stage: DS1104, 16 bits over +-10 V at 2.5 um/V, LSB 0.763 nm).
// The identification experiment's noise is a separate setting (variants/inverse_presets.h).
struct ClaimConditions {
  std::string name;  // "ideal" | "sensor"
  NoiseModel noise;
};
ClaimConditions IdealConditions();
ClaimConditions SensorConditions(const std::string& stage);

struct ClaimOptions {
  int periods = 60;  // simulated periods per run (metrics over the last 5)
  ClaimConditions conditions = IdealConditions();
  unsigned long long seed = 7;  // first sensor-noise seed
  int seeds = 1;                // noise realisations: seeds seed, seed + 1, ... (>= 1)
};

// A run of one design on a preset stage under the given conditions; `precision` selects
// the FIR memories' arithmetic (variants/controller.h).
SimulationResult RunTracking(const ControllerDesign& d, const std::string& plant_preset,
                             const ReferenceSpec& ref, const ClaimConditions& cond, int periods,
                             unsigned long long seed,
                             FirPrecision precision = FirPrecision::kDouble);

// Largest frequency shift (Hz) of the RC memory's poles from the ideal harmonics k/(N Ts),
// over the harmonics up to band_hz: the roots of 1 - W (plug-in-rc), 1 - H (parallel-rc)
// or 1 - H1 H2 (fig2-rc) next to e^{j 2 pi k / N}, found by Newton's method.
double RcPoleShiftHz(const ControllerDesign& d, double band_hz);

std::vector<ClaimCheck> CheckPaperClaims(const ClaimOptions& opt = {});

struct DefaultResultsOptions {
  int periods = 60;
  bool eigen = false;  // also the dense O(n^3) spectral radius (slow at N = 500)
  bool claims = true;
  // Noise realisations (seeds 7, 8, ...) behind every `sensor` tracking metric and claim:
  // one realisation's e_rms over 5 periods scatters by 1.2-2.5 %, more than some margins.
  int sensor_seeds = 16;
  // The noise study (verify/noise_study.h, ids "noise/..."), run on another thread.
  bool noise_study = true;
};
// Every variant on its preset and on the other preset: stability (argument principle,
// small-gain values), tracking metrics on the papers' references under "ideal" and
// "sensor" conditions, the floor ratio, and the claims (as 1/0 plus their values). Under
// "sensor" each metric is the mean over `sensor_seeds` realisations (periods_to_converge:
// the slowest), with e_rms_pct's standard error beside it.
ResultSet ComputeDefaultResults(const DefaultResultsOptions& opt = {});

}  // namespace rcbench
