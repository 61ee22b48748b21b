// rcbench identify --data uy.csv --period-samples N [--discard P0] [--sample-rate-hz F]
//                  --out etfe.csv
// Periodic ETFE (plant/etfe.h) from columns u, y. The sample rate is --sample-rate-hz or
// the "# sample_rate_hz = F" metadata line of uy.csv; a "# period_samples" line must match
// --period-samples, and a stated rate the flag's; at least kMinUyPeriods periods remain after
// --discard (plant/uy_file.h, the reader report --data shares).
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
#include "plant/uy_file.h"

namespace rcbench::cli {
namespace {

struct IdentifyOptions {
  std::string data, out;
  int period_samples = 0, discard = 0;
  double sample_rate_hz = 0.0;
};

void Run(const IdentifyOptions& o) {
  CheckOutputFile("--out", o.out, {{"--data", o.data}});
  const UyRecord rec = ReadUyFile(o.data, {.period_samples = o.period_samples,
                                           .discard_periods = o.discard,
                                           .sample_rate_hz = o.sample_rate_hz});
  const std::vector<double>& u = rec.u;
  const std::vector<double>& y = rec.y;
  const std::size_t n = o.period_samples;
  const int periods = rec.periods;
  // Excitation check first (bins do not depend on the sample rate).
  EtfeOptions eo{
      .period_samples = o.period_samples, .sample_period_s = 1.0, .discard_periods = o.discard};
  FrequencyResponseData g;
  try {
    g = Etfe(u, y, eo);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.data, 0, "u", std::string("no excited bin: ") + e.what());
  }
  const double fs = rec.sample_rate_hz;
  g.sample_period_s = 1.0 / fs;
  for (std::size_t i = 0; i < g.size(); ++i) g.freq_hz[i] = g.bin[i] / (n * g.sample_period_s);
  WriteEtfeFile(o.out, g,
                {{"periods", std::to_string(periods - o.discard)},
                 {"discard_periods", std::to_string(o.discard)}});
  std::printf(
      "ETFE: %zu excited bins of N = %zu, P = %d periods averaged (%d discarded), "
      "fs = %g Hz; wrote %s\n",
      g.size(), n, periods - o.discard, o.discard, fs, o.out.c_str());
}

}  // namespace

void RegisterIdentify(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  auto* cmd = app.add_subcommand("identify", "Periodic ETFE from u,y data (time-domain averaging)");
  cmd->add_option("--data", o->data, "uy.csv with columns u, y (whole periods)")->required();
  cmd->add_option("--period-samples", o->period_samples, "N samples per period, 2..10000000")
      ->required();
  cmd->add_option("--discard", o->discard,
                  "P0 leading transient periods to drop, >= 0, leaving >= " +
                      std::to_string(kMinUyPeriods) + " (default 0)");
  cmd->add_option("--sample-rate-hz", o->sample_rate_hz,
                  "sample rate (else the '# sample_rate_hz = F' line of the data file)")
      ->check(FiniteRange(kMinSampleRateHz, kMaxSampleRateHz));
  AddOutOption(cmd, o->out, "etfe.csv to write (freq_hz, re, im, var, bin)")->required();
  cmd->callback([o] { Run(*o); });
}

}  // namespace rcbench::cli
