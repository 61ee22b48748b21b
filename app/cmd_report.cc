// rcbench report [--out DIR] [--config FILE] [--seed S]
//                [--data uy.csv | --etfe etfe.csv] [--model model.json]
//                [--period-samples N] [--sample-rate-hz F] [--discard K] [--reference TEXT]...
// The main job: the whole comparison on the built-in defaults (docs/report.md).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "app/cli_frf.h"
#include "app/commands.h"
#include "io/atomic_file.h"
#include "plant/uy_file.h"
#include "reports/report.h"
#include "variants/controller.h"

namespace rcbench::cli {

void RegisterReport(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "Run the whole comparison and write the report");
  struct Args {
    std::string out = "rcbench-report";
    std::string config;
    std::optional<long long> seed;  // signed, so that -1 is refused rather than wrapped
    std::string data, etfe, model;
    std::vector<std::string> references;
    int period_samples = 0;
    int discard = 0;
    double sample_rate_hz = 0.0;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--out", a->out, "report directory (replaced atomically)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) -> std::string { return v.empty() ? "must name a directory" : ""; },
          "DIR"));
  const CLI::Validator named_file(
      [](std::string& v) -> std::string { return v.empty() ? "must name a file, got ''" : ""; },
      "");
  cmd->add_option("--config", a->config, "TOML scenario file (see reports/example-config.toml)")
      ->check(named_file);
  cmd->add_option("--seed", a->seed,
                  "seed of the report's identification experiments (overrides the config; "
                  "designs, tracking and the verification set use fixed seeds)")
      ->check(CLI::Range(0LL, 1LL << 62));
  // The ranges ValidateReportConfig enforces for --data, checked here as flags (its
  // message said "report config:", and the help said [1e-06, 1e+12]).
  constexpr double kMaxDataRateHz = 1e9;
  auto* data = cmd->add_option("--data", a->data,
                               "the user's plant: measured u,y CSV (whole periods); runs the "
                               "comparison on it (docs/measured.md)")
                   ->check(named_file);
  auto* etfe =
      cmd->add_option("--etfe", a->etfe, "the user's plant: an ETFE file (rcbench identify)")
          ->check(named_file);
  cmd->add_option("--model", a->model,
                  "the user's plant: a model.json (alone, or replacing the fit of "
                  "--data or --etfe)")
      ->check(named_file);
  data->excludes(etfe);
  auto* period = cmd->add_option("--period-samples", a->period_samples,
                                 "samples per period N (default: the inputs' metadata, which "
                                 "it must then agree with)")
                     ->check(CLI::Range(4, kMaxPeriodSamples));
  cmd->add_option("--discard", a->discard,
                  "with --data: leading transient periods to drop, leaving at least " +
                      std::to_string(kMinUyPeriods) +
                      " whole periods (default 0, as rcbench identify)")
      ->check(CLI::NonNegativeNumber)
      ->needs(data);
  auto* rate = cmd->add_option("--sample-rate-hz", a->sample_rate_hz,
                               "sample rate (Hz; default: the inputs' metadata, which it must "
                               "then agree with)")
                   ->check(FiniteRange(kMinSampleRateHz, kMaxDataRateHz));
  auto* refs = cmd->add_option("--reference", a->references,
                               "reference of the predicted tracking, repeatable (e.g. "
                               "sine:120Hz:1um; default a sine and a triangle of 1 um at fs/N)");
  cmd->add_flag("--quiet", a->quiet, "no progress display");
  // Last: it takes the --sample-rate-hz above.
  const std::shared_ptr<FrfCliOptions> frf = AddFrfOptions(cmd);
  cmd->callback([a, frf, period, rate, refs] {
    CheckOutputDirectory("--out", a->out,
                         {{"--config", a->config},
                          {"--data", a->data},
                          {"--etfe", a->etfe},
                          {kFrfFlag, frf->path},
                          {"--model", a->model}});
    if (!a->data.empty() + !a->etfe.empty() + frf->Given() > 1)
      throw std::invalid_argument(
          "give at most one of --data, --etfe, --frf (with --model or not)");
    const FrfReadOptions frf_read = FrfReadOptionsOf(*frf);  // refuses --frf-* without --frf
    ReportOptions o;
    o.out_dir = a->out;
    if (!a->config.empty()) o.config = LoadReportConfig(a->config);
    if (a->seed) o.config.seed = static_cast<std::uint64_t>(*a->seed);
    const bool plant = !a->data.empty() || !a->etfe.empty() || frf->Given() || !a->model.empty();
    for (const auto& [given, name] : {std::pair{period->count() > 0, "--period-samples"},
                                      {rate->count() > 0, "--sample-rate-hz"},
                                      {refs->count() > 0, "--reference"}})
      if (given && !plant)
        throw std::invalid_argument(
            std::string(name) +
            " describes the user's plant: give --data, --etfe, --frf or --model");
    if (plant) {
      o.config.data_csv = a->data;
      o.config.data_etfe = a->etfe;
      o.config.data_model = a->model;
      o.config.data_frf = frf->path;
      o.config.data_frf_read = frf_read;
      o.config.data_period_samples = a->period_samples;
      o.config.data_discard_periods = a->discard;
      o.config.data_sample_rate_hz = a->sample_rate_hz;
      o.config.data_references = a->references;
    }
    o.config.progress = !a->quiet && ::isatty(2);
    const ReportOutcome r = RunReport(o);
    std::printf("wrote %s/index.html (%d figures, %d tables), summary.md, results.json\n",
                r.out_dir.c_str(), r.figures, r.tables);
    for (const auto& u : r.unavailable)
      std::printf("  not available in this build: %s\n", u.c_str());
    for (const auto& f : r.failed_checks) std::printf("  check failed: %s\n", f.c_str());
  });
}

}  // namespace rcbench::cli
