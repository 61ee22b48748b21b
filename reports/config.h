// What `rcbench report` runs: the built-in defaults (both papers, all five variants,
// sine and triangle), optionally overridden by a TOML scenario file
// (reports/example-config.toml documents every key) and by command-line flags.
//   ReportConfig c = LoadReportConfig("scenario.toml");   // throws InputError on bad keys
//   c.seed = 7;
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plant/frf_file.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "verify/claims.h"

namespace rcbench {

// The tracking metrics are taken over the last 5 periods (MetricOptions::metric_periods), so
// a run needs at least that many.
inline constexpr int kMinTrackingPeriods = 5;

struct ReportConfig {
  // Seeds the report's own identification experiments (stage 1). The designs come from the
  // presets' identification (fixed seed), and tracking and the verification set use fixed
  // noise seeds, so that results.json stays comparable with verify/gates.toml.
  std::uint64_t seed = 1;
  // Which stages and controllers to run: all of them by default.
  std::vector<std::string> presets = PlantPresetNames();
  std::vector<std::string> variants = VariantNames();
  // Reference shapes for the paper-002 stage ("sine", "triangle"); the paper-000 stage always
  // runs its Table I triangle.
  std::vector<std::string> references{"sine", "triangle"};

  // Identification experiment (periodic excitation, period averaging).
  double ident_noise_std_um = 0.005;  // sensor noise during identification, [0, 1]
  int ident_periods = 8;              // averaged periods P, [1, 1000]
  int ident_discard_periods = -1;     // transient periods P0 discarded, [0, 10000]; -1 = auto
  double ident_amplitude_v = 1.0;     // excitation amplitude, [1e-6, 100] V

  // Closed-loop tracking simulation: the report's own runs and the verification set's. The
  // default is `rcbench verify --all`'s, which verify/gates.toml was made from: with another
  // count the verification ids are not those numbers, and the gates may fail.
  int tracking_periods = DefaultResultsOptions{}.periods;  // [kMinTrackingPeriods, 10000]

  // Robustness sweep (resonance frequency x damping grid per variant).
  bool sweep = true;
  int sweep_points = 9;  // grid points per axis, [2, 15]; 9 x 9 resolves the stability boundary

  // Per-sample cost measurement (timings go to bench.json, never to results.json).
  bool bench = true;
  double bench_budget_ms = 200.0;  // total time spent timing, [10, 10000]

  bool png = true;  // also render PNG next to each SVG

  // Also compute the verification set (verify/claims.h ComputeDefaultResults: both stages,
  // both noise conditions, the papers' claims) into results.json, so `rcbench gate` can gate
  // on the report. Off: the tables show the report's own simulations only (faster).
  bool verification = true;

  // The user's plant (reports/stage_measured*.cc): u,y data (--data: columns u, y, whole
  // periods), an ETFE (--etfe, plant/etfe_file.h) or a model (--model, io/model_file.h; with
  // --data or --etfe it replaces the fit). Rate and N come from the inputs' metadata when
  // they state them; a value set here must then agree; 0 = from the inputs.
  std::string data_csv, data_etfe, data_model;
  // Or a measured frequency response (--frf, plant/frf_file.h: any spacing, interpolated onto
  // the N-bin grid; N from data_period_samples) read with these column and unit options.
  std::string data_frf;
  FrfReadOptions data_frf_read;
  int data_period_samples = 0;
  double data_sample_rate_hz = 0.0;
  // Leading periods of data_csv dropped as transient (--discard), [0, P - 2] for a file of
  // P whole periods (checked when it is read); 0, as `rcbench identify --discard`'s default.
  int data_discard_periods = 0;
  // References of the predicted tracking (verify/reference.h text); empty = a sine and a
  // triangle of 1 um at fs/N.
  std::vector<std::string> data_references;
  bool has_measured() const {
    return !data_csv.empty() || !data_etfe.empty() || !data_frf.empty() || !data_model.empty();
  }

  bool progress = false;  // progress lines on stderr (set when stderr is a terminal)
};

// Parses TOML text; `file` names the source in errors. Unknown keys, wrong types,
// out-of-range values and a name repeated in presets, variants or references throw
// InputError (file, line, key, allowed range or the repeated name). Keys absent from the
// file keep `base`'s values.
ReportConfig ParseReportConfig(const std::string& text, const std::string& file,
                               ReportConfig base = {});
ReportConfig LoadReportConfig(const std::string& path, ReportConfig base = {});
// Throws std::invalid_argument naming the first field out of range.
void ValidateReportConfig(const ReportConfig& c);

}  // namespace rcbench
