// The measured-data pipeline's input: --data, --etfe, --model, with the rate and N taken
// from the files and checked against the flags.
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/csv.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"
#include "plant/frf_file.h"
#include "reports/document.h"
#include "reports/stage_measured.h"

namespace rcbench {
namespace {

// The largest plausible rate (the CLI's --sample-rate-hz range).
constexpr double kMaxMeasuredRateHz = 1e9;

bool SameRate(double a_hz, double b_hz) {
  return std::abs(a_hz / b_hz - 1.0) <= kEtfeSamplePeriodRelTol;
}

std::string Rate(double hz) { return FormatNumber(hz, 10) + " Hz"; }

// The rate a CSV states (sample_rate_hz or sample_period_s), 0 if none, and its line and key.
struct StatedRate {
  double hz = 0.0;
  int line = 0;
  std::string key;
};
StatedRate CsvRate(const CsvTable& t) {
  StatedRate r;
  if (const auto fs = MetadataNumber(t, "sample_rate_hz", 1e-6, kMaxMeasuredRateHz)) {
    r = {*fs, t.metadata_lines.at("sample_rate_hz"), "sample_rate_hz"};
  } else if (const auto ts = MetadataNumber(t, "sample_period_s", 1.0 / kMaxMeasuredRateHz, 1e6)) {
    r = {1.0 / *ts, t.metadata_lines.at("sample_period_s"), "sample_period_s"};
  }
  return r;
}

// The 1-based line of the first `"key"` in a JSON file (0 if not found), for messages.
int JsonKeyLine(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find("\"" + key + "\"") != std::string::npos) return n;
  return 0;
}

// Agrees `rate` (from `file`, `line`, `key`) with what is already known, else sets it.
void AgreeRate(MeasuredInput& in, std::string& rate_origin, double hz, const std::string& file,
               int line, const std::string& key) {
  if (in.sample_rate_hz == 0.0) {
    in.sample_rate_hz = hz;
    rate_origin = file + " (" + key + ")";
    return;
  }
  if (!SameRate(hz, in.sample_rate_hz))
    throw InputError(file, line, key,
                     "states " + Rate(hz) + ", but " + rate_origin + " gives " +
                         Rate(in.sample_rate_hz) + ": the inputs must be at one sample rate");
}

void AgreePeriod(MeasuredInput& in, std::string& n_origin, long n, const std::string& file,
                 int line, const std::string& key) {
  if (in.period_samples == 0) {
    in.period_samples = static_cast<int>(n);
    n_origin = file + " (" + key + ")";
    return;
  }
  if (n != in.period_samples)
    throw InputError(file, line, key,
                     "is " + std::to_string(n) + ", but " + n_origin + " gives " +
                         std::to_string(in.period_samples) + ": the inputs must have one period N");
}

}  // namespace

double MeasuredNoiseStd(const std::vector<double>& y, int period_samples) {
  const std::size_t n = static_cast<std::size_t>(period_samples);
  if (period_samples < 1 || y.size() % n != 0 || y.size() / n < 2)
    throw std::invalid_argument("the noise estimate needs at least 2 whole periods of " +
                                std::to_string(period_samples) + " samples, got " +
                                std::to_string(y.size()) + " samples");
  const std::size_t p = y.size() / n;
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    double mean = 0.0;
    for (std::size_t i = 0; i < p; ++i) mean += y[i * n + k];
    mean /= static_cast<double>(p);
    for (std::size_t i = 0; i < p; ++i) ss += (y[i * n + k] - mean) * (y[i * n + k] - mean);
  }
  return std::sqrt(ss / (static_cast<double>(n) * static_cast<double>(p - 1)));
}

std::vector<std::string> DefaultMeasuredReferences(double sample_rate_hz, int period_samples) {
  const std::string f = FormatNumber(sample_rate_hz / period_samples, 10) + "Hz";
  return {"sine:" + f + ":1um", "triangle:" + f + ":1um"};
}

