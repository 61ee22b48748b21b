#include "plant/presets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rcbench {

TransferFunction PrintedFirInversionModel() {
  return {{-0.02, 0.08, -0.16, 0.21, -0.17, 0.15, -0.10},
          {1.0, -2.8, 3.4, -3.3, 3.2, -1.9, 0.43},
          0,
          1e-4};
}

TransferFunction PrintedNoncausalFirModel(double ts) {
  // In z: (0.09535 z + 0.09526)/(z^2 - 1.897 z + 0.9972) = z^-1 (0.09535 + 0.09526 z^-1)/(...).
  return {{0.09535, 0.09526}, {1.0, -1.897, 0.9972}, 1, ts};
}

namespace {

// Both papers' stage: u is the dSPACE DS1104's DAC output, +-10 V, which the PDL200
// amplifies x20 into the stack (docs/plant-presets.md, Actuator limits).
PlantPreset::ActuatorRange Ds1104DacRange() {
  return {-10.0, 10.0,
          "dSPACE DS1104 DAC, +-10 V, ahead of the PDL200 amplifier (x20): u is the DAC "
          "voltage, since the 1.9 um/V DC gain is per DAC volt (docs/plant-presets.md)"};
}

// The SR570 pre-amplifiers' two real poles (paper 000), in the stage model and in front of
// the ADC.
constexpr double kSr570PoleHz = 4000.0;

// The measurement chain of both papers' stage (docs/plant-presets.md "Sensor model"):
// Microsense 6810 gauge at 2.5 um/V, the SR570 anti-aliasing poles, the DS1104's 16-bit
// +-10 V ADC.
SensorChainSpec PaperStageSensorChain() {
  return {.sensor_noise_density_um_per_rthz = 5e-6,  // 5 pm/sqrt(Hz), assumed
          .sensor_bandwidth_hz = 5000.0,             // assumed
          .anti_alias_poles_hz = {kSr570PoleHz, kSr570PoleHz},
          .amplifier_noise_density_v_per_rthz = 0.0,
          .sensitivity_um_per_v = 2.5,
          .adc_bits = 16,
          .adc_span_v = 20.0};
}
constexpr const char* kPaperSensorSource =
    "Microsense 6810 at 2.5 um/V (both papers), SR570 poles, DS1104 16-bit ADC; the noise "
    "density and bandwidth assumed (docs/plant-presets.md, Sensor model)";

PlantPreset PaperFirInversionStage() {
  PlantPreset p;
  p.name = kPaperFirInversionStage;
  p.description =
      "Paper 000 stage at 10 kHz: first mode 509 Hz (zeta 0.0045), a weak second mode at "
      "1.65 kHz, a third mode at 4.3 kHz, a two-pole 4 kHz anti-alias/sensor filter and one "
      "sample of computation delay; DC gain 1.90 um/V.";
  p.spec.sample_period_s = 1e-4;
  p.spec.modes = {{509.0, 0.0045, 1.90}, {1650.0, 0.012, -0.015}, {4300.0, 0.03, 0.015}};
  p.spec.filter_poles_hz = {kSr570PoleHz, kSr570PoleHz};
  p.spec.delay_samples = 1;
  p.printed_model = PrintedFirInversionModel();
  p.printed_model_sample_period_s = 1e-4;
  p.printed_model_note =
      "Paper 000 Sec. IV-A, read with the second z^-4 of the numerator as z^-5 and the "
      "names A and B swapped back; unstable as printed (two-decimal rounding).";
  p.period_samples = 250;  // paper 000: 40 Hz triangle at 10 kHz
  p.references = {"triangle:40Hz:5um"};
  p.fit = {6, 6, 2000.0, "order 6 over 0-2 kHz, as paper 000 Sec. IV-A"};
  p.inverse_identification = {6, 2000.0};  // paper 000: "order 6 ... best fit from 0 to 2 kHz"
  p.actuator = Ds1104DacRange();
  p.sensor = PaperStageSensorChain();
  p.sensor_source = kPaperSensorSource;
  return p;
}

PlantPreset PaperNoncausalFirStage() {
  PlantPreset p;
  p.name = kPaperNoncausalFirStage;
  p.description =
      "Paper 002 stage: one mode at 509 Hz (zeta 0.0045), DC gain 1.9 um/V, zero-order hold "
      "at 10 kHz (the rate at which the paper's model (9) is consistent).";
  p.spec.sample_period_s = 1e-4;
  p.spec.modes = {{509.0, 0.0045, 1.9}};
  p.spec.delay_samples = 0;
  p.printed_model = PrintedNoncausalFirModel(1e-4);
  p.printed_model_sample_period_s = 1e-4;
  p.printed_model_note =
      "Paper 002 eq. (9), read at 10 kHz: to its printed digits the ZOH of a 506.3 Hz, "
      "zeta 0.0044, DC 1.902 mode.";
  p.period_samples = 500;  // paper 002: 20 Hz references at 10 kHz
  p.references = {"sine:20Hz:1um", "triangle:20Hz:1um"};
  p.fit = {2, 2, 1500.0, "order 2 over 0-1.5 kHz, as paper 002 eq. (9)"};
  p.inverse_identification = {2, 2000.0};  // paper 000's pipeline at model (9)'s order
  p.actuator = Ds1104DacRange();
  p.sensor = PaperStageSensorChain();
  p.sensor_source = kPaperSensorSource;
  return p;
}

// The PZT actuator of the IEEJ/MSS hard-disk-drive benchmark (nominal case, public
// repository macs-lab/HDDBenchmarkProblem): modes kappa_i / (s^2 + 2 zeta_i w_i s + w_i^2),
// normalised to unit DC gain, sampled at the 100.8 kHz multirate control rate (2 x 420
// sectors x 7200 rpm / 60); N = 840 samples per revolution (docs/plant-presets.md).
PlantPreset HddPztStage() {
  struct PublishedMode {
    double freq_hz, kappa, zeta;  // kappa: residue in (rad/s)^2 per unit input
  };
  constexpr PublishedMode kModes[] = {
      {14800, -0.005, 0.025}, {21500, -0.01, 0.03}, {28000, -0.1, 0.05}, {40200, 0.8, 0.008},
      {42050, 0.3, 0.008},    {44400, -0.25, 0.01}, {46500, 0.3, 0.02},  {100000, 10.0, 0.3}};
  double dc = 0.0;  // G(0) = sum kappa_i / w_i^2
  for (const PublishedMode& m : kModes) dc += m.kappa / std::pow(2 * M_PI * m.freq_hz, 2);
  PlantPreset p;
  p.name = "hdd-pzt";
  p.description =
      "PZT actuator of the IEEJ/MSS hard-disk-drive benchmark: eight modes from 14.8 kHz to "
      "100 kHz, normalised to unit DC gain, zero-order hold at the 100.8 kHz control rate "
      "(7200 rpm, 420 sectors, multirate 2).";
  p.spec.sample_period_s = 1.0 / 100800.0;
  for (const PublishedMode& m : kModes)
    p.spec.modes.push_back({m.freq_hz, m.zeta, m.kappa / std::pow(2 * M_PI * m.freq_hz, 2) / dc});
  p.spec.delay_samples = 0;
  p.printed_model_sample_period_s = p.spec.sample_period_s;
  p.printed_model_note = "the benchmark publishes modes, residues and damping, no discrete model";
  p.period_samples = 840;                                   // one revolution at 7200 rpm: 120 Hz
  p.references = {"sine:120Hz:1um", "triangle:120Hz:1um"};  // repeatable runout harmonics
  p.fit = {16, 16, 0.0, "order 16 (eight modes) over the whole band"};
  p.inverse_identification = {16, 0.0};
  p.actuator = {-10.0, 10.0,
                "assumed: the benchmark states no PZT input range and its simulation clips "
                "nothing; +-10 units (10x the references' amplitude of 1), the papers' "
                "converter range in the stage's normalised units (docs/plant-presets.md)"};
  // Position error signal read through a 16-bit +-10 V converter at 0.25 units/V (+-2.5
  // units, 2.5x the runout amplitude) with white noise up to the 50 kHz first-order
  // bandwidth: sigma = 3.5e-6 units/sqrt(Hz) x sqrt(pi/2 x 50 kHz) = 0.98e-3 units.
  p.sensor = {.sensor_noise_density_um_per_rthz = 3.5e-6,
              .sensor_bandwidth_hz = 50000.0,
              .anti_alias_poles_hz = {},
              .amplifier_noise_density_v_per_rthz = 0.0,
              .sensitivity_um_per_v = 0.25,
              .adc_bits = 16,
              .adc_span_v = 20.0};
  p.sensor_source =
      "assumed: the benchmark's measurement noise is not among the suite's references; "
      "white noise of about 1e-3 units (0.1 % of the runout amplitude) over a 50 kHz "
      "bandwidth and a 16-bit converter over +-2.5 units (docs/plant-presets.md)";
  return p;
}

// The stage registry: one line per stage.
const std::vector<PlantPreset>& Stages() {
  static const std::vector<PlantPreset> kStages = {
      PaperFirInversionStage(),
      PaperNoncausalFirStage(),
      HddPztStage(),
  };
  return kStages;
}

}  // namespace

