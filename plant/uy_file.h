// uy.csv, a periodic experiment's record (written by rcbench plant --experiment; read by
// identify and report --data): columns u, y, whole periods of N samples, metadata
// "# sample_rate_hz = F" and optionally "# period_samples = N".
//   UyRecord r = ReadUyFile("uy.csv", {.period_samples = 840});
//   FrequencyResponseData g = Etfe(r.u, r.y, {.period_samples = 840, ...});
#pragma once

#include <string>
#include <vector>

namespace rcbench {

// Whole periods the record must hold after the discarded ones: the ETFE's variance is the
// spread of the per-period estimates, which one period does not have.
inline constexpr int kMinUyPeriods = 2;
// N per period, as identify's --period-samples.
inline constexpr long kMaxUyPeriodSamples = 10000000;

struct UyReadOptions {
  int period_samples = 0;       // N, [2, kMaxUyPeriodSamples]
  int discard_periods = 0;      // leading transient periods, >= 0
  double sample_rate_hz = 0.0;  // the caller's (a flag); 0 = the file's metadata
  std::string sample_rate_origin = "--sample-rate-hz";  // names it in messages
};

struct UyRecord {
  std::vector<double> u, y;  // every row, the discarded periods included
  double sample_rate_hz = 0.0;
  int periods = 0;  // whole periods in the file
};

// Throws InputError naming the file, the line and the field for: a CSV error (ParseCsv: a
// non-finite or malformed value, a missing column, ...), a sample above
// kMaxEtfeSampleMagnitude, a "# period_samples" other than N, rows that are not whole
// periods, fewer than kMinUyPeriods periods left after the discarded ones, no rate (neither
// metadata nor caller), a "# sample_rate_hz" the caller's disagrees with
// (kEtfeSamplePeriodRelTol). std::invalid_argument for options outside their ranges.
UyRecord ParseUyCsv(const std::string& text, const std::string& file, const UyReadOptions& o);
UyRecord ReadUyFile(const std::string& path, const UyReadOptions& o);

}  // namespace rcbench
