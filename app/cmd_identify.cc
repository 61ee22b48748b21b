// rcbench identify --data uy.csv --period-samples N [--discard P0] [--sample-rate-hz F]
//                  --out etfe.csv
// Periodic ETFE (plant/etfe.h) from columns u, y. The sample rate is --sample-rate-hz or
// the "# sample_rate_hz = F" metadata line of uy.csv; a "# period_samples" line must match
// --period-samples, and a stated rate the flag's.
// etfe.csv (plant/etfe_file.h): columns freq_hz, re, im, var, bin; metadata sample_rate_hz,
// sample_period_s, period_samples, periods, discard_periods.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"

namespace rcbench::cli {
namespace {

struct IdentifyOptions {
  std::string data, out;
  int period_samples = 0, discard = 0;
  double sample_rate_hz = 0.0;
};

void Run(const IdentifyOptions& o) {
  CheckOutputFile("--out", o.out, {{"--data", o.data}});
  if (o.period_samples < 2 || o.period_samples > 10000000)
    throw std::invalid_argument("--period-samples = " + std::to_string(o.period_samples) +
                                " outside [2, 10000000]");
  if (o.discard < 0) throw std::invalid_argument("--discard must be >= 0");
  const CsvTable t = ReadCsv(o.data, {"u", "y"});
  // Metadata the data states (rcbench excite writes both) must agree with the flags.
  if (const std::optional<long> m = MetadataInteger(t, "period_samples", 2, 10000000);
      m && *m != o.period_samples)
    throw InputError(o.data, t.metadata_lines.at("period_samples"), "period_samples",
                     "is " + std::to_string(*m) + ", but --period-samples is " +
                         std::to_string(o.period_samples) +
                         ": the data's period and the ETFE's must be the same");
  for (const char* c : {"u", "y"}) CheckColumnMagnitude(t, c, kMaxEtfeSampleMagnitude);
  const std::vector<double>& u = t.Column("u");
  const std::vector<double>& y = t.Column("y");
  const std::size_t n = o.period_samples;
  const int last_line = t.rows() > 0 ? t.row_lines.back() : t.header_line;
  if (t.rows() % n != 0)
    throw InputError(o.data, last_line, "rows",
                     std::to_string(t.rows()) + " data rows is not a whole number of periods of " +
                         std::to_string(n) + " samples");
  const int periods = static_cast<int>(t.rows() / n);
  if (periods - o.discard < 1)
    throw InputError(o.data, last_line, "rows",
                     std::to_string(periods) + " periods with --discard " +
                         std::to_string(o.discard) + " leaves none (need >= 1)");
  // Excitation check first (bins do not depend on the sample rate).
  EtfeOptions eo{
      .period_samples = o.period_samples, .sample_period_s = 1.0, .discard_periods = o.discard};
  FrequencyResponseData g;
  try {
    g = Etfe(u, y, eo);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.data, 0, "u", std::string("no excited bin: ") + e.what());
  }
  double fs = o.sample_rate_hz;
  const std::optional<double> meta = MetadataNumber(t, "sample_rate_hz", 1e-6, 1e12);
  if (fs == 0.0) {
    if (!meta)
      throw InputError(o.data, 1, "sample_rate_hz",
                       "sample rate unknown: give --sample-rate-hz F or a "
                       "'# sample_rate_hz = F' line before the header");
    fs = *meta;
  } else if (!(fs > 0.0) || !std::isfinite(fs)) {
    throw std::invalid_argument("--sample-rate-hz must be finite and > 0");
  } else if (meta && !(std::abs(*meta / fs - 1.0) <= kEtfeSamplePeriodRelTol)) {
    throw InputError(
        o.data, t.metadata_lines.at("sample_rate_hz"), "sample_rate_hz",
        "is " + FormatSignificant(*meta, 10) + " Hz, but --sample-rate-hz is " +
            FormatSignificant(fs, 10) +
            " Hz: a flag that states the rate must agree with the data's (or leave it out)");
  }
  g.sample_period_s = 1.0 / fs;
  for (std::size_t i = 0; i < g.size(); ++i) g.freq_hz[i] = g.bin[i] / (n * g.sample_period_s);
  WriteEtfeFile(o.out, g,
                {{"periods", std::to_string(periods - o.discard)},
                 {"discard_periods", std::to_string(o.discard)}});
  std::printf(
      "ETFE: %zu excited bins of N = %zu, P = %d periods averaged (%d discarded), "
      "fs = %g Hz%s; wrote %s\n",
      g.size(), n, periods - o.discard, o.discard, fs,
      periods - o.discard < 2 ? " (P = 1: variance unknown, written as 0)" : "", o.out.c_str());
}

}  // namespace

void RegisterIdentify(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  auto* cmd = app.add_subcommand("identify", "Periodic ETFE from u,y data (time-domain averaging)");
  cmd->add_option("--data", o->data, "uy.csv with columns u, y (whole periods)")->required();
  cmd->add_option("--period-samples", o->period_samples, "N samples per period, 2..10000000")
      ->required();
  cmd->add_option("--discard", o->discard,
                  "P0 leading transient periods to drop, >= 0, leaving >= 1 (default 0)");
  cmd->add_option("--sample-rate-hz", o->sample_rate_hz,
                  "sample rate (else the '# sample_rate_hz = F' line of the data file)")
      ->check(FiniteRange(kMinSampleRateHz, kMaxSampleRateHz));
  AddOutOption(cmd, o->out, "etfe.csv to write (freq_hz, re, im, var, bin)")->required();
  cmd->callback([o] { Run(*o); });
}

}  // namespace rcbench::cli
