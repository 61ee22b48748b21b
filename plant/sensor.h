// The stage's position-measurement chain as the noise it adds to each sample: a capacitive
// sensor (white displacement-noise density over a first-order bandwidth), the analog
// anti-aliasing poles in front of the converter, an amplifier noise density where one is
// documented, and the ADC's step.
//   const SensorNoise n = SensorNoiseOf(GetPlantPreset(stage).sensor);  // plant/presets.h
//   plant = WithNoise(std::move(plant), {.std_um = n.sigma_um, .seed = 7});
//   plant = WithQuantization(std::move(plant), {.output_lsb_um = n.adc_lsb_um});
#pragma once

#include <vector>

namespace rcbench {

struct SensorChainSpec {
  // One-sided white displacement-noise density of the sensor, um/sqrt(Hz), >= 0, finite.
  double sensor_noise_density_um_per_rthz = 0.0;
  // The sensor's first-order -3 dB bandwidth, Hz, > 0, finite.
  double sensor_bandwidth_hz = 0.0;
  // Real poles of the anti-aliasing filter between sensor and ADC, Hz, each > 0, finite.
  std::vector<double> anti_alias_poles_hz;
  // Input-referred voltage-noise density of an amplifier after the sensor, V/sqrt(Hz),
  // >= 0 (0: none documented); it sees the same anti-aliasing poles.
  double amplifier_noise_density_v_per_rthz = 0.0;
  double sensitivity_um_per_v = 0.0;  // sensor gain, um/V, > 0, finite
  int adc_bits = 16;                  // [1, 32]
  double adc_span_v = 20.0;           // full input span of the ADC (+-10 V: 20), V, > 0
};

struct SensorNoise {
  double noise_bandwidth_hz = 0.0;  // equivalent noise bandwidth of the analog chain
  double sensor_sigma_um = 0.0;     // sensor density * sqrt(noise bandwidth)
  double amplifier_sigma_um = 0.0;  // amplifier density * sensitivity * sqrt(bandwidth)
  double sigma_um = 0.0;            // white noise per sample: both in quadrature
  double adc_lsb_um = 0.0;          // span * sensitivity / 2^bits
  double total_rms_um = 0.0;        // sqrt(sigma^2 + lsb^2 / 12) (uniform quantisation)
};

// Throws std::invalid_argument naming the field and its allowed range.
SensorNoise SensorNoiseOf(const SensorChainSpec& spec);

// Equivalent noise bandwidth integral(0, inf) |H(f)|^2 df of a first-order low-pass at
// `bandwidth_hz` in series with real poles `poles_hz`, by Simpson's rule after mapping
// [0, inf) onto [0, 1) (f = b t / (1 - t)); exact to kNoiseBandwidthRelTol.
inline constexpr double kNoiseBandwidthRelTol = 1e-9;
double NoiseBandwidthHz(double bandwidth_hz, const std::vector<double>& poles_hz);

}  // namespace rcbench
