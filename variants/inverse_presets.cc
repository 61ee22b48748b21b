#include "variants/inverse_presets.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "core/format.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"
#include "variants/presets.h"
#include "variants/structure.h"

namespace rcbench {

InversePresetIdentification InversePresetIdentificationFor(const std::string& preset) {
  InversePresetIdentification id;
  id.period_samples = PresetPeriodSamples(preset);
  // The stage's own identification: the order its paper identified (paper 000's order-6
  // model, paper 002's order-2 model (9); docs/variants.md, Cross-stage presets).
  const PlantPreset::InverseIdentification& stage = GetPlantPreset(preset).inverse_identification;
  id.fit_order = stage.fit_order;
  id.fit_max_hz = stage.fit_max_hz;
  return id;
}

InversePresetData IdentifyStage(const std::string& name, const InversePresetIdentification& id) {
  const PlantPreset preset = GetPlantPreset(name);
  ModalPlant plant(preset.spec);
  const Excitation e =
      FlatBinary({.period_samples = id.period_samples, .amplitude_v = id.excitation_v});
  const ExperimentData data = RunPeriodicExperiment(plant, e.period, {.periods = id.periods});
  double ms = 0.0;
  for (double v : data.y) ms += v * v;
  const double rms = std::sqrt(ms / static_cast<double>(data.y.size()));
  InversePresetData out;
  out.noise_std_um = rms / std::pow(10.0, id.snr_db / 20.0);
  std::mt19937_64 rng(id.seed);
  std::normal_distribution<double> normal(0.0, out.noise_std_um);
  std::vector<double> y = data.y;
  for (double& v : y) v += normal(rng);
  out.etfe =
      Etfe(data.u, y,
           {.period_samples = id.period_samples, .sample_period_s = preset.spec.sample_period_s});
  const RationalFitResult fit = FitRational(
      out.etfe,
      {.num_order = id.fit_order, .den_order = id.fit_order, .max_freq_hz = id.fit_max_hz});
  if (!fit.success)
    throw std::runtime_error(name + ": the order-" + std::to_string(id.fit_order) +
                             " fit failed: " + fit.message);
  out.fitted_model = fit.model;
  out.fit_message = fit.message;
  return out;
}

void AddIdentificationNotes(const std::string& preset, const InversePresetIdentification& id,
                            const InversePresetData& data, bool own_stage, ControllerDesign& d) {
  d.notes.push_back("identification: flat binary +-" + FormatSignificant(id.excitation_v, 4) +
                    " V, N = " + std::to_string(id.period_samples) +
                    ", P = " + std::to_string(id.periods) + " periods, sensor noise std " +
                    FormatSignificant(data.noise_std_um, 4) + " um (" +
                    FormatSignificant(id.snr_db, 4) + " dB time-domain SNR, seed " +
                    std::to_string(id.seed) + ")");
  if (!own_stage)
    d.notes.push_back("cross-stage preset: paper 000's pipeline on '" + preset +
                      "' at N = " + std::to_string(id.period_samples) +
                      " (docs/variants.md, Cross-stage presets)");
}

SmallGainValues Fig2SmallGain(const ControllerDesign& d,
                              const std::function<std::complex<double>(double)>& plant_at_hz,
                              double h1_cutoff_hz, int points) {
  if (!d.blocks.Is<Fig2RcBlocks>())
    throw std::invalid_argument("Fig2SmallGain: structure '" + d.structure +
                                "' has no blocks H1, H2 and H3 (allowed: a fig2-rc design)");
  if (points < 2)
    throw std::invalid_argument("Fig2SmallGain: points = " + std::to_string(points) +
                                ", allowed >= 2");
  const auto& [h1, h2, h3] = d.blocks.As<Fig2RcBlocks>("Fig2SmallGain");
  SmallGainValues v;
  const double nyquist_hz = 0.5 / d.sample_period_s;
  for (int i = 0; i < points; ++i) {
    const double f = nyquist_hz * i / (points - 1);
    const Complex e = h2.AtHz(f) - h3.AtHz(f) * plant_at_hz(f);
    const Complex a = h1.AtHz(f);
    v.h1_inf = std::max(v.h1_inf, std::abs(a));
    if (std::abs(e) > v.inverse_error_inf)
      v.inverse_error_inf = std::abs(e), v.inverse_error_worst_hz = f;
    if (f <= h1_cutoff_hz)
      v.inverse_error_inf_below_cutoff = std::max(v.inverse_error_inf_below_cutoff, std::abs(e));
    if (std::abs(a * e) > v.loop_inf) v.loop_inf = std::abs(a * e), v.loop_worst_hz = f;
  }
  return v;
}

}  // namespace rcbench
