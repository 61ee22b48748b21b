// rcbench fit (--etfe etfe.csv | --frf frf.csv [--frf-* options])
//             [--num-order m --den-order n --delay d|auto]
//             [--max-order N] [--max-freq-hz F] [--sample-rate-hz F] --out model.json
// Rational fit z^-d B/A (plant/rational_fit.h) of an ETFE file (plant/etfe_file.h) or a
// measured frequency response (plant/frf_file.h, any spacing); the sample rate from its
// metadata or --sample-rate-hz, which must agree if both are given.
// Orders not given are chosen by BIC, searched from 1 up until BIC stops improving (with no
// order flags the choice is FitRational's with default options); a warning on stderr when
// the search reached --max-order first. The delay is searched unless given (on the ETFE's
// M-bin grid: --delay < M, --max-delay <= (M-1)/2). Writes model.json (io/model_file.h)
// if the fit is finite and stable, else exits 1.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "app/cli_frf.h"
#include "app/commands.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/etfe_file.h"
#include "plant/frf_file.h"
#include "plant/rational_fit.h"

namespace rcbench::cli {
namespace {

struct FitCliOptions {
  std::string etfe, out, delay = "auto";
  // With no order or delay flags the options are FitRational's defaults (issue 26: the
  // report's measured-data pipeline calls it so and must make the same choice).
  int num_order = -1, den_order = -1, max_delay = RationalFitOptions{}.max_delay,
      max_order = RationalFitOptions{}.max_order;
  double max_freq_hz = 0.0, sample_rate_hz = 0.0;
  bool num_given = false, den_given = false, max_delay_given = false, max_order_given = false;
};

constexpr int kMaxGridlessDelay = 1000;  // RationalFitOptions' delays without a grid

// The option checks that need no file, then the file, then those that need its grid.
void Run(const FitCliOptions& o, const FrfCliOptions& frf) {
  const FrfReadOptions frf_read = FrfReadOptionsOf(frf);
  if (o.etfe.empty() == !frf.Given())
    throw std::invalid_argument("give exactly one of --etfe etfe.csv, --frf frf.csv");
  // The input file, named in messages.
  const std::string& input = frf.Given() ? frf.path : o.etfe;
  CheckOutputFile("--out", o.out, {{"--etfe", o.etfe}, {kFrfFlag, frf.path}});
  for (const auto& [flag, given, v] : {std::tuple{"--num-order", o.num_given, o.num_order},
                                       std::tuple{"--den-order", o.den_given, o.den_order}})
    if (given && (v < 0 || v > kMaxFitOrder))
      throw std::invalid_argument(std::string(flag) + " must be in [0, " +
                                  std::to_string(kMaxFitOrder) + "], got " + std::to_string(v));
  if (o.max_order_given && (o.max_order < 1 || o.max_order > kMaxFitOrder))
    throw std::invalid_argument("--max-order must be in [1, " + std::to_string(kMaxFitOrder) +
                                "], got " + std::to_string(o.max_order));
  if (o.max_order_given && o.den_given)
    throw std::invalid_argument("--max-order bounds the order search; with --den-order " +
                                std::to_string(o.den_order) + " there is none");
  if (!(o.max_freq_hz >= 0.0 && std::isfinite(o.max_freq_hz)))
    throw std::invalid_argument(
        "--max-freq-hz must be 0 (every point) or a finite frequency > 0, "
        "got " +
        FormatForMessage(o.max_freq_hz));
  std::optional<long> delay;
  if (o.delay != "auto") {
    std::size_t used = 0;
    long d = -1;
    try {
      d = std::stol(o.delay, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (o.delay.empty() || !(std::isdigit(o.delay[0]) || o.delay[0] == '-') ||
        used != o.delay.size())
      throw std::invalid_argument("--delay must be auto or a whole number of samples, got '" +
                                  o.delay + "'");
    delay = d;
    if (o.max_delay_given)
      throw std::invalid_argument(
          "--max-delay bounds the delay search (--delay auto); with --delay " + o.delay +
          " there is none");
  }
  EtfeReadOptions ro;
  if (o.sample_rate_hz > 0.0) {
    ro.sample_period_s = 1.0 / o.sample_rate_hz;
    ro.sample_period_origin = "--sample-rate-hz " + FormatForMessage(o.sample_rate_hz);
  } else {
    ro.sample_period_origin = "--sample-rate-hz F";
  }
  const FrequencyResponseData g =
      frf.Given() ? ReadFrfFile(frf.path, frf_read) : ReadEtfeFile(o.etfe, ro);
  // On the ETFE's M-bin grid z^-M = 1: a delay is defined modulo M, and one beyond M/2 is
  // the lead M - d (docs/identification.md).
  const int m = g.period_samples;
  const std::string grid =
      m > 0 ? " (below the ETFE's period M = " + std::to_string(m) + ": z^-M = 1 on its grid)" : "";
  const long delay_hi = m > 0 ? m - 1 : kMaxGridlessDelay;
  if (delay && (*delay < 0 || *delay > delay_hi))
    throw std::invalid_argument("--delay must be auto or in [0, " + std::to_string(delay_hi) + "]" +
                                grid + ", got " + o.delay);
  const int search_hi = m > 0 ? MaxSearchDelay(m) : kMaxGridlessDelay;
  if (o.max_delay_given && (o.max_delay < 0 || o.max_delay > search_hi))
    throw std::invalid_argument("--max-delay must be in [0, " + std::to_string(search_hi) + "]" +
                                (m > 0
                                     ? " (below half the ETFE's period M = " + std::to_string(m) +
                                           ": on its grid z^-M = 1, so a delay d is the lead M - d)"
                                     : std::string()) +
                                ", got " + std::to_string(o.max_delay));
  const double nyquist = 0.5 / g.sample_period_s;
  if (o.max_freq_hz != 0.0 && !(o.max_freq_hz >= g.freq_hz.front() && o.max_freq_hz <= nyquist))
    throw std::invalid_argument(
        "--max-freq-hz must be 0 (every point) or in [" + FormatForMessage(g.freq_hz.front()) +
        ", " + FormatForMessage(nyquist) + "] Hz (" + input +
        "'s first point to its Nyquist frequency), got " + FormatForMessage(o.max_freq_hz));
  RationalFitOptions fo;
  fo.num_order = o.num_order;
  fo.den_order = o.den_order;
  fo.max_freq_hz = o.max_freq_hz;
  fo.max_delay = o.max_delay_given ? o.max_delay : std::min(o.max_delay, search_hi);
  if (delay) fo.delay = static_cast<int>(*delay);
  if (o.max_order_given)
    fo.max_order = o.max_order;
  else if (o.den_order < 0 && o.num_order >= 0)
    fo.max_order = std::max(1, std::min(kMaxFitOrder, o.num_order + 2));
  if (o.den_order >= 0) {
    // Re and Im of each point: 2K residuals for m + 1 + n parameters.
    const int mm = o.num_order >= 0 ? o.num_order : o.den_order;
    std::size_t k = 0;
    for (double f : g.freq_hz) k += o.max_freq_hz == 0.0 || f <= o.max_freq_hz;
    if (2 * static_cast<long>(k) < mm + 1 + o.den_order + 1)
      throw std::invalid_argument(
          "orders " + std::to_string(mm) + "/" + std::to_string(o.den_order) + " need at least " +
          std::to_string((mm + o.den_order + 3) / 2) + " points, " + input + " has " +
          std::to_string(k) +
          (o.max_freq_hz > 0.0 ? " up to --max-freq-hz " + FormatForMessage(o.max_freq_hz)
                               : std::string()) +
          " (lower --num-order/--den-order" +
          (o.max_freq_hz > 0.0 ? " or raise --max-freq-hz" : "") + ")");
  }
  RationalFitResult r;
  try {
    r = FitRational(g, fo);
  } catch (const std::invalid_argument& e) {
    throw InputError(input, 0, "", e.what());
  }
  std::printf(
      "fit: orders %d/%d, delay %d, %s, cost %.6g -> %.6g (%d LM iterations), fit %.4f %%\n",
      r.num_order, r.den_order, r.delay, r.termination.c_str(), r.initial_cost, r.final_cost,
      r.iterations, r.fit_percent);
  std::printf("     %s\n", r.message.c_str());
  if (r.order_cap_reached) std::fprintf(stderr, "warning: %s\n", r.order_cap_warning.c_str());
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
  cmd->add_option("--etfe", o->etfe, "etfe.csv (freq_hz, re, im, var); or --frf");
  CLI::Option* num =
      cmd->add_option("--num-order", o->num_order, "m, numerator order (default: = den order)");
  CLI::Option* den =
      cmd->add_option("--den-order", o->den_order, "n, denominator order (default: chosen by BIC)");
  CLI::Option* max_order =
      cmd->add_option("--max-order", o->max_order,
                      "upper end of the order search (default " + std::to_string(kMaxFitOrder) +
                          "; it stops earlier once BIC has not improved for " +
                          std::to_string(kOrderSearchPatience) + " orders)");
  cmd->add_option("--delay", o->delay, "d samples, or auto (searched over 0..--max-delay)");
  CLI::Option* max_delay = cmd->add_option(
      "--max-delay", o->max_delay, "upper end of the delay search (default 10, at most (M-1)/2)");
  cmd->add_option("--max-freq-hz", o->max_freq_hz, "fit only points up to this frequency");
  cmd->add_option("--sample-rate-hz", o->sample_rate_hz, "sample rate (else the etfe.csv metadata)")
      ->check(FiniteRange(kMinSampleRateHz, kMaxSampleRateHz));
  AddOutOption(cmd, o->out, "model.json to write")->required();
  const std::shared_ptr<FrfCliOptions> frf = AddFrfOptions(cmd);
  cmd->callback([o, frf, num, den, max_delay, max_order] {
    o->num_given = num->count() > 0;
    o->den_given = den->count() > 0;
    o->max_delay_given = max_delay->count() > 0;
    o->max_order_given = max_order->count() > 0;
    Run(*o, *frf);
  });
}

}  // namespace rcbench::cli
