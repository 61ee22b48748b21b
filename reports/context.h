// Internal to reports/: the state one report run passes from stage to stage (the
// document being written, results.json, the figures still to render) and the helpers
// every stage uses to write figure data.
//   ReportContext ctx(config, tmp_dir);
//   ctx.WriteResponseCsv("fig5-true.csv", freqs, values);
#pragma once

#include <chrono>
#include <complex>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/state_space.h"
#include "plant/frequency_response_data.h"
#include "plant/presets.h"
#include "reports/config.h"
#include "reports/document.h"
#include "reports/gnuplot.h"
#include "variants/controller.h"
#include "verify/gate.h"

namespace rcbench {

// What one stage (plant preset) carries through the pipeline.
struct StageRun {
  PlantPreset preset;
  int period_samples = 0;    // N of the paper's reference (250 or 500)
  StateSpace true_model;     // ZOH of the modal stage
  TransferFunction true_tf;  // the same, as a transfer function (factored den)
  bool have_etfe = false;
  FrequencyResponseData etfe;  // from the simulated periodic experiment
  bool have_fit = false;
  TransferFunction fit;                   // rational fit of the ETFE
  std::vector<ControllerDesign> designs;  // the variants designed for this stage
};

// One controller of the comparison: its variant, the stage it was designed for, the design.
struct VariantRun {
  std::string variant, preset;
  ControllerDesign design;
};

// The paper's stage of each variant (variants/presets.h OwnPreset).
std::string PresetOfVariant(const std::string& variant);
// The stage's paper references (variants/presets.h PaperReferences: paper 002 sine/triangle
// +-1 um at 20 Hz, paper 000 triangle +-5 um at 40 Hz) of the given shapes, in their order;
// all of the stage's references if it tracks none of them.
std::vector<std::string> ReferencesOf(const std::string& preset,
                                      const std::vector<std::string>& shapes);

// The user's plant of the measured-data pipeline (reports/stage_measured.cc): the model its
// designs, checks and predictions use. Its designs are variants() with preset "measured".
// A robustness stage sweeps around `model`.
struct MeasuredRun {
  TransferFunction model;
  FrequencyResponseData response;  // on the N-bin grid, with its variance
  double noise_std = 0.0;          // output noise level; 0 if the inputs do not give it
  std::vector<std::string> references;
  std::string source;  // the input file
  double sample_rate_hz = 0.0;
  int period_samples = 0;
  std::string model_text, noise_method;  // where the model and the noise level come from
};

class ReportContext {
 public:
  ReportContext(ReportConfig config, std::string dir);

  const ReportConfig& config() const { return config_; }
  ReportConfig& mutable_config() { return config_; }
  const std::string& dir() const { return dir_; }
  Document& doc() { return doc_; }
  // Records `value` under `id` in results.json (ids are unique; "report/..." for the
  // report's own numbers) and returns a table cell showing it.
  Cell Value(const std::string& id, double value, int digits, const std::string& note = "");
  // A cell citing a value already in the results (e.g. from the verification set);
  // "n/a" if absent.
  Cell Cite(const std::string& id, int digits, const std::string& fallback_id = "") const;
  const ResultValue* Find(const std::string& id) const { return results_.Find(id); }
  ResultSet& results() { return results_; }
  nlohmann::json& bench() { return bench_; }
  std::vector<Figure>& figures() { return figures_; }
  std::vector<std::string>& unavailable() { return unavailable_; }
  std::vector<std::string>& failed_checks() { return failed_checks_; }
  // Missed sufficient conditions of loops proven stable (verify/verdict.h): not failures.
  std::vector<std::string>& inconclusive_checks() { return inconclusive_checks_; }
  std::vector<StageRun>& runs() { return runs_; }
  std::vector<VariantRun>& variants() { return variants_; }
  const StageRun* Run(const std::string& preset) const;
  std::optional<MeasuredRun>& measured() { return measured_; }

  // Writes a CSV into the report directory; returns its file name.
  std::string WriteCsvFile(const std::string& name, const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& columns,
                           const std::map<std::string, std::string>& metadata = {});
  // Frequency response: columns freq_hz, re, im, mag_db, phase_deg (unwrapped along f).
  std::string WriteResponseCsv(const std::string& name, const std::vector<double>& freq_hz,
                               const std::vector<std::complex<double>>& value);
  // Queues a figure and returns the reference a section shows.
  FigureRef AddFigure(Figure f, const std::string& caption);
  // A visible note in section s and in the outcome.
  void Unavailable(Section& s, const std::string& what);

  // Progress on stderr when enabled (a terminal): "[stage] message" with elapsed time.
  void Progress(const std::string& stage, const std::string& message);

 private:
  ReportConfig config_;
  std::string dir_;
  Document doc_;
  ResultSet results_;
  nlohmann::json bench_ = nlohmann::json::object();
  std::vector<Figure> figures_;
  std::vector<StageRun> runs_;
  std::vector<VariantRun> variants_;
  std::optional<MeasuredRun> measured_;
  std::vector<std::string> unavailable_, failed_checks_, inconclusive_checks_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Unwrapped phase in degrees of a sequence of complex values.
std::vector<double> UnwrappedPhaseDeg(const std::vector<std::complex<double>>& v);
std::vector<double> MagnitudeDb(const std::vector<std::complex<double>>& v);

// The stages, in order (reports/stage_*.cc). Each adds its sections, figures and results.
void StagePlant(ReportContext& ctx);
// The noise study of the verification set (reports/stage_noise.cc).
void StageNoise(ReportContext& ctx);
// odd-harmonic-rc against standard-rc (reports/stage_odd_harmonic.cc).
void StageOddHarmonic(ReportContext& ctx);
void StagePrintedNumbers(ReportContext& ctx);
void StageDesigns(ReportContext& ctx);
void StageStability(ReportContext& ctx);
void StageTracking(ReportContext& ctx);
void StageRobustness(ReportContext& ctx);
void StagePeriodMismatch(ReportContext& ctx);  // reports/stage_period_mismatch.cc
void StageCost(ReportContext& ctx);
void StageMeasuredData(ReportContext& ctx);
void StageReproducibility(ReportContext& ctx);
// Robustness of `designs` (each at the model's rate, distinct variants) around `model`, named
// model_name in the text (reports/stage_model_robustness.cc): ids
// report/data/<variant>/robust/{resonance,gain_delay}/...
void StageModelRobustness(ReportContext& ctx, const std::vector<ControllerDesign>& designs,
                          const TransferFunction& model, const std::string& model_name);

}  // namespace rcbench
