// The configuration section (the measured-data pipeline is reports/stage_measured*.cc).
#include <algorithm>
#include <cmath>

#include "io/csv.h"
#include "io/input_error.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"
#include "plant/rational_fit.h"
#include "reports/context.h"
#include "reports/util.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "verify/stability.h"

namespace rcbench {

void StageReproducibility(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("method", "Configuration and reproducibility");
  const ReportConfig& c = ctx.config();
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (const auto& x : v) r += (r.empty() ? "" : ", ") + x;
    return r;
  };
  Table t{"tab-config",
          "The configuration of this run (reports/example-config.toml documents each key).",
          {"key", "value"},
          {},
          ""};
  auto row = [&](const std::string& k, const std::string& v) {
    t.rows.push_back({TextCell(k), TextCell(v)});
  };
  auto num = [&](const std::string& k, double v) {
    t.rows.push_back({TextCell(k), NumberCell(v, 10)});
  };
  row("seed", std::to_string(c.seed));  // exact: a double prints 12345678901 as 1.23456789e+10
  if (const auto& m = ctx.measured()) {
    // The user's plant: what ran, not the preset settings it did not use.
    row("variants", join(c.variants));
    for (const auto& [key, file] : {std::pair{"data", c.data_csv},
                                    {"etfe", c.data_etfe},
                                    {"frf", c.data_frf},
                                    {"model", c.data_model}})
      if (!file.empty()) row(key, file);
    if (!c.data_csv.empty()) num("discard_periods", c.data_discard_periods);
    num("sample_rate_hz", m->sample_rate_hz);
    num("period_samples", m->period_samples);
    row("model used", m->model_text);
    row("noise level", m->noise_std > 0
                           ? FormatNumber(m->noise_std, 4) + " (" + m->noise_method + ")"
                           : m->noise_method);
    row("references", join(m->references));
    num("tracking.periods", c.tracking_periods);
    row("bench", c.bench ? "enabled, " + FormatNumber(c.bench_budget_ms, 4) + " ms" : "disabled");
    s.tables.push_back(std::move(t));
    s.paragraphs.push_back(
        "Every number in the tables is in results.json under the id shown in the page's "
        "data-result-id attributes (report/data/... for the user's plant); the same inputs and "
        "seed give a byte-identical results.json. The designs are in designs/. Each figure's "
        "gnuplot script (.gp) and CSV data are beside it: run `gnuplot NAME.gp` in the report "
        "directory to re-render.");
    return;
  }
  row("presets", join(c.presets));
  row("variants", join(c.variants));
  row("references", join(c.references));
  num("identification.noise_std_um", c.ident_noise_std_um);
  num("identification.periods", c.ident_periods);
  row("identification.discard_periods",
      c.ident_discard_periods < 0 ? "automatic" : std::to_string(c.ident_discard_periods));
  num("identification.amplitude_v", c.ident_amplitude_v);
  num("tracking.periods", c.tracking_periods);
  row("verification", c.verification ? "computed (verify/claims.h)" : "off");
  row("sweep",
      c.sweep ? "enabled, " + std::to_string(c.sweep_points) + " points per axis" : "disabled");
  row("bench", c.bench ? "enabled, " + FormatNumber(c.bench_budget_ms, 4) + " ms" : "disabled");
  s.tables.push_back(std::move(t));
  s.paragraphs.push_back(
      "Every number in the tables is in results.json under the id shown in the page's "
      "data-result-id attributes; the same seed and configuration give a byte-identical "
      "results.json. The verification set (ids without the report/ prefix) is the one "
      "`rcbench verify --all` computes, so `rcbench gate --results results.json --gates "
      "verify/gates.toml` gates on this report. Each figure's gnuplot script (.gp) and CSV data "
      "are beside it: run `gnuplot NAME.gp` in the report directory to re-render.");
}

}  // namespace rcbench
