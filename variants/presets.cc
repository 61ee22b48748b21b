#include "variants/presets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "core/format.h"
#include "plant/presets.h"
#include "variants/registry.h"

namespace rcbench {

namespace {

// What the paper-002 specs take from a stage: Ts, N, the first mode and the gain scale.
struct StageFacts {
  double sample_period_s;
  int period_samples;
  double first_mode_hz, first_mode_zeta;
  double gain_scale;        // kPaper002DcGainUmPerV / (stage DC gain): keeps Ki G(1), K G(1)
  double u_min_v, u_max_v;  // the stage's actuator range (PlantPreset::actuator)
};

StageFacts FactsOf(const std::string& preset) {
  const PlantPreset p = GetPlantPreset(preset);
  StageFacts f;
  f.sample_period_s = p.spec.sample_period_s;
  f.period_samples = PresetPeriodSamples(preset);
  f.first_mode_hz = p.spec.modes.front().freq_hz;
  f.first_mode_zeta = p.spec.modes.front().zeta;
  double dc = 0.0;  // filters and delay have unit DC gain: G(1) is the sum of the residues
  for (const Mode& m : p.spec.modes) dc += m.dc_gain;
  f.gain_scale = kPaper002DcGainUmPerV / dc;
  f.u_min_v = p.actuator.u_min_v;
  f.u_max_v = p.actuator.u_max_v;
  return f;
}

}  // namespace

void AddCrossStageNote(ControllerDesign& d, const std::string& preset) {
  if (preset == kPaperNoncausalFirStage) return;
  const StageFacts f = FactsOf(preset);
  d.notes.push_back(
      "cross-stage preset: paper 002's specification carried over to '" + preset +
      "' (docs/variants.md, Cross-stage presets): N = " + std::to_string(f.period_samples) +
      ", notch at the stage's first mode " + FormatSignificant(f.first_mode_hz, 6) + " Hz / zeta " +
      FormatSignificant(f.first_mode_zeta, 6) + ", gains x " + FormatSignificant(f.gain_scale, 6) +
      " (1.9 um/V / stage DC gain)");
}

int PresetPeriodSamples(const std::string& preset) { return GetPlantPreset(preset).period_samples; }

int QLeadSamples(double q_cutoff_hz, double sample_period_s) {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s) || !(q_cutoff_hz > 0.0) ||
      !(q_cutoff_hz * sample_period_s < 0.5))
    throw std::invalid_argument("QLeadSamples: q_cutoff_hz = " + std::to_string(q_cutoff_hz) +
                                ", sample_period_s = " + std::to_string(sample_period_s) +
                                "; allowed Ts > 0 and 0 < fc < 1/(2 Ts)");
  // Q = K/(1+K) (1 + z^-1)/(1 - p z^-1), p = (1-K)/(1+K): DC delay 0.5 + p/(1-p) = 1/(2K).
  const double lead = 0.5 / std::tan(std::numbers::pi * q_cutoff_hz * sample_period_s);
  if (!(lead < 1e9))
    throw std::invalid_argument("QLeadSamples: q_cutoff_hz = " + std::to_string(q_cutoff_hz) +
                                " at sample_period_s = " + std::to_string(sample_period_s) +
                                " delays " + std::to_string(lead) + " samples, allowed < 1e9");
  return static_cast<int>(std::lround(lead));
}

PidNotchSpec PidNotchPresetSpec(const std::string& preset) {
  const StageFacts f = FactsOf(preset);
  PidNotchSpec s;
  s.kp = 0.0;  // Sec. IV-B: Kp = 0, Ki = 500, Kd = 0
  s.ki_per_s = 500.0 * f.gain_scale;
  s.kd_s = 0.0;
  s.notch_freq_hz = f.first_mode_hz;  // "tuned to 509 Hz with an estimated damping of 0.0045"
  s.notch_zeta = f.first_mode_zeta;
  s.sample_period_s = f.sample_period_s;  // 10 kHz (docs/variants.md)
  s.u_min_v = f.u_min_v;
  s.u_max_v = f.u_max_v;
  return s;
}

StandardRcSpec StandardRcPresetSpec(const std::string& preset) {
  const StageFacts f = FactsOf(preset);
  StandardRcSpec s;
  s.period_samples = f.period_samples;  // N = 500 at 10 kHz: the 20 Hz period (docs)
  s.q_cutoff_hz = 200.0;                // first-order Butterworth, designed at the stage's rate
  s.m1_samples = QLeadSamples(s.q_cutoff_hz, f.sample_period_s);  // (18): Q's delay, 8
  s.m2_samples = s.m1_samples;
  s.d_ki_per_s = 200.0 * f.gain_scale;  // the DC residue of (16), (0.0025 + 0.0175)/Ts
  s.notch_freq_hz = f.first_mode_hz;
  s.notch_zeta = f.first_mode_zeta;
  s.sample_period_s = f.sample_period_s;
  s.u_min_v = f.u_min_v;
  s.u_max_v = f.u_max_v;
  return s;
}

NoncausalFirRcSpec NoncausalFirRcPresetSpec(const std::string& preset) {
  const StageFacts f = FactsOf(preset);
  NoncausalFirRcSpec s;
  s.period_samples = f.period_samples;
  s.fir_taps = 0;  // 2N - 1 nonzero taps spanning lags 1..2N-1 (docs)
  s.cutoff_hz = 400.0;
  s.window = Window::kHamming;        // fir1's default window
  s.rc_gain = 0.3 * f.gain_scale;     // K
  s.c_ki_per_s = 1.0 * f.gain_scale;  // (19): 0.0001/(z - 1) = Ki Ts/(z - 1) at Ts = 1e-4 s
  s.sample_period_s = f.sample_period_s;
  s.u_min_v = f.u_min_v;
  s.u_max_v = f.u_max_v;
  return s;
}

PidNotchSpec PaperNoncausalFirPidNotchSpec() { return PidNotchPresetSpec(kPaperNoncausalFirStage); }
StandardRcSpec PaperNoncausalFirStandardRcSpec() {
  return StandardRcPresetSpec(kPaperNoncausalFirStage);
}
NoncausalFirRcSpec PaperNoncausalFirNoncausalFirRcSpec() {
  return NoncausalFirRcPresetSpec(kPaperNoncausalFirStage);
}

std::vector<std::string> ControllerPresetNames(const std::string& variant) {
  const VariantDescriptor& v = FindVariant(variant);
  std::vector<std::string> names = {v.own_stage};
  for (const std::string& stage : PlantPresetNames())
    if (stage != v.own_stage) names.push_back(stage);
  return names;
}

std::string OwnPreset(const std::string& variant) { return FindVariant(variant).own_stage; }

std::vector<std::string> PaperReferences(const std::string& preset) {
  return GetPlantPreset(preset).references;
}

std::string PaperTriangleReference(const std::string& preset) {
  for (const std::string& r : PaperReferences(preset))
    if (r.rfind("triangle:", 0) == 0) return r;
  throw std::logic_error("stage '" + preset + "' has no triangle reference");
}

ControllerDesign DesignFromPreset(const std::string& variant, const std::string& preset) {
  const VariantDescriptor& v = FindVariant(variant);
  const std::vector<std::string> names = ControllerPresetNames(variant);
  if (std::find(names.begin(), names.end(), preset) == names.end()) {
    std::string allowed;
    for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown preset '" + preset + "' for variant '" + variant +
                                "' (allowed: " + allowed + ")");
  }
  return v.design_from_stage(preset);
}

}  // namespace rcbench