std::vector<std::string> PlantPresetNames() {
  std::vector<std::string> names;
  for (const PlantPreset& p : Stages()) names.push_back(p.name);
  return names;
}

PlantPreset GetPlantPreset(const std::string& name) {
  for (const PlantPreset& p : Stages())
    if (p.name == name) return p;
  std::string allowed;
  for (const PlantPreset& p : Stages()) allowed += (allowed.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown plant preset '" + name + "' (allowed: " + allowed + ")");
}

ModelCharacteristics Characterize(const TransferFunction& g) {
  ModelCharacteristics c;
  c.poles = g.Poles();
  c.zeros = g.Zeros();
  c.dc_gain = g.DcGain();
  c.spectral_radius = 0.0;
  for (const Complex& p : c.poles) c.spectral_radius = std::max(c.spectral_radius, std::abs(p));
  c.stable = c.spectral_radius < 1.0;
  for (const Complex& p : c.poles) {
    if (p.imag() <= 0.0) continue;
    const Complex s = std::log(p) / g.sample_period_s;
    const double wn = std::abs(s);
    c.resonances.push_back({wn / (2.0 * M_PI), -s.real() / wn});
  }
  std::sort(c.resonances.begin(), c.resonances.end(),
            [](auto a, auto b) { return a.freq_hz < b.freq_hz; });
  return c;
}

}  // namespace rcbench
