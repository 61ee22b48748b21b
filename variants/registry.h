// The variant registry: one descriptor per controller variant, registered once in
// variants/registry.cc. Every place that iterates over variants (the CLI, the results set,
// the report, benchmarks, tests) loops over Variants(); an unknown name is an error.
//   for (const VariantDescriptor& v : Variants()) {
//     ControllerDesign d = v.design_from_stage(v.own_stage);
//     std::unique_ptr<Controller> c = v.make(d, FirPrecision::kDouble);
//   }
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/frequency_response_data.h"
#include "variants/controller.h"
#include "variants/design_schema.h"
#include "variants/fir_design.h"

namespace rcbench {

// What a design from data needs beyond a sample period.
enum class DesignInput {
  kNone,   // physical specification only (a model gives the sample period)
  kModel,  // a rational model to invert (zpetc-rc)
  kEtfe,   // an ETFE on the N-bin grid (fir-inverse-rc)
};

// Design options a variant takes (bit set in VariantDescriptor::options).
enum DesignOption : unsigned {
  kOptionPeriod = 1u << 0,       // --period-samples
  kOptionFirTaps = 1u << 1,      // --fir-taps
  kOptionCutoff = 1u << 2,       // --cutoff-hz (Q, H or H1)
  kOptionWindow = 1u << 3,       // --window
  kOptionKaiserBeta = 1u << 4,   // --kaiser-beta
  kOptionMemoryOrder = 1u << 5,  // --memory-order (high-order-rc's m)
};

// A design from options: the specification of `stage` (the variant's own stage when empty)
// with the given overrides, at the sample period of `model` (or `etfe`) when one is given.
struct DesignRequest {
  std::string stage;
  const TransferFunction* model = nullptr;
  const FrequencyResponseData* etfe = nullptr;
  std::optional<int> period_samples, fir_taps, memory_order;
  std::optional<double> cutoff_hz, kaiser_beta;
  std::optional<Window> window;
  // The plant's sample period when no model states it (design --etfe: the ETFE's metadata).
  std::optional<double> sample_period_s;
};

// A plant known from measurements (rcbench report --data): the ETFE on the N-bin grid, a
// rational fit of it, and the first resonance read from the fit.
struct MeasuredPlant {
  const FrequencyResponseData* etfe = nullptr;
  const TransferFunction* fitted_model = nullptr;
  double sample_period_s = 0.0;
  int period_samples = 0;
  double first_mode_hz = 0.0, first_mode_zeta = 0.0;
  // The resonance with the largest |G| (the notch's); 0 = the first mode.
  double dominant_mode_hz = 0.0, dominant_mode_zeta = 0.0;
};

// The design rules from data (docs/measured.md): a filter's cut-off is a fraction of the
// first resonance, capped at kDataCutoffMaxFractionOfRate of the sample rate (fs/5: the
// filters' phase stays usable there). The fractions reproduce the papers' cut-offs on their
// 509 Hz stage: Q 200 Hz (0.4 f1), H 400 Hz (0.8 f1), H1 1 kHz (2 f1).
inline constexpr double kDataCutoffMaxFractionOfRate = 0.2;
inline constexpr double kDataQCutoffOfFirstMode = 0.4;
inline constexpr double kDataHCutoffOfFirstMode = 0.8;
inline constexpr double kDataH1CutoffOfFirstMode = 2.0;
inline double DataCutoffHz(const MeasuredPlant& m, double fraction_of_first_mode) {
  const double cap = kDataCutoffMaxFractionOfRate / m.sample_period_s;
  return m.first_mode_hz > 0 ? std::min(fraction_of_first_mode * m.first_mode_hz, cap) : cap;
}
// pid-notch's integral gain from data (docs/measured.md): the integral loop's crossover
// Ki |G(1)| / (2 pi) at this fraction of the first resonance; the paper's 500 V/(um s) on its
// 1.9 um/V, 509 Hz stage is a crossover at 0.297 f1. Then Ki is lowered by
// kDataPidGainStep until the loop's sensitivity peak on the fitted model is at most
// kDataPidMaxSensitivity (a modulus margin of 0.5, verify/stability.h
// kSensitivityPeakGuideline), evaluated on kDataPidGridPoints points around the circle
// (fs / 65536 apart: 1.5 Hz at 100.8 kHz, well inside a mode's half-power width 2 zeta f
// for zeta >= 1e-4 above 8 kHz, or zeta >= 1e-3 above 800 Hz).
inline constexpr double kDataPidCrossoverOfFirstMode = 0.3;
inline constexpr double kDataPidMaxSensitivity = 2.0;
inline constexpr double kDataPidGainStep = 0.8;
inline constexpr int kDataPidGridPoints = 1 << 16;

// Paper 002's stage DC gain, on which its physical gains were chosen (model (9): 1.902,
// docs/plant-presets.md): the reference of the loop-gain rule that the cross-stage presets
// and the data rules share, paper 002's gains scaled by kPaper002DcGainUmPerV / G(1) so that
// the loop gains Ki G(1) and K G(1) are paper 002's.
inline constexpr double kPaper002DcGainUmPerV = 1.9;
// The data rules' gain scale, kPaper002DcGainUmPerV / G(1) of the fitted model. Throws
// std::invalid_argument naming `who` without a model or for a DC gain that is not positive
// and finite.
double DataGainScale(const MeasuredPlant& m, const std::string& who);

// The notch's resonance: the dominant one, else the first.
inline double DataNotchHz(const MeasuredPlant& m) {
  return m.dominant_mode_hz > 0 ? m.dominant_mode_hz : m.first_mode_hz;
}
inline double DataNotchZeta(const MeasuredPlant& m) {
  return m.dominant_mode_hz > 0 ? m.dominant_mode_zeta : m.first_mode_zeta;
}

struct VariantDescriptor {
  std::string name;
  std::string structure;  // variants/controller.h
  std::string own_stage;  // the stage its paper designs it on (plant/presets.h)
  std::string paper;      // where it is defined, e.g. "paper 002 Sec. II, eqs. (15)-(18)"
  DesignInput needs = DesignInput::kNone;
  unsigned options = 0;  // DesignOption bits
  // The variant on a stage preset: its own paper's design on own_stage, the same method
  // carried over on every other stage (docs/variants.md, Cross-stage presets).
  ControllerDesign (*design_from_stage)(const std::string& stage) = nullptr;
  // Throws std::invalid_argument for a specification outside its ranges.
  ControllerDesign (*design_from_request)(const DesignRequest& request) = nullptr;
  ControllerDesign (*design_from_data)(const MeasuredPlant& plant) = nullptr;
  // A variant with a long FIR memory (its taps grow with N): its design on `stage` at
  // period N instead of the stage's, for the long-memory study (variants/long_memory.h);
  // null for the other variants.
  ControllerDesign (*design_at_period)(const std::string& stage, int period_samples) = nullptr;
  std::unique_ptr<Controller> (*make)(const ControllerDesign& d, FirPrecision p) = nullptr;
  // design.json: its spec record's keys, ranges and restating gains (SpecSchemaOf<R>(),
  // variants/design_spec.h), and the checks of the values that restate a block
  // (variants/design_schema.h).
  SpecSchema spec;
  void (*check_file)(const DesignFileCheck& c) = nullptr;

  bool Takes(DesignOption o) const { return (options & o) != 0; }
};

// Every variant, in the order of the papers' comparison.
const std::vector<VariantDescriptor>& Variants();
// Throws std::invalid_argument naming `name` and the registered variants.
const VariantDescriptor& FindVariant(const std::string& name);
// "pid-notch, standard-rc, ...": the registered names, for messages.
std::string VariantNameList();

}  // namespace rcbench
