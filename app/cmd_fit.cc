// rcbench fit --etfe etfe.csv [--num-order m --den-order n --delay d|auto]
//             [--max-freq-hz F] [--sample-rate-hz F] --out model.json
// Rational fit z^-d B/A (plant/rational_fit.h) of an ETFE file (columns freq_hz, re, im,
// var; sample rate from the flag, else "# sample_rate_hz" or "# sample_period_s" metadata).
// Orders not given are chosen by BIC; the delay is searched unless given. Writes
// model.json (io/model_file.h) if the fit is finite and stable, else exits 1.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/rational_fit.h"

namespace rcbench::cli {
namespace {

struct FitCliOptions {
  std::string etfe, out, delay = "auto";
  int num_order = -1, den_order = -1, max_delay = 10;
  double max_freq_hz = 0.0, sample_rate_hz = 0.0;
};

FrequencyResponseData ReadEtfe(const std::string& path, double sample_rate_hz) {
  const CsvTable t = ReadCsv(path, {"freq_hz", "re", "im", "var"});
  double ts = 0.0;
  if (sample_rate_hz > 0.0) {
    ts = 1.0 / sample_rate_hz;
  } else if (const auto fs = MetadataNumber(t, "sample_rate_hz", 1e-6, 1e12)) {
    ts = 1.0 / *fs;
  } else if (const auto tsm = MetadataNumber(t, "sample_period_s", 1e-12, 1e6)) {
    ts = *tsm;
  } else {
    throw InputError(path, 1, "sample_rate_hz",
                     "sample rate unknown: give --sample-rate-hz F or a "
                     "'# sample_rate_hz = F' line before the header");
  }
  FrequencyResponseData g;
  g.sample_period_s = ts;
  if (const auto m = MetadataInteger(t, "period_samples", 2, 10000000))
    g.period_samples = static_cast<int>(*m);
  const auto& f = t.Column("freq_hz");
  const auto& re = t.Column("re");
  const auto& im = t.Column("im");
  const auto& var = t.Column("var");
  const double nyquist = 0.5 / ts;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const int line = t.row_lines[i];  // past comments and blank lines between rows
    if (!(f[i] >= 0.0 && f[i] <= nyquist * (1.0 + 1e-12)))
      throw InputError(path, line, "freq_hz",
                       "must be in [0, " + std::to_string(nyquist) + "] Hz (Nyquist)");
    if (i > 0 && !(f[i] > f[i - 1]))
      throw InputError(path, line, "freq_hz", "must be strictly ascending");
    if (!(var[i] >= 0.0)) throw InputError(path, line, "var", "must be >= 0");
    g.freq_hz.push_back(f[i]);
    g.value.emplace_back(re[i], im[i]);
    g.variance.push_back(var[i]);
    if (g.period_samples > 0)
      g.bin.push_back(static_cast<int>(std::lround(f[i] * g.period_samples * ts)));
  }
  return g;
}

void Run(const FitCliOptions& o) {
  CheckOutputFile("--out", o.out, {{"--etfe", o.etfe}});
  if (o.sample_rate_hz < 0.0) throw std::invalid_argument("--sample-rate-hz must be > 0");
  const FrequencyResponseData g = ReadEtfe(o.etfe, o.sample_rate_hz);
  if (o.max_freq_hz != 0.0 && !(o.max_freq_hz >= g.freq_hz.front()))
    throw std::invalid_argument("--max-freq-hz " + std::to_string(o.max_freq_hz) +
                                " keeps no point of " + o.etfe + " (its first is at " +
                                std::to_string(g.freq_hz.front()) +
                                " Hz); allowed 0 (all) or >= " + std::to_string(g.freq_hz.front()));
  RationalFitOptions fo;
  fo.num_order = o.num_order;
  fo.den_order = o.den_order;
  fo.max_freq_hz = o.max_freq_hz;
  fo.max_delay = o.max_delay;
  if (o.delay != "auto") {
    std::size_t used = 0;
    int d = -1;
    try {
      d = std::stoi(o.delay, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != o.delay.size() || d < 0 || d > 1000)
      throw std::invalid_argument("--delay '" + o.delay + "' (allowed: auto or 0..1000)");
    fo.delay = d;
  }
  if (o.den_order < 0 && o.num_order >= 0)
    fo.max_order = std::max(1, std::min(20, o.num_order + 2));
  RationalFitResult r;
  try {
    r = FitRational(g, fo);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.etfe, 0, "", e.what());
  }
  std::printf(
      "fit: orders %d/%d, delay %d, %s, cost %.6g -> %.6g (%d LM iterations), fit %.4f %%\n",
      r.num_order, r.den_order, r.delay, r.termination.c_str(), r.initial_cost, r.final_cost,
      r.iterations, r.fit_percent);
  std::printf("     %s\n", r.message.c_str());
  for (const Complex& p : r.poles)
    std::printf("     pole %.9f%+.9fj  |z| = %.9f\n", p.real(), p.imag(), std::abs(p));
  if (!r.success)
    throw std::runtime_error("the fit did not give a finite stable model; " + o.out +
                             " not written");
  WriteModelFile(o.out, r.model);
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void RegisterFit(CLI::App& app) {
  auto o = std::make_shared<FitCliOptions>();
  auto* cmd = app.add_subcommand("fit", "Fit z^-d B/A to an ETFE (Levy/SK + Ceres LM)");
  cmd->add_option("--etfe", o->etfe, "etfe.csv (freq_hz, re, im, var)")->required();
  cmd->add_option("--num-order", o->num_order, "m, numerator order (default: = den order)");
  cmd->add_option("--den-order", o->den_order, "n, denominator order (default: chosen by BIC)");
  cmd->add_option("--delay", o->delay, "d samples, or auto (searched over 0..--max-delay)");
  cmd->add_option("--max-delay", o->max_delay, "upper end of the delay search (default 10)");
  cmd->add_option("--max-freq-hz", o->max_freq_hz, "fit only points up to this frequency");
  cmd->add_option("--sample-rate-hz", o->sample_rate_hz, "sample rate (else the etfe.csv metadata)")
      ->check(FiniteRange(kMinSampleRateHz, kMaxSampleRateHz));
  AddOutOption(cmd, o->out, "model.json to write")->required();
  cmd->callback([o] { Run(*o); });
}

}  // namespace rcbench::cli
