// The identification behind paper 000's inverse RC presets (zpetc-rc, fir-inverse-rc),
// designed like the paper: a simulated periodic experiment on the stage (flat binary
// excitation, seeded sensor noise), its ETFE, and a rational fit of the stage's order. On
// paper 000's own stage this is the paper's design (N = 250); on any other stage the same
// pipeline at that stage's N and rate (docs/variants.md, Cross-stage presets).
//   InversePresetData data = IdentifyStage(stage, InversePresetIdentificationFor(stage));
// Plus the small-gain conditions (2)-(4) of a fig2-rc design against a plant response.
#pragma once

#include <algorithm>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/frequency_response_data.h"
#include "variants/controller.h"

namespace rcbench {

// The identification behind the preset (deterministic: fixed seed).
struct InversePresetIdentification {
  int period_samples = 250;         // N = M
  int periods = 16;                 // P averaged periods
  double excitation_v = 1.0;        // binary levels +-excitation_v
  double snr_db = 40.0;             // time-domain output SNR: noise std = rms(y) / 10^(snr/20)
  unsigned long long seed = 20260;  // sensor-noise seed
  int fit_order = 6;                // paper 000: order 6 ... (-1: chosen by BIC)
  double fit_max_hz = 2000.0;       // ... best fit from 0 to 2 kHz
};

struct InversePresetData {
  FrequencyResponseData etfe;
  TransferFunction fitted_model;
  double noise_std_um = 0.0;
  std::string fit_message;
};
// Runs the experiment on the stage preset `preset`, the ETFE and the fit. Throws
// std::runtime_error if the fit fails, std::invalid_argument for an unknown preset.
InversePresetData IdentifyStage(const std::string& preset, const InversePresetIdentification& id);
// The identification of a preset: the defaults above with period_samples = N of the
// preset (variants/presets.h PresetPeriodSamples: 250 or 500) and fit_order = the order of
// the model the stage's own paper identified (its printed model: 6 for paper 000, 2 for
// paper 002's model (9)).
InversePresetIdentification InversePresetIdentificationFor(const std::string& preset);

// H1's cut-off of both inverse RCs (paper 000 Sec. IV-B).
inline constexpr double kPaper000H1CutoffHz = 1000.0;
// H1's cut-off for measured data at sample period ts: paper 000's, at most a fifth of the
// sample rate (its 1 kHz is a tenth of 10 kHz).
inline double InverseH1CutoffHz(double sample_period_s) {
  return std::min(kPaper000H1CutoffHz, 0.2 / sample_period_s);
}

// The notes every inverse preset carries: the identification experiment, and on another
// stage than the variant's own, that it is a cross-stage preset.
void AddIdentificationNotes(const std::string& preset, const InversePresetIdentification& id,
                            const InversePresetData& data, bool own_stage, ControllerDesign& d);
// The rows an inverse variant's spec record S starts with: N and H1's cut-off, window and
// Kaiser beta (members period_samples, h1_cutoff_hz, h1_window, h1_kaiser_beta); `by` is
// S's design function.
template <class S>
std::vector<SpecField<S>> H1SpecFields(const char* by) {
  return {SpecValue<S>(&S::period_samples, Unranged("period_samples", by)),
          SpecValue<S>(&S::h1_cutoff_hz, {"h1_cutoff_hz", 0, 0, true, true, true, false, " Hz", by},
                       nullptr, SpecRole::kLearningBand),
          SpecValue<S>(&S::h1_window, Unranged("h1_window", by)),
          SpecValue<S>(&S::h1_kaiser_beta,
                       {"h1_kaiser_beta", 0, kMaxKaiserBeta, false, false, false, false, "", by})};
}

// States the identification's time-domain SNR in the design's spec record R (snr_db).
template <class R>
void StateIdentificationSnr(ControllerDesign& d, double snr_db) {
  R record = d.spec.As<R>("StateIdentificationSnr");
  record.snr_db = snr_db;
  d.spec = std::move(record);
}

// Conditions (2)-(4) of paper 000 on a uniform grid 0..fs/2 (fig2-rc designs only).
struct SmallGainValues {
  double h1_inf = 0.0;                          // (3) ||H1||_inf
  double inverse_error_inf = 0.0;               // (4) ||H2 - H3 G||_inf over 0..fs/2
  double inverse_error_inf_below_cutoff = 0.0;  // (4) over 0..h1_cutoff_hz
  double loop_inf = 0.0;                        // (2) ||H1 (H2 - H3 G)||_inf: < 1 means stable
  double loop_worst_hz = 0.0;                   // where (2) peaks
  double inverse_error_worst_hz = 0.0;
};
// plant_at_hz: the plant's frequency response. Throws std::invalid_argument for a design
// without the fig2-rc blocks H1, H2 and H3, or points < 2.
SmallGainValues Fig2SmallGain(const ControllerDesign& d,
                              const std::function<std::complex<double>(double)>& plant_at_hz,
                              double h1_cutoff_hz, int points = 20000);

}  // namespace rcbench