MeasuredInput LoadMeasuredInput(const ReportConfig& cfg) {
  MeasuredInput in;
  std::string rate_origin, n_origin;
  if (cfg.data_sample_rate_hz > 0) {
    in.sample_rate_hz = cfg.data_sample_rate_hz;
    rate_origin = "--sample-rate-hz";
  }
  if (cfg.data_period_samples > 0) {
    in.period_samples = cfg.data_period_samples;
    n_origin = "--period-samples";
  }
  // The model first: its sample period is part of it.
  if (!cfg.data_model.empty()) {
    TransferFunction g = ReadModelFile(cfg.data_model);
    if (g.delay < 1)
      throw InputError(cfg.data_model, JsonKeyLine(cfg.data_model, "delay"), "delay",
                       "is " + std::to_string(g.delay) +
                           "; a plant model needs at least one sample (no feedthrough)");
    AgreeRate(in, rate_origin, 1.0 / g.sample_period_s, cfg.data_model,
              JsonKeyLine(cfg.data_model, "sample_period_s"), "sample_period_s");
    in.model = std::move(g);
  }
  if (!cfg.data_csv.empty()) {
    const CsvTable t = ReadCsv(cfg.data_csv, {"u", "y"});
    if (const StatedRate r = CsvRate(t); r.hz > 0)
      AgreeRate(in, rate_origin, r.hz, cfg.data_csv, r.line, r.key);
    if (const auto m = MetadataInteger(t, "period_samples", 4, kMaxPeriodSamples))
      AgreePeriod(in, n_origin, *m, cfg.data_csv, t.metadata_lines.at("period_samples"),
                  "period_samples");
    if (in.sample_rate_hz == 0.0)
      throw InputError(cfg.data_csv, 1, "sample_rate_hz",
                       "is not stated (metadata '# sample_rate_hz = F' or '# sample_period_s = "
                       "Ts'): give --sample-rate-hz in (0, 1e9]");
    if (in.period_samples == 0)
      throw InputError(cfg.data_csv, 1, "period_samples",
                       "is not stated (metadata '# period_samples = N'): give --period-samples "
                       "in [4, " +
                           std::to_string(kMaxPeriodSamples) + "]");
    const std::size_t n = static_cast<std::size_t>(in.period_samples);
    if (t.rows() % n != 0 || t.rows() < kMinMeasuredPeriods * n)
      throw InputError(cfg.data_csv, t.row_lines.empty() ? 0 : t.row_lines.back(), "rows",
                       "must be a whole number (>= " + std::to_string(kMinMeasuredPeriods) +
                           ") of periods of N = " + std::to_string(n) + " (" + n_origin +
                           "), got " + std::to_string(t.rows()) + " rows");
    const long periods = static_cast<long>(t.rows() / n);
    const int k = cfg.data_discard_periods;
    if (periods - k < kMinMeasuredPeriods)
      throw InputError(cfg.data_csv, t.row_lines.back(), "--discard",
                       "is " + std::to_string(k) + ", but the file holds " +
                           std::to_string(periods) + " whole periods of N = " + std::to_string(n) +
                           ": allowed [0, " + std::to_string(periods - kMinMeasuredPeriods) +
                           "] (at least " + std::to_string(kMinMeasuredPeriods) +
                           " periods must remain)");
    for (const char* c : {"u", "y"}) CheckColumnMagnitude(t, c, kMaxEtfeSampleMagnitude);
    // The discarded transient periods take part in nothing: ETFE, Welch, noise estimate.
    const std::vector<double>& u_all = t.Column("u");
    const std::vector<double>& y_all = t.Column("y");
    in.u.assign(u_all.begin() + k * n, u_all.end());
    in.y.assign(y_all.begin() + k * n, y_all.end());
    try {
      in.response =
          Etfe(in.u, in.y,
               {.period_samples = in.period_samples, .sample_period_s = 1.0 / in.sample_rate_hz});
    } catch (const InputError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw InputError(cfg.data_csv, 0, "u,y", e.what());  // name the file the data came from
    }
    in.response_measured = true;
    in.source = cfg.data_csv;
    const std::string kept = std::to_string(periods - k);
    in.description = "u,y data (" + kept + " periods" +
                     (k > 0 ? " after " + std::to_string(k) + " discarded as transient" : "") + ")";
    in.noise_std = MeasuredNoiseStd(in.y, in.period_samples);
    in.noise_method =
        "estimated from the data: the spread of the " + kept +
        " periods of y about their mean, sqrt(sum r^2 / (N (P - 1))), unbiased for white "
        "output noise once the transient is gone (--discard drops transient periods)";
  } else if (!cfg.data_etfe.empty()) {
    const CsvTable t = ReadCsv(cfg.data_etfe, {"freq_hz", "re", "im"});
    if (const StatedRate r = CsvRate(t); r.hz > 0)
      AgreeRate(in, rate_origin, r.hz, cfg.data_etfe, r.line, r.key);
    if (in.sample_rate_hz == 0.0)
      throw InputError(cfg.data_etfe, 1, "sample_rate_hz",
                       "is not stated (metadata '# sample_rate_hz = F'): give --sample-rate-hz "
                       "in (0, 1e9]");
    in.response = ReadEtfeFile(cfg.data_etfe, {.sample_period_s = 1.0 / in.sample_rate_hz,
                                               .sample_period_origin = rate_origin,
                                               .require_period_samples = true});
    AgreePeriod(
        in, n_origin, in.response.period_samples, cfg.data_etfe,
        t.metadata_lines.count("period_samples") ? t.metadata_lines.at("period_samples") : 0,
        "period_samples");
    in.response_measured = true;
    in.source = cfg.data_etfe;
    in.description = "ETFE";
    in.noise_method =
        "not known: an ETFE file does not state the output noise, so the prediction runs "
        "without noise only";
  } else if (!cfg.data_frf.empty()) {
    FrfReadOptions ro = cfg.data_frf_read;
    if (in.sample_rate_hz > 0.0) {  // --sample-rate-hz, or the model's rate
      ro.sample_period_s = 1.0 / in.sample_rate_hz;
      ro.sample_period_origin = rate_origin;
    }
    const FrequencyResponseData frf = ReadFrfFile(cfg.data_frf, ro);
    in.sample_rate_hz = 1.0 / frf.sample_period_s;
    if (in.period_samples == 0)
      throw InputError(cfg.data_frf, 0, "period_samples",
                       "is not part of a frequency response: give --period-samples in [4, " +
                           std::to_string(kMaxPeriodSamples) +
                           "] (the response is interpolated onto the N-bin grid)");
    try {
      GridInterpolation g = InterpolateOntoGrid(frf, in.period_samples);
      in.response = std::move(g.grid);
      in.description = "frequency response (" + g.note + ")";
    } catch (const std::invalid_argument& e) {
      throw InputError(cfg.data_frf, 0, "freq", e.what());
    }
    in.response_measured = true;
    in.source = cfg.data_frf;
    in.noise_method =
        "not known: a frequency response does not state the output noise, so the prediction "
        "runs without noise only";
  }
  if (!in.response_measured) {  // a model alone
    if (in.period_samples == 0)
      throw InputError(cfg.data_model, 0, "period_samples",
                       "is not part of a model: give --period-samples in [4, " +
                           std::to_string(kMaxPeriodSamples) + "]");
    in.response = SampleOnGrid(*in.model, in.period_samples);
    in.source = cfg.data_model;
    in.description = "model";
    in.noise_method = "not known: a model does not state the output noise";
  }
  if (in.model) in.source += cfg.data_model == in.source ? "" : " with the model " + cfg.data_model;
  return in;
}

}  // namespace rcbench
