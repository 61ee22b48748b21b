// The stage presets: the two papers' stage (the same x-axis of the EasyLab serial-kinematic
// stage, one preset per paper) and the HDD benchmark's PZT actuator, each reconstructed
// from physical specifications at its own rate, plus the papers' printed models as data.
//   PlantPreset p = GetPlantPreset(PlantPresetNames().front());
//   ModalPlant plant(p.spec);
// Rationale for every number: docs/plant-presets.md.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/modal_plant.h"
#include "plant/sensor.h"

namespace rcbench {

struct PlantPreset {
  std::string name;
  std::string description;
  ModalSpec spec;                                 // the "true" stage used in simulation
  std::optional<TransferFunction> printed_model;  // the paper's printed model, if it has one
  std::string printed_model_note;                 // how the printed numbers were read
  double printed_model_sample_period_s;
  // The stage's experiment: N samples per reference period at spec.sample_period_s, the
  // references its paper tracks (verify's ParseReference specs, a triangle among them)
  // and the rational-fit orders and band its identification uses.
  int period_samples = 0;
  std::vector<std::string> references;
  struct Fit {
    int num_order = 0, den_order = 0;
    double max_freq_hz = 0.0;
    std::string note;
  } fit;
  // The simulated identification behind the data-based presets (variants/inverse_presets.h):
  // the rational-fit order and band of the model zpetc-rc inverts (0 Hz: up to Nyquist).
  struct InverseIdentification {
    int fit_order = 0;
    double fit_max_hz = 0.0;
  } inverse_identification;
  // The hardware's range of the plant input u, in the units of spec's DC gain (V at the
  // amplifier input for the papers' stage), and where it comes from. Designs on the stage
  // clip their command to it (variants/presets.h). NaN until the stage sets it.
  struct ActuatorRange {
    double u_min_v = std::numeric_limits<double>::quiet_NaN();
    double u_max_v = std::numeric_limits<double>::quiet_NaN();
    std::string source;
  } actuator;
  // The stage's position-measurement chain (plant/sensor.h): what the 'sensor' tracking
  // condition adds to each sample (verify/claims.h SensorConditions), and where it comes from.
  SensorChainSpec sensor;
  std::string sensor_source;
};

// The papers' stages by name, for the variants designed on them (their descriptors are in
// plant/presets.cc).
inline constexpr const char* kPaperFirInversionStage = "paper-fir-inversion";  // paper 000
inline constexpr const char* kPaperNoncausalFirStage = "paper-noncausal-fir";  // paper 002

// The stage registry (plant/presets.cc `Stages()`). Throws std::invalid_argument listing
// the valid names.
PlantPreset GetPlantPreset(const std::string& name);
std::vector<std::string> PlantPresetNames();

// Paper 000's printed 6th-order model, read as described in docs/papers.md:
// numerator -0.02 +0.08 -0.16 +0.21 -0.17 +0.15 -0.10 (the second z^-4 is z^-5),
// denominator 1 -2.8 +3.4 -3.3 +3.2 -1.9 +0.43, in z^-1, Ts = 1e-4 s.
TransferFunction PrintedFirInversionModel();
// Paper 002's model (9): (0.09535 z + 0.09526)/(z^2 - 1.897 z + 0.9972).
TransferFunction PrintedNoncausalFirModel(double sample_period_s);

// Characteristics of a discrete model for reports and the CLI.
struct ModelCharacteristics {
  std::vector<Complex> poles, zeros;
  double dc_gain;
  double spectral_radius;
  bool stable;
  struct Resonance {
    double freq_hz, zeta;
  };
  std::vector<Resonance> resonances;  // from complex pole pairs: s = ln(z)/Ts
};
ModelCharacteristics Characterize(const TransferFunction& g);

}  // namespace rcbench
