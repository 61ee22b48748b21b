#include "plant/uy_file.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/format.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"

namespace rcbench {

UyRecord ParseUyCsv(const std::string& text, const std::string& file, const UyReadOptions& o) {
  if (o.period_samples < 2 || o.period_samples > kMaxUyPeriodSamples)
    throw std::invalid_argument("--period-samples = " + std::to_string(o.period_samples) +
                                " outside [2, " + std::to_string(kMaxUyPeriodSamples) + "]");
  if (o.discard_periods < 0)
    throw std::invalid_argument("--discard must be >= 0, got " + std::to_string(o.discard_periods));
  if (o.sample_rate_hz != 0.0 && !(o.sample_rate_hz > 0.0 && std::isfinite(o.sample_rate_hz)))
    throw std::invalid_argument(o.sample_rate_origin + " must be finite and > 0, got " +
                                FormatForMessage(o.sample_rate_hz));
  const CsvTable t = ParseCsv(text, file, {"u", "y"});
  if (const std::optional<long> m = MetadataInteger(t, "period_samples", 2, kMaxUyPeriodSamples);
      m && *m != o.period_samples)
    throw InputError(file, t.metadata_lines.at("period_samples"), "period_samples",
                     "is " + std::to_string(*m) + ", but --period-samples is " +
                         std::to_string(o.period_samples) +
                         ": the data's period and the ETFE's must be the same");
  for (const char* c : {"u", "y"}) CheckColumnMagnitude(t, c, kMaxEtfeSampleMagnitude);
  const std::size_t n = o.period_samples;
  const int last_line = t.rows() > 0 ? t.row_lines.back() : t.header_line;
  if (t.rows() % n != 0)
    throw InputError(file, last_line, "rows",
                     std::to_string(t.rows()) + " data rows is not a whole number of periods of " +
                         std::to_string(n) + " samples");
  UyRecord r;
  r.periods = static_cast<int>(t.rows() / n);
  if (r.periods - o.discard_periods < kMinUyPeriods)
    throw InputError(file, last_line, "rows",
                     std::to_string(t.rows()) + " rows are " + std::to_string(r.periods) +
                         " whole periods of " + std::to_string(n) + " samples; with " +
                         std::to_string(o.discard_periods) + " discarded that leaves fewer than " +
                         std::to_string(kMinUyPeriods) +
                         " (the ETFE's variance needs at least two periods)");
  const std::optional<double> meta = MetadataNumber(t, "sample_rate_hz", 1e-6, 1e12);
  if (o.sample_rate_hz == 0.0) {
    if (!meta)
      throw InputError(file, 1, "sample_rate_hz",
                       "sample rate unknown: give " + o.sample_rate_origin +
                           " F or a '# sample_rate_hz = F' line before the header");
    r.sample_rate_hz = *meta;
  } else {
    if (meta && !(std::abs(*meta / o.sample_rate_hz - 1.0) <= kEtfeSamplePeriodRelTol))
      throw InputError(file, t.metadata_lines.at("sample_rate_hz"), "sample_rate_hz",
                       "is " + FormatSignificant(*meta, 10) + " Hz, but " + o.sample_rate_origin +
                           " is " + FormatSignificant(o.sample_rate_hz, 10) +
                           " Hz: a flag that states the rate must agree with the data's (or "
                           "leave it out)");
    r.sample_rate_hz = o.sample_rate_hz;
  }
  r.u = t.Column("u");
  r.y = t.Column("y");
  return r;
}

UyRecord ReadUyFile(const std::string& path, const UyReadOptions& o) {
  return ParseUyCsv(ReadFile(path), path, o);
}

}  // namespace rcbench
